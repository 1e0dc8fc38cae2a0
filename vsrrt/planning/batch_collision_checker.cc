#include "vsrrt/planning/batch_collision_checker.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "vsrrt/planning/internal/batch_kernel.h"
#include "vsrrt/planning/internal/pair_table.h"

namespace vsrrt {

namespace {

using internal::BatchBody;
using internal::BatchCluster;
using internal::BatchModel;
using internal::BatchPrimitive;
using internal::Transform12;

// In float, entries below 1e-9 in magnitude (cos(pi/2) of URDF rpy values) exactly 0, near-unit ones 1,
// so that the kernel skips them.
Transform12 ToFloat(const RigidTransform& X) {
  const auto snap = [](double v) {
    if (std::abs(v) < 1e-9) return 0.0f;
    if (std::abs(std::abs(v) - 1) < 1e-9) return v > 0 ? 1.0f : -1.0f;
    return static_cast<float>(v);
  };
  Transform12 t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.r[3 * r + c] = snap(X.R(r, c));
    t.r[9 + r] = snap(X.p[r]);
  }
  return t;
}

void ToFloat(const Vector3& v, float* out) {
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(v[i]);
}

BatchPrimitive ToBatch(const CollisionObject& o) {
  BatchPrimitive p;
  p.type = o.type == ShapeType::kBox ? 0 : o.type == ShapeType::kCylinder ? 1 : 2;
  const Eigen::Matrix3d R_OW = o.X_WO.linear().transpose();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.R_OW[3 * r + c] = static_cast<float>(R_OW(r, c));
  ToFloat(o.X_WO.translation(), p.p_WO);
  if (o.type == ShapeType::kBox) ToFloat(o.size / 2, p.half);
  if (o.type == ShapeType::kCylinder) p.half[0] = static_cast<float>(o.size[0]), p.half[1] = static_cast<float>(o.size[1] / 2);
  if (o.type == ShapeType::kSphere) p.half[0] = static_cast<float>(o.size[0]);
  p.padding = static_cast<float>(o.padding);
  // Bounding sphere about p_WO (each primitive is centred on its frame), rounded up.
  const double bound = o.type == ShapeType::kBox        ? (o.size / 2).norm()
                       : o.type == ShapeType::kCylinder ? std::hypot(o.size[0], o.size[1] / 2)
                                                        : o.size[0];
  p.bound_radius = static_cast<float>(bound * (1 + 1e-6) + 1e-6);
  return p;
}

BatchCluster ToBatch(const SphereCluster& c, const RigidTransform& X) {
  BatchCluster b;
  b.link = c.link;
  b.sphere_begin = c.sphere_begin;
  b.sphere_end = c.sphere_end;
  ToFloat(X * c.center_B, b.center);
  b.radius = static_cast<float>(c.radius);
  return b;
}

// Sets body->perm / perm_sign when the rotation of X (snapped by ToFloat) is a signed permutation.
void SignedPermutation(const Transform12& X, BatchBody* body) {
  int perm[3];
  float sign[3];
  for (int c = 0; c < 3; ++c) {
    int nonzero = 0;
    for (int r = 0; r < 3; ++r) {
      const float v = X.r[3 * r + c];
      if (v == 0.0f) continue;
      if (v != 1.0f && v != -1.0f) return;
      ++nonzero, perm[c] = r, sign[c] = v;
    }
    if (nonzero != 1) return;
  }
  for (int c = 0; c < 3; ++c) body->perm[c] = perm[c], body->perm_sign[c] = sign[c];
}

// The moving bodies, parents first, with their joints and spheres.
void AddMovingBodies(const GroupCollisionChecker& group, BatchModel* out) {
  const RobotCollisionModel& m = group.collision_model();
  std::vector<int> slot_of(m.bodies().size(), -1);
  for (int b : group.moving_bodies()) {
    const RigidBody& body = m.bodies()[b];
    BatchBody bb;
    bb.body = b;
    const auto row = std::find(group.active().begin(), group.active().end(), body.joint);
    // An inactive joint under a moving body keeps its fixed value: folded into the joint frame.
    const RigidTransform X_PJ = row == group.active().end() ? body.X_PJ * body.Motion(group.q_fixed()[body.joint]) : body.X_PJ;
    if (row == group.active().end()) {
      bb.joint = internal::BatchJoint::kFixed;
    } else {
      bb.q_row = static_cast<int>(row - group.active().begin());
      const bool z = body.axis.x() == 0 && body.axis.y() == 0;
      bb.joint = body.prismatic ? internal::BatchJoint::kPrismatic
                 : !z           ? internal::BatchJoint::kRevolute
                 : body.axis.z() > 0 ? internal::BatchJoint::kRevoluteZ
                                     : internal::BatchJoint::kRevoluteMinusZ;
      ToFloat(body.axis, bb.axis);
    }
    bb.parent_slot = slot_of[body.parent];
    if (bb.parent_slot < 0) bb.X_WJ = ToFloat(group.FixedBodyPose(body.parent) * X_PJ);
    else bb.X_PJ = ToFloat(X_PJ), SignedPermutation(bb.X_PJ, &bb);
    bb.cluster_begin = body.cluster_begin;
    bb.cluster_end = body.cluster_end;
    ToFloat(body.bound_center_B, bb.bound_center);
    bb.bound_radius = static_cast<float>(body.bound_radius);
    slot_of[b] = static_cast<int>(out->bodies.size());
    std::vector<int> chain = bb.parent_slot < 0 ? std::vector<int>{} : out->chains[bb.parent_slot];
    chain.push_back(slot_of[b]);
    out->chains.push_back(std::move(chain));
    out->all_slots.push_back(slot_of[b]);
    out->bodies.push_back(bb);
  }
  for (const GroupCollisionChecker::PairTask& t : group.pairs()) {
    internal::BatchPair p;
    p.a = slot_of[t.a];
    p.b_body = t.b;
    p.b_slot = slot_of[t.b];
    p.b_static = t.b_static;
    p.masked = t.masked;
    const bool b_has_spheres = m.bodies()[t.b].bound_radius >= 0;
    if (p.a < 0 || m.bodies()[t.a].bound_radius < 0 || (!p.b_static && !b_has_spheres)) continue;
    if (p.b_slot >= 0) {
      auto table = internal::BuildPairTable(m, group.active(), group.q_fixed(), t.a, t.b, BatchCollisionChecker::kFloatMargin);
      if (table) p.table = static_cast<int>(out->pair_tables.size()), out->pair_tables.push_back(std::move(*table));
    }
    out->pairs.push_back(p);
  }
}

// A tree node over clusters[begin, end) (reordered: split at the median of the longest axis), its leaves'
// clusters appended to out->fixed_clusters; returns its index.
int AddNode(std::vector<BatchCluster>& clusters, int begin, int end, BatchModel* out) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  const auto center = [](const BatchCluster& c) { return Eigen::Vector3d(c.center[0], c.center[1], c.center[2]); };
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(center(clusters[i]) - Eigen::Vector3d::Constant(clusters[i].radius));
    hi = hi.cwiseMax(center(clusters[i]) + Eigen::Vector3d::Constant(clusters[i].radius));
  }
  internal::BatchNode node;
  const Eigen::Vector3d mid = (lo + hi) / 2;
  double radius = 0;
  for (int i = begin; i < end; ++i) radius = std::max(radius, (center(clusters[i]) - mid).norm() + clusters[i].radius);
  ToFloat(mid, node.center);
  node.radius = static_cast<float>(radius * (1 + 1e-6) + 1e-6);  // rounded up: still bounds after float
  const int index = static_cast<int>(out->fixed_nodes.size());
  out->fixed_nodes.push_back(node);
  constexpr int kLeafClusters = 4;
  if (end - begin <= kLeafClusters) {
    out->fixed_nodes[index].cluster_begin = static_cast<int>(out->fixed_clusters.size());
    out->fixed_clusters.insert(out->fixed_clusters.end(), clusters.begin() + begin, clusters.begin() + end);
    out->fixed_nodes[index].cluster_end = static_cast<int>(out->fixed_clusters.size());
    return index;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int half = (begin + end) / 2;
  std::nth_element(clusters.begin() + begin, clusters.begin() + half, clusters.begin() + end,
                   [axis](const BatchCluster& a, const BatchCluster& b) { return a.center[axis] < b.center[axis]; });
  const int left = AddNode(clusters, begin, half, out);
  const int right = AddNode(clusters, half, end, out);
  out->fixed_nodes[index].left = left;
  out->fixed_nodes[index].right = right;
  return index;
}

