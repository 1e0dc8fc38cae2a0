#include "vsrrt/planning/robot_collision_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <mutex>
#include <random>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/planning/internal/collision_kernels.h"
#include "vsrrt/planning/mesh_sphere_cover.h"

namespace vsrrt {

Pose RigidTransform::ToPose() const {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

RigidTransform RigidTransform::FromPose(const Pose& X) { return {X.linear(), X.translation()}; }

std::string to_string(AllowedReason reason) {
  switch (reason) {
    case AllowedReason::kChecked: return "checked";
    case AllowedReason::kSameBody: return "same body";
    case AllowedReason::kAdjacent: return "adjacent";
    case AllowedReason::kBothStatic: return "both static";
    case AllowedReason::kDefault: return "default";
    case AllowedReason::kAlways: return "always";
    case AllowedReason::kNever: return "never";
    case AllowedReason::kUser: return "user";
    case AllowedReason::kNoGeometry: return "no geometry";
  }
  return "unknown";
}

std::string to_string(ExactConfirmation confirmation) {
  switch (confirmation) {
    case ExactConfirmation::kNone: return "none";
    case ExactConfirmation::kMeshes: return "meshes";
    case ExactConfirmation::kAll: return "all";
  }
  return "unknown";
}

std::vector<SrdfDisabledCollision> DisabledCollisionPairs(const RobotCollisionModel& model) {
  const auto& links = model.robot().links();
  const int nb = static_cast<int>(model.bodies().size());
  std::vector<std::vector<int>> geometry(nb);
  for (int l = 0; l < static_cast<int>(links.size()); ++l)
    if (!links[l].collision.empty()) geometry[model.body_of_link(l)].push_back(l);
  std::vector<SrdfDisabledCollision> out;
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      std::string reason;
      switch (model.allowed(a, b)) {
        case AllowedReason::kAdjacent: reason = "Adjacent"; break;
        case AllowedReason::kDefault: reason = "Default"; break;
        case AllowedReason::kAlways: reason = "Always"; break;
        case AllowedReason::kNever: reason = "Never"; break;
        case AllowedReason::kUser: reason = "User"; break;
        default: break;
      }
      for (int la : geometry[a])
        for (int lb : geometry[b]) {
          if (!reason.empty()) out.push_back({links[la].name, links[lb].name, reason});
          else if (model.link_allowed(la, lb)) out.push_back({links[la].name, links[lb].name, "User"});
        }
    }
  return out;
}

CollisionModelParams ParseCollisionModelParams(const YAML::Node& node, const std::string& context) {
  CollisionModelParams p;
  if (!node || node.IsNull()) return p;
  CheckFields(node,
              {"link_padding", "self_padding", "cylinder_excess", "box_cell_ratio", "box_max_cells", "box_min_cell",
               "mesh_max_excess", "sphere_cluster_size", "exact_confirmation", "exact_static_links", "acm_samples", "acm_seed", "acm_always_fraction",
               "acm_prune_never", "allowed_links", "srdf_disabled_collisions", "robot_default_allowed"},
              context);
  p.link_padding = ReadFieldOr(node, "link_padding", context, p.link_padding);
  p.self_padding = ReadFieldOr(node, "self_padding", context, p.self_padding);
  p.cylinder_excess = ReadFieldOr(node, "cylinder_excess", context, p.cylinder_excess);
  p.box_cell_ratio = ReadFieldOr(node, "box_cell_ratio", context, p.box_cell_ratio);
  p.box_max_cells = ReadFieldOr(node, "box_max_cells", context, p.box_max_cells);
  p.box_min_cell = ReadFieldOr(node, "box_min_cell", context, p.box_min_cell);
  p.mesh_max_excess = ReadFieldOr(node, "mesh_max_excess", context, p.mesh_max_excess);
  p.sphere_cluster_size = ReadFieldOr(node, "sphere_cluster_size", context, p.sphere_cluster_size);
  if (node["exact_confirmation"]) {
    const std::string name = ReadField<std::string>(node, "exact_confirmation", context);
    if (name == "none") p.exact_confirmation = ExactConfirmation::kNone;
    else if (name == "meshes") p.exact_confirmation = ExactConfirmation::kMeshes;
    else if (name == "all") p.exact_confirmation = ExactConfirmation::kAll;
    else Throw("{}: field 'exact_confirmation' = '{}' is not one of: none, meshes, all", context, name);
  }
  p.exact_static_links = ReadFieldOr(node, "exact_static_links", context, p.exact_static_links);
  p.acm_samples = ReadFieldOr(node, "acm_samples", context, p.acm_samples);
  p.acm_seed = ReadFieldOr(node, "acm_seed", context, p.acm_seed);
  p.acm_always_fraction = ReadFieldOr(node, "acm_always_fraction", context, p.acm_always_fraction);
  p.acm_prune_never = ReadFieldOr(node, "acm_prune_never", context, p.acm_prune_never);
  p.srdf_disabled_collisions = ReadFieldOr(node, "robot_default_allowed", context, p.srdf_disabled_collisions);
  p.srdf_disabled_collisions = ReadFieldOr(node, "srdf_disabled_collisions", context, p.srdf_disabled_collisions);
  if (node["allowed_links"]) {
    const YAML::Node list = node["allowed_links"];
    if (!list.IsSequence()) Throw("{}: 'allowed_links' must be a list of [link_a, link_b]", context);
    for (const auto& pair : list) {
      if (!pair.IsSequence() || pair.size() != 2)
        Throw("{}: 'allowed_links' entries must be [link_a, link_b], got '{}'", context, YAML::Dump(pair));
      p.allowed_links.emplace_back(pair[0].as<std::string>(), pair[1].as<std::string>());
    }
  }
  return p;
}

nlohmann::json ToJson(const CollisionModelParams& p) {
  nlohmann::json allowed = nlohmann::json::array();
  for (const auto& [a, b] : p.allowed_links) allowed.push_back({a, b});
  return {{"link_padding", p.link_padding},
          {"self_padding", p.self_padding},
          {"cylinder_excess", p.cylinder_excess},
          {"box_cell_ratio", p.box_cell_ratio},
          {"box_max_cells", p.box_max_cells},
          {"box_min_cell", p.box_min_cell},
          {"mesh_max_excess", p.mesh_max_excess},
          {"sphere_cluster_size", p.sphere_cluster_size},
          {"exact_confirmation", to_string(p.exact_confirmation)},
          {"exact_static_links", p.exact_static_links},
          {"acm_samples", p.acm_samples},
          {"acm_seed", p.acm_seed},
          {"acm_always_fraction", p.acm_always_fraction},
          {"acm_prune_never", p.acm_prune_never},
          {"allowed_links", allowed},
          {"srdf_disabled_collisions", p.srdf_disabled_collisions}};
}

std::vector<std::vector<int>> MaximalSets(std::vector<std::vector<int>> sets) {
  for (auto& s : sets) std::sort(s.begin(), s.end());
  std::sort(sets.begin(), sets.end(), [](const auto& a, const auto& b) { return a.size() > b.size() || (a.size() == b.size() && a < b); });
  sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
  std::vector<std::vector<int>> out;
  for (const auto& s : sets) {
    const bool contained = std::any_of(out.begin(), out.end(), [&](const auto& o) {
      return std::includes(o.begin(), o.end(), s.begin(), s.end());
    });
    if (!contained && !s.empty()) out.push_back(s);
  }
  return out;
}

namespace {

// Rotation about a unit axis by angle q (Rodrigues), with the common z-axis case fast.
inline Eigen::Matrix3d AxisRotation(const Vector3& axis, double q) {
  const double c = std::cos(q), s = std::sin(q);
  if (axis.x() == 0 && axis.y() == 0) {
    const double sz = axis.z() > 0 ? s : -s;
    Eigen::Matrix3d R;
    R << c, -sz, 0, sz, c, 0, 0, 0, 1;
    return R;
  }
  const double t = 1 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

// The sphere cover of a collision mesh, computed once per process for each file, scale and excess
// (a robot's nominal and true models, and every planning scene, share it).
const std::vector<MeshSphere>& CachedMeshCover(const Shape& shape, double max_excess) {
  static std::mutex mutex;
  static std::map<std::string, std::vector<MeshSphere>> cache;
  const std::string key = fmt::format("{}|{:.17g} {:.17g} {:.17g}|{:.17g}", shape.mesh_file, shape.mesh_scale.x(),
                                      shape.mesh_scale.y(), shape.mesh_scale.z(), max_excess);
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  std::vector<MeshSphere> spheres = CoverMeshWithSpheres(*shape.mesh, max_excess);
  std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(spheres)).first->second;
}

// Spheres (centre in the shape frame, radius) covering a shape.
std::vector<std::pair<Vector3, double>> CoverShape(const Shape& shape, const CollisionModelParams& p) {
  std::vector<std::pair<Vector3, double>> out;
  switch (shape.type) {
    case ShapeType::kSphere: out.emplace_back(Vector3::Zero(), shape.size[0]); break;
    case ShapeType::kCylinder: {
      const double R = shape.size[0], L = shape.size[1];
      const double h_max = R * std::sqrt((1 + p.cylinder_excess) * (1 + p.cylinder_excess) - 1);
      const int n = std::max(1, static_cast<int>(std::ceil(L / (2 * h_max) - 1e-9)));
      const double h = L / (2 * n);
      const double r = std::sqrt(R * R + h * h);
      for (int i = 0; i < n; ++i) out.emplace_back(Vector3(0, 0, -L / 2 + h * (2 * i + 1)), r);
      break;
    }
    case ShapeType::kBox: {
      const Vector3 s = shape.size;
      const double cell =
          std::max({p.box_cell_ratio * s.minCoeff(), s.maxCoeff() / p.box_max_cells, p.box_min_cell});
      Eigen::Vector3i n;
      for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(std::ceil(s[k] / cell - 1e-9)));
      const Vector3 c(s.x() / n.x(), s.y() / n.y(), s.z() / n.z());
      const double r = c.norm() / 2;
      for (int i = 0; i < n.x(); ++i)
        for (int j = 0; j < n.y(); ++j)
          for (int k = 0; k < n.z(); ++k)
            out.emplace_back(Vector3(-s.x() / 2 + c.x() * (i + 0.5), -s.y() / 2 + c.y() * (j + 0.5),
                                     -s.z() / 2 + c.z() * (k + 0.5)),
                             r);
      break;
    }
    case ShapeType::kMesh:
      for (const MeshSphere& m : CachedMeshCover(shape, p.mesh_max_excess)) out.emplace_back(m.center, m.radius);
      break;
  }
  return out;
}

CollisionObject ShapeAsObstacle(const Shape& shape, const std::string& name, const Pose& X_WS, double padding) {
  if (shape.type == ShapeType::kMesh) return MakeMesh(name, shape.mesh, X_WS, padding);
  return CollisionObject{name, shape.type, shape.size, X_WS, padding};
}

}  // namespace

RobotCollisionModel::RobotCollisionModel(std::shared_ptr<const RobotModel> model, const CollisionModelParams& params)
    : RobotCollisionModel(DescriptionOf(std::move(model)), params) {}

RobotCollisionModel::RobotCollisionModel(RobotDescription description, const CollisionModelParams& params)
    : description_(std::move(description)), model_(description_.model), params_(params) {
  if (!model_) Throw("RobotCollisionModel: null robot model");
  const auto check = [](bool ok, const char* field, double value) {
    if (!ok) Throw("collision model parameter '{}' = {} is out of range", field, value);
  };
  check(std::isfinite(params_.link_padding) && params_.link_padding >= 0, "link_padding", params_.link_padding);
  check(std::isfinite(params_.self_padding) && params_.self_padding >= 0, "self_padding", params_.self_padding);
  check(params_.cylinder_excess > 0 && params_.cylinder_excess < 10, "cylinder_excess", params_.cylinder_excess);
  check(params_.box_cell_ratio > 0 && params_.box_cell_ratio <= 10, "box_cell_ratio", params_.box_cell_ratio);
  check(params_.box_max_cells >= 1 && params_.box_max_cells <= 100, "box_max_cells", params_.box_max_cells);
  check(std::isfinite(params_.box_min_cell) && params_.box_min_cell >= 0, "box_min_cell", params_.box_min_cell);
  check(std::isfinite(params_.mesh_max_excess) && params_.mesh_max_excess > 0, "mesh_max_excess", params_.mesh_max_excess);
  check(params_.sphere_cluster_size >= 1, "sphere_cluster_size", params_.sphere_cluster_size);
  check(params_.acm_samples >= 0, "acm_samples", params_.acm_samples);
  check(params_.acm_always_fraction > 0 && params_.acm_always_fraction <= 1, "acm_always_fraction",
        params_.acm_always_fraction);
  BuildBodies();
  BuildSpheres();
  BuildLeverArms();
  BuildAcm();
}