// Spheres (body frames), clusters, and the fixed bodies' spheres in the world.
void AddSpheres(const GroupCollisionChecker& group, BatchModel* out) {
  const RobotCollisionModel& m = group.collision_model();
  const double margin = BatchCollisionChecker::kFloatMargin;
  for (const CollisionSphere& s : m.spheres()) {
    out->sx.push_back(static_cast<float>(s.p_BS.x()));
    out->sy.push_back(static_cast<float>(s.p_BS.y()));
    out->sz.push_back(static_cast<float>(s.p_BS.z()));
    out->r_obstacle.push_back(static_cast<float>(s.radius + m.params().link_padding + margin));
    out->r_self.push_back(static_cast<float>(s.radius + m.params().self_padding + margin));
    out->sphere_link.push_back(s.link);
    const Vector3 c = group.is_moving(s.body) ? Vector3::Zero() : group.FixedBodyPose(s.body) * s.p_BS;
    out->fx.push_back(static_cast<float>(c.x()));
    out->fy.push_back(static_cast<float>(c.y()));
    out->fz.push_back(static_cast<float>(c.z()));
  }
  out->f_r_self = out->r_self;
  for (const SphereCluster& c : m.clusters()) out->clusters.push_back(ToBatch(c, RigidTransform{}));
  out->fixed_bodies.assign(m.bodies().size(), {});
  for (std::size_t b = 0; b < m.bodies().size(); ++b) {
    const RigidBody& body = m.bodies()[b];
    if (group.is_moving(static_cast<int>(b)) || body.bound_radius < 0) continue;
    const RigidTransform& X = group.FixedBodyPose(static_cast<int>(b));
    std::vector<BatchCluster> clusters;
    for (int c = body.cluster_begin; c < body.cluster_end; ++c) clusters.push_back(ToBatch(m.clusters()[c], X));
    out->fixed_bodies[b].root = AddNode(clusters, 0, static_cast<int>(clusters.size()), out);
  }
}