void RobotCollisionModel::BuildBodies() {
  const auto& links = model_->links();
  const auto& joints = model_->joints();
  std::vector<int> movable_of_joint(joints.size(), -1);
  for (int k = 0; k < model_->num_movable(); ++k) movable_of_joint[model_->movable_joints()[k]] = k;

  body_of_link_.assign(links.size(), -1);
  X_BL_.assign(links.size(), RigidTransform{});
  bodies_.clear();
  RigidBody root;
  root.name = links[0].name;
  root.is_static = true;
  bodies_.push_back(root);
  body_of_link_[0] = 0;
  // Breadth-first over the tree: parents are always visited (and numbered) before their children.
  std::vector<int> queue{0};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int link = queue[head];
    const int b = body_of_link_[link];
    bodies_[b].links.push_back(link);
    for (int j : links[link].child_joints) {
      const Joint& joint = joints[j];
      const int child = joint.child_link;
      const RigidTransform X_BJ = X_BL_[link] * RigidTransform::FromPose(joint.origin);
      if (joint.type == JointType::kFixed) {
        body_of_link_[child] = b;
        X_BL_[child] = X_BJ;
      } else {
        RigidBody body;
        body.name = links[child].name;
        body.parent = b;
        body.joint = movable_of_joint[j];
        body.X_PJ = X_BJ;
        body.axis = joint.axis.normalized();
        body.prismatic = joint.type == JointType::kPrismatic;
        body.is_static = false;
        body_of_link_[child] = static_cast<int>(bodies_.size());
        X_BL_[child] = RigidTransform{};
        bodies_.push_back(body);
      }
      queue.push_back(child);
    }
  }
  const int nb = static_cast<int>(bodies_.size());
  const int nq = num_joints();
  moved_by_.assign(static_cast<std::size_t>(nb) * nq, 0);
  for (int b = 0; b < nb; ++b)
    for (int a = b; a >= 0; a = bodies_[a].parent)
      if (bodies_[a].joint >= 0) moved_by_[b * nq + bodies_[a].joint] = 1;
}

void RobotCollisionModel::BuildSpheres() {
  const auto& links = model_->links();
  spheres_.clear();
  clusters_.clear();
  static_primitives_.clear();
  for (int b = 0; b < static_cast<int>(bodies_.size()); ++b) {
    RigidBody& body = bodies_[b];
    body.sphere_begin = static_cast<int>(spheres_.size());
    for (int link : body.links) {
      int shape_index = 0;
      for (const Shape& shape : links[link].collision) {
        const RigidTransform X_BS = X_BL_[link] * RigidTransform::FromPose(shape.X_LS);
        // A static mesh takes part through its exact surface only (no spheres to build or check).
        const bool exact_mesh = body.is_static && params_.exact_static_links && shape.type == ShapeType::kMesh;
        if (!exact_mesh)
          for (const auto& [p_S, r] : CoverShape(shape, params_)) spheres_.push_back({link, b, X_BS * p_S, r});
        if (body.is_static && params_.exact_static_links) {
          // The static body's frame is the world frame (it is the root body).
          const std::string name = links[link].collision.size() > 1
                                       ? fmt::format("{}[{}]", links[link].name, shape_index)
                                       : links[link].name;
          static_primitives_.push_back({link, b, ShapeAsObstacle(shape, name, X_BS.ToPose(), params_.self_padding)});
        }
        ++shape_index;
      }
    }
    body.sphere_end = static_cast<int>(spheres_.size());
    // Per-link clusters (the spheres of a link are contiguous), each split in space into clusters of at
    // most cluster_size spheres: a bounding sphere per cluster culls most sphere tests of a many-sphere mesh.
    body.cluster_begin = static_cast<int>(clusters_.size());
    for (int s = body.sphere_begin; s < body.sphere_end;) {
      const int begin = s;
      while (s < body.sphere_end && spheres_[s].link == spheres_[begin].link) ++s;
      AddClusters(begin, s);
    }
    body.cluster_end = static_cast<int>(clusters_.size());
    if (body.sphere_end > body.sphere_begin) {
      Vector3 c = Vector3::Zero();
      for (int s = body.sphere_begin; s < body.sphere_end; ++s) c += spheres_[s].p_BS;
      c /= body.sphere_end - body.sphere_begin;
      double r = 0;
      for (int s = body.sphere_begin; s < body.sphere_end; ++s)
        r = std::max(r, (spheres_[s].p_BS - c).norm() + spheres_[s].radius);
      body.bound_center_B = c;
      body.bound_radius = r;
    }
  }
}