// Where a moving body's bounding sphere can be: within `radius` of `center` (world) at every configuration.
// Its chain's first joint frame is fixed in the world (its parent does not move) and each joint frame below
// is at a fixed distance from its parent's (a rotation keeps lengths), so the sphere stays within the sum of
// those distances, its centre's and its radius of the first joint's origin. A prismatic joint in the chain
// moves the frames by any amount: no bound (radius infinite).
struct Reach {
  Vector3 center = Vector3::Zero();
  double radius = 0;
};

Reach BodyReach(const BatchModel& model, int slot) {
  const auto norm = [](const float* v) { return std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]); };
  Reach reach;
  const BatchBody& body = model.bodies[slot];
  reach.radius = norm(body.bound_center) + body.bound_radius;
  for (int s : model.chains[slot]) {
    const BatchBody& b = model.bodies[s];
    if (b.joint == internal::BatchJoint::kPrismatic) reach.radius = HUGE_VAL;
    if (b.parent_slot < 0) reach.center = Vector3(b.X_WJ.r[9], b.X_WJ.r[10], b.X_WJ.r[11]);
    else reach.radius += norm(b.X_PJ.r + 9);
  }
  return reach;
}

// Per moving slot, the obstacles that can meet its padded bounding sphere: those nearer its reach than the
// paddings, with 1 mm to spare for the float rounding of the kernel's own test of that sphere against the
// obstacle (all the kernel would skip: it tests the body's clusters only where that test passes).
void AddSlotObstacles(const PlanningScene& scene, BatchModel* out) {
  constexpr double kSpare = 1e-3;
  const double pad = scene.collision_model().params().link_padding + out->margin;
  for (std::size_t slot = 0; slot < out->bodies.size(); ++slot) {
    const Reach reach = BodyReach(*out, static_cast<int>(slot));
    std::vector<int> near;
    for (std::size_t i = 0; i < scene.obstacles().size(); ++i) {
      const CollisionObject& o = scene.obstacles()[i];
      if (DistanceToCollisionObject(o, reach.center) - reach.radius - pad - o.padding < kSpare)
        near.push_back(static_cast<int>(i));
    }
    out->slot_obstacles.push_back(std::move(near));
  }
}

void AddPrimitives(const PlanningScene& scene, BatchModel* out) {
  const RobotCollisionModel& m = scene.collision_model();
  for (const CollisionObject& o : scene.obstacles()) out->obstacles.push_back(ToBatch(o));
  AddSlotObstacles(scene, out);
  const std::size_t nb = m.bodies().size();
  out->statics_begin.assign(nb, 0);
  out->statics_end.assign(nb, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    out->statics_begin[b] = static_cast<int>(out->statics.size());
    for (const StaticPrimitive& sp : m.static_primitives()) {
      if (sp.body != static_cast<int>(b)) continue;
      BatchPrimitive p = ToBatch(sp.shape);
      p.link = sp.link;
      p.body = sp.body;
      out->statics.push_back(p);
    }
    out->statics_end[b] = static_cast<int>(out->statics.size());
  }
  out->num_links = static_cast<int>(m.robot().links().size());
  out->link_allowed.assign(static_cast<std::size_t>(out->num_links) * out->num_links, 0);
  for (int a = 0; a < out->num_links; ++a)
    for (int b = 0; b < out->num_links; ++b) out->link_allowed[a * out->num_links + b] = m.link_allowed(a, b);
}

}  // namespace

std::string BatchCollisionChecker::WhyNotVectorized(const PlanningScene& scene) {
  const RobotCollisionModel& m = scene.collision_model();
  for (const CollisionObject& o : scene.obstacles())
    if (o.type == ShapeType::kMesh) return fmt::format("obstacle '{}' is a mesh", o.name);
  for (const StaticPrimitive& sp : m.static_primitives())
    if (sp.shape.type == ShapeType::kMesh)
      return fmt::format("static link '{}' keeps its exact mesh (exact_static_links)", m.robot().links()[sp.link].name);
  const ExactConfirmation confirm = m.params().exact_confirmation;
  if (confirm == ExactConfirmation::kAll) return "sphere hits are confirmed on the exact shapes (exact_confirmation: all)";
  if (confirm == ExactConfirmation::kMeshes)
    for (const Link& link : m.robot().links())
      for (const Shape& shape : link.collision)
        if (shape.type == ShapeType::kMesh)
          return fmt::format("hits of link '{}' (a mesh) are confirmed on it (exact_confirmation: meshes)", link.name);
  return "";
}

BatchCollisionChecker::BatchCollisionChecker(const PlanningScene& scene, std::vector<int> active, const VectorX& q_fixed)
    : group_(std::make_unique<GroupCollisionChecker>(scene, std::move(active), q_fixed)) {
  if (!WhyNotVectorized(scene).empty()) return;
  model_ = std::make_unique<BatchModel>();
  model_->dim = group_->dim();
  model_->link_padding = static_cast<float>(scene.collision_model().params().link_padding);
  model_->self_padding = static_cast<float>(scene.collision_model().params().self_padding);
  model_->margin = static_cast<float>(kFloatMargin);
  AddMovingBodies(*group_, model_.get());
  AddSpheres(*group_, model_.get());
  AddPrimitives(scene, model_.get());
  if (const char* target = std::getenv("VSRRT_SIMD_TARGET")) internal::UseBatchTargetNamed(target);
  lanes_ = static_cast<int>(internal::BatchLanes());
  scratch_ = std::make_unique<internal::BatchScratch>();
  scratch_->transforms.assign(model_->bodies.size() * 12 * lanes_, 0.f);
  scratch_->centers.assign(model_->sx.size() * 3 * lanes_, 0.f);
  scratch_->cluster_stamp.assign(model_->clusters.size(), 0);
  scratch_->bounds.assign(model_->bodies.size() * 3 * lanes_, 0.f);
  scratch_->cluster_centers.assign(model_->clusters.size() * 3 * lanes_, 0.f);
  scratch_->cluster_center_stamp.assign(model_->clusters.size(), 0);
  scratch_->posed_stamp.assign(model_->bodies.size(), 0);
  scratch_->q_from.assign(model_->dim, 0.f);
  scratch_->q_delta.assign(model_->dim, 0.f);
  scratch_->sines.assign(model_->bodies.size() * 2 * lanes_, 0.f);
}

BatchCollisionChecker::~BatchCollisionChecker() = default;

std::string BatchCollisionChecker::target() const {
  return vectorized() ? internal::BatchTargetName() : "scalar checker";
}

void BatchCollisionChecker::SetSegment(const double* a, const double* b) const {
  for (int i = 0, d = dim(); i < d; ++i) {
    scratch_->q_from[i] = static_cast<float>(a[i]);
    scratch_->q_delta[i] = static_cast<float>(b[i] - a[i]);
  }
}

bool BatchCollisionChecker::LanesFree(int count, bool recent_hits_first) const {
  num_states_ += count;
  if (!group_->fixed_part_free()) return false;
  scratch_->count = count;
  return internal::CollidingLanes(*model_, scratch_.get(), /*first_hit=*/true, recent_hits_first) == 0;
}

bool BatchCollisionChecker::IsFree(const double* q_active) const {
  if (!vectorized()) {
    return group_->IsFree(q_active);
  }
  SetSegment(q_active, q_active);
  scratch_->first = 1, scratch_->stride = 0, scratch_->steps = 1;
  return LanesFree(1);
}

bool BatchCollisionChecker::IsMotionFree(const double* a, const double* b, double resolution) const {
  if (!vectorized()) {
    return group_->IsMotionFree(a, b, resolution);
  }
  // States k = 1..n; call j takes k = 1 + j + i * calls in lane i: each call spans the whole motion.
  // Only the first call tries the recent hits: once its states all missed them, the later calls' states
  // (each next to one of those) miss them too in nearly every motion (by 2 in 1,000 on the Panda's
  // problems), and trying them again cost a fifth of a free call.
  const int n = group_->MotionSteps(a, b, resolution);
  const int calls = (n + lanes_ - 1) / lanes_;
  SetSegment(a, b);
  scratch_->stride = calls, scratch_->steps = n;
  for (int j = 0; j < calls; ++j) {
    scratch_->first = 1 + j;  // lanes i with 1 + j + i * calls <= n
    if (!LanesFree(std::min(lanes_, (n - 1 - j) / calls + 1), /*recent_hits_first=*/j == 0)) return false;
  }
  return true;
}

}  // namespace vsrrt