void RobotCollisionModel::AddClusters(int begin, int end) {
  const int size = std::max(1, params_.sphere_cluster_size);
  if (end - begin > size) {
    // Split at the median along the longest axis of the centres' bounds (in place), then recurse.
    Vector3 lo = spheres_[begin].p_BS, hi = lo;
    for (int s = begin; s < end; ++s) {
      lo = lo.cwiseMin(spheres_[s].p_BS);
      hi = hi.cwiseMax(spheres_[s].p_BS);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(spheres_.begin() + begin, spheres_.begin() + mid, spheres_.begin() + end,
                     [axis](const CollisionSphere& a, const CollisionSphere& b) { return a.p_BS[axis] < b.p_BS[axis]; });
    AddClusters(begin, mid);
    AddClusters(mid, end);
    return;
  }
  SphereCluster c;
  c.link = spheres_[begin].link;
  c.sphere_begin = begin;
  c.sphere_end = end;
  for (int t = begin; t < end; ++t) c.center_B += spheres_[t].p_BS;
  c.center_B /= end - begin;
  for (int t = begin; t < end; ++t) c.radius = std::max(c.radius, (spheres_[t].p_BS - c.center_B).norm() + spheres_[t].radius);
  clusters_.push_back(c);
}

void RobotCollisionModel::BuildLeverArms() {
  const int nb = static_cast<int>(bodies_.size());
  const double pad = std::max(params_.link_padding, params_.self_padding);
  // reach[b]: farthest padded sphere point below body b, measured along the chain from b's origin.
  std::vector<double> reach(nb, 0.0);
  for (int b = nb - 1; b >= 0; --b) {
    for (int s = bodies_[b].sphere_begin; s < bodies_[b].sphere_end; ++s)
      reach[b] = std::max(reach[b], spheres_[s].p_BS.norm() + spheres_[s].radius + pad);
    if (bodies_[b].parent >= 0) {
      const int p = bodies_[b].parent;
      // A slider's body can be as far from its parent as its longest travel.
      double travel = 0;
      if (bodies_[b].prismatic) {
        const Joint& j = model_->joints()[model_->movable_joints()[bodies_[b].joint]];
        travel = std::max(std::abs(j.lower), std::abs(j.upper));
        if (!std::isfinite(travel)) Throw("prismatic joint '{}' has no finite limits", j.name);
      }
      reach[p] = std::max(reach[p], bodies_[b].X_PJ.p.norm() + travel + reach[b]);
    }
  }
  lever_arm_.assign(num_joints(), 0.0);
  for (int b = 0; b < nb; ++b)
    if (bodies_[b].joint >= 0) lever_arm_[bodies_[b].joint] = bodies_[b].prismatic ? 1.0 : reach[b];
  std::vector<std::vector<int>> chains;
  for (int b = 0; b < nb; ++b) {
    if (bodies_[b].bound_radius < 0) continue;
    std::vector<int> chain;
    for (int c = b; c >= 0; c = bodies_[c].parent)
      if (bodies_[c].joint >= 0) chain.push_back(bodies_[c].joint);
    chains.push_back(chain);
  }
  joint_chains_ = MaximalSets(std::move(chains));
}

RigidTransform RigidBody::Motion(double q) const {
  if (prismatic) return {Eigen::Matrix3d::Identity(), axis * q};
  return {AxisRotation(axis, q), Vector3::Zero()};
}

namespace {

// X_WB of one body from its parent's pose and its joint value.
void PoseBody(const RigidBody& body, const RigidTransform& X_WP, double q, RigidTransform* X) {
  const Eigen::Matrix3d R_WJ = X_WP.R * body.X_PJ.R;
  X->p = X_WP.R * body.X_PJ.p + X_WP.p;
  if (body.prismatic) {
    X->R = R_WJ;
    X->p += R_WJ * body.axis * q;
  } else {
    X->R.noalias() = R_WJ * AxisRotation(body.axis, q);
  }
}

}  // namespace

void RobotCollisionModel::BodyPoses(const double* q, std::vector<RigidTransform>* X_WB) const {
  const std::size_t nb = bodies_.size();
  X_WB->resize(nb);
  (*X_WB)[0] = RigidTransform{};
  for (std::size_t b = 1; b < nb; ++b) PoseBody(bodies_[b], (*X_WB)[bodies_[b].parent], q[bodies_[b].joint], &(*X_WB)[b]);
}

void RobotCollisionModel::UpdateBodyPoses(const double* q, const std::vector<int>& bodies,
                                          std::vector<RigidTransform>* X_WB) const {
  for (int b : bodies) PoseBody(bodies_[b], (*X_WB)[bodies_[b].parent], q[bodies_[b].joint], &(*X_WB)[b]);
}

Pose RobotCollisionModel::LinkPose(const VectorX& q, int link) const {
  if (q.size() != num_joints()) Throw("LinkPose: q has {} values, the robot has {} movable joints", q.size(), num_joints());
  if (link < 0 || link >= static_cast<int>(body_of_link_.size())) Throw("LinkPose: no link with index {}", link);
  std::vector<RigidTransform> X_WB;
  BodyPoses(q.data(), &X_WB);
  return (X_WB[body_of_link_[link]] * X_BL_[link]).ToPose();
}

double RobotCollisionModel::MotionBound(const VectorX& q0, const VectorX& q1) const {
  double bound = 0;
  for (const auto& chain : joint_chains_) {
    double d = 0;
    for (int k : chain) d += std::abs(q1[k] - q0[k]) * lever_arm_[k];
    bound = std::max(bound, d);
  }
  return bound;
}


VectorX RobotCollisionModel::HomeConfiguration() const {
  VectorX q = VectorX::Zero(num_joints());
  for (int k = 0; k < num_joints(); ++k) {
    const Joint& j = model_->joints()[model_->movable_joints()[k]];
    q[k] = std::clamp(0.0, j.lower, j.upper);
  }
  return q;
}

int RobotCollisionModel::num_checked_pairs() const {
  int n = 0;
  const int nb = static_cast<int>(bodies_.size());
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) n += allowed(a, b) == AllowedReason::kChecked;
  return n;
}

void RobotCollisionModel::CollidingBodyPairs(const VectorX& q, std::vector<std::uint8_t>* out) const {
  const int nb = static_cast<int>(bodies_.size());
  out->assign(static_cast<std::size_t>(nb) * nb, 0);
  std::vector<RigidTransform> X_WB;
  BodyPoses(q.data(), &X_WB);
  std::vector<Vector3> centers(spheres_.size());
  for (std::size_t s = 0; s < spheres_.size(); ++s) centers[s] = X_WB[spheres_[s].body] * spheres_[s].p_BS;
  std::vector<internal::CompiledPrimitive> statics;
  for (std::size_t i = 0; i < static_primitives_.size(); ++i)
    statics.push_back(internal::Compile(static_primitives_[i].shape, static_cast<int>(i)));
  const double pad = params_.self_padding;
  for (int a = 0; a < nb; ++a) {
    for (int b = a + 1; b < nb; ++b) {
      const AllowedReason why = allowed(a, b);
      if (why != AllowedReason::kChecked) continue;
      const RigidBody& A = bodies_[a];
      const RigidBody& B = bodies_[b];
      bool hit = false;
      if (params_.exact_static_links && (A.is_static || B.is_static)) {
        const RigidBody& M = A.is_static ? B : A;
        const int static_body = A.is_static ? a : b;
        for (int s = M.sphere_begin; s < M.sphere_end && !hit; ++s)
          for (const auto& prim : statics) {
            const StaticPrimitive& sp = static_primitives_[prim.index];
            if (sp.body != static_body || link_allowed(spheres_[s].link, sp.link)) continue;
            if (internal::SphereHits(prim, centers[s], spheres_[s].radius + pad)) {
              hit = true;
              break;
            }
          }
      } else {
        if (A.bound_radius < 0 || B.bound_radius < 0) continue;
        const Vector3 ca = X_WB[a] * A.bound_center_B, cb = X_WB[b] * B.bound_center_B;
        if (!internal::SpheresHit(ca, A.bound_radius + pad, cb, B.bound_radius + pad)) continue;
        for (int s = A.sphere_begin; s < A.sphere_end && !hit; ++s)
          for (int t = B.sphere_begin; t < B.sphere_end; ++t)
            if (!link_allowed(spheres_[s].link, spheres_[t].link) &&
                internal::SpheresHit(centers[s], spheres_[s].radius + pad, centers[t], spheres_[t].radius + pad)) {
              hit = true;
              break;
            }
      }
      (*out)[a * nb + b] = hit;
    }
  }
}

void RobotCollisionModel::BuildAcm() {
  const int nb = static_cast<int>(bodies_.size());
  acm_.assign(static_cast<std::size_t>(nb) * nb, AllowedReason::kChecked);
  const auto set = [&](int a, int b, AllowedReason r) {
    acm_[a * nb + b] = r;
    acm_[b * nb + a] = r;
  };
  std::vector<bool> has_geometry(nb, false);
  for (int b = 0; b < nb; ++b) has_geometry[b] = bodies_[b].sphere_end > bodies_[b].sphere_begin;
  for (const StaticPrimitive& sp : static_primitives_) has_geometry[sp.body] = true;
  for (int a = 0; a < nb; ++a) {
    acm_[a * nb + a] = AllowedReason::kSameBody;
    for (int b = a + 1; b < nb; ++b) {
      if (!has_geometry[a] || !has_geometry[b]) set(a, b, AllowedReason::kNoGeometry);
      else if (bodies_[a].is_static && bodies_[b].is_static) set(a, b, AllowedReason::kBothStatic);
    }
  }
  // Adjacent: a body and its parent, skipping parents without geometry.
  for (int b = 1; b < nb; ++b) {
    int p = bodies_[b].parent;
    while (p > 0 && !has_geometry[p]) {
      set(b, p, AllowedReason::kAdjacent);
      p = bodies_[p].parent;
    }
    if (p >= 0 && acm_[b * nb + p] == AllowedReason::kChecked) set(b, p, AllowedReason::kAdjacent);
  }
  // Allowed link pairs: a body pair is allowed when all its geometry link pairs are, else masked.
  const std::size_t nl = model_->links().size();
  link_allowed_.assign(nl * nl, 0);
  link_masked_.assign(static_cast<std::size_t>(nb) * nb, 0);
  auto pairs = params_.allowed_links;
  if (params_.srdf_disabled_collisions)
    for (const SrdfDisabledCollision& d : description_.srdf.disabled_collisions) pairs.emplace_back(d.link1, d.link2);
  for (const auto& [la, lb] : pairs) {
    const int a = model_->LinkIndex(la), b = model_->LinkIndex(lb);
    link_allowed_[a * nl + b] = link_allowed_[b * nl + a] = 1;
  }
  std::vector<std::vector<int>> geometry_links(nb);
  for (int l = 0; l < static_cast<int>(nl); ++l)
    if (!model_->links()[l].collision.empty()) geometry_links[body_of_link_[l]].push_back(l);
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      int total = 0, allowed_count = 0;
      for (int la : geometry_links[a])
        for (int lb : geometry_links[b]) {
          ++total;
          allowed_count += link_allowed_[la * nl + lb];
        }
      if (allowed_count == 0 || acm_[a * nb + b] != AllowedReason::kChecked) continue;
      if (allowed_count == total) set(a, b, AllowedReason::kUser);
      else link_masked_[a * nb + b] = link_masked_[b * nb + a] = 1;
    }
  // A robot with an SRDF has MoveIt's ACM; without one, the pairs MoveIt's setup assistant would disable.
  if (description_.has_srdf()) return;
  // Default: pairs already touching at the home configuration.
  std::vector<std::uint8_t> hits;
  CollidingBodyPairs(HomeConfiguration(), &hits);
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b)
      if (hits[a * nb + b] && acm_[a * nb + b] == AllowedReason::kChecked) set(a, b, AllowedReason::kDefault);
  // Sampled: pairs (nearly) always in collision, and optionally pairs never in collision.
  if (params_.acm_samples > 0) {
    std::mt19937_64 rng(params_.acm_seed);
    std::vector<int> counts(static_cast<std::size_t>(nb) * nb, 0);
    VectorX q(num_joints());
    for (int i = 0; i < params_.acm_samples; ++i) {
      for (int k = 0; k < num_joints(); ++k) {
        const Joint& j = model_->joints()[model_->movable_joints()[k]];
        const double lo = std::isfinite(j.lower) ? j.lower : -std::numbers::pi;
        const double hi = std::isfinite(j.upper) ? j.upper : std::numbers::pi;
        q[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      CollidingBodyPairs(q, &hits);
      for (int a = 0; a < nb; ++a)
        for (int b = a + 1; b < nb; ++b) counts[a * nb + b] += hits[a * nb + b];
    }
    const int always = static_cast<int>(std::ceil(params_.acm_always_fraction * params_.acm_samples));
    for (int a = 0; a < nb; ++a)
      for (int b = a + 1; b < nb; ++b) {
        if (acm_[a * nb + b] != AllowedReason::kChecked) continue;
        if (counts[a * nb + b] >= always) set(a, b, AllowedReason::kAlways);
        else if (params_.acm_prune_never && counts[a * nb + b] == 0) set(a, b, AllowedReason::kNever);
      }
  }
}

std::vector<std::pair<int, int>> RobotCollisionModel::SelfCollisionsIgnoringAcm(const VectorX& q) const {
  if (q.size() != num_joints()) Throw("SelfCollisionsIgnoringAcm: q has {} values, expected {}", q.size(), num_joints());
  std::vector<RigidTransform> X_WB;
  BodyPoses(q.data(), &X_WB);
  std::vector<std::pair<int, int>> out;
  const auto add = [&](int a, int b) {
    const std::pair<int, int> p{std::min(a, b), std::max(a, b)};
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  };
  const double pad = params_.self_padding;
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    const Vector3 a = X_WB[spheres_[s].body] * spheres_[s].p_BS;
    for (std::size_t t = s + 1; t < spheres_.size(); ++t) {
      if (spheres_[s].body == spheres_[t].body) continue;
      const Vector3 b = X_WB[spheres_[t].body] * spheres_[t].p_BS;
      if (internal::SpheresHit(a, spheres_[s].radius + pad, b, spheres_[t].radius + pad)) add(spheres_[s].link, spheres_[t].link);
    }
    // Static shapes without spheres (exact meshes) against the moving spheres.
    if (bodies_[spheres_[s].body].is_static) continue;
    for (std::size_t i = 0; i < static_primitives_.size(); ++i) {
      const StaticPrimitive& sp = static_primitives_[i];
      if (sp.shape.type != ShapeType::kMesh) continue;
      if (internal::SphereHits(internal::Compile(sp.shape, static_cast<int>(i)), a, spheres_[s].radius + pad))
        add(spheres_[s].link, sp.link);
    }
  }
  return out;
}

}  // namespace vsrrt
