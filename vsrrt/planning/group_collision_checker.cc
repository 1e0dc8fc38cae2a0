#include "vsrrt/planning/group_collision_checker.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/internal/collision_kernels.h"
#include "vsrrt/planning/internal/motion_check.h"

namespace vsrrt {

namespace {

// Keeps the deepest contact per (link, other) pair.
void AddContact(CollisionReport* report, const std::string& link, const std::string& other, bool with_obstacle,
                double depth) {
  report->in_collision = true;
  for (auto& c : report->contacts) {
    if (c.link == link && c.other == other && c.with_obstacle == with_obstacle) {
      c.depth = std::max(c.depth, depth);
      return;
    }
  }
  report->contacts.push_back({link, other, with_obstacle, depth});
}

}  // namespace

GroupCollisionChecker::GroupCollisionChecker(const PlanningScene& scene, std::vector<int> active, const VectorX& q_fixed)
    : model_(scene.collision_model_ptr()), active_(std::move(active)), q_fixed_(q_fixed) {
  const RobotCollisionModel& m = *model_;
  const int nq = m.num_joints();
  if (q_fixed_.size() != nq)
    Throw("GroupCollisionChecker: q_fixed has {} values, the robot has {} movable joints", q_fixed_.size(), nq);
  if (!q_fixed_.allFinite()) Throw("GroupCollisionChecker: q_fixed has a non-finite value");
  std::vector<bool> seen(nq, false);
  for (int k : active_) {
    if (k < 0 || k >= nq) Throw("GroupCollisionChecker: active joint index {} is not in [0, {})", k, nq);
    if (seen[k]) Throw("GroupCollisionChecker: active joint index {} appears twice", k);
    seen[k] = true;
  }
  for (std::size_t i = 0; i < scene.obstacles().size(); ++i) {
    obstacles_.push_back(internal::Compile(scene.obstacles()[i], static_cast<int>(i)));
    obstacle_names_.push_back(scene.obstacles()[i].name);
  }
  for (std::size_t i = 0; i < m.static_primitives().size(); ++i)
    statics_.push_back(internal::Compile(m.static_primitives()[i].shape, static_cast<int>(i)));

  // Which bodies move with the active joints.
  const auto& bodies = m.bodies();
  const int nb = static_cast<int>(bodies.size());
  is_moving_.assign(nb, 0);
  for (int b = 0; b < nb; ++b) {
    for (int k : active_)
      if (m.moves(k, b)) is_moving_[b] = 1;
    if (is_moving_[b]) {
      moving_bodies_.push_back(b);
      if (bodies[b].bound_radius >= 0) moving_geom_bodies_.push_back(b);
    }
  }
  const auto& spheres = m.spheres();
  for (const auto& s : spheres) {
    r_obstacle_.push_back(s.radius + m.params().link_padding);
    r_self_.push_back(s.radius + m.params().self_padding);
  }
  for (int k : active_) lever_.push_back(m.lever_arm(k));
  // The model's chains in the group's rows; one whose rows all lie in another's never gives the larger bound
  // (levers are >= 0, and a float sum of more non-negative terms in the same order is never smaller), so only
  // the maximal ones are summed (the Panda's hand and finger chains are the same 7 rows once the fingers are
  // not in the group).
  std::vector<std::vector<int>> chains;
  for (const auto& chain : m.joint_chains()) {
    std::vector<int> rows;
    for (std::size_t i = 0; i < active_.size(); ++i)
      if (std::find(chain.begin(), chain.end(), active_[i]) != chain.end()) rows.push_back(static_cast<int>(i));
    chains.push_back(std::move(rows));
  }
  chains_ = MaximalSets(std::move(chains));

  // Confirmation of sphere hits on the exact shapes: which links, and the memo of one query.
  const int nl = static_cast<int>(m.robot().links().size());
  const ExactConfirmation confirm = m.params().exact_confirmation;
  confirm_link_.assign(nl, 0);
  for (int l = 0; l < nl; ++l)
    for (const Shape& shape : m.robot().links()[l].collision)
      if (confirm == ExactConfirmation::kAll || (confirm == ExactConfirmation::kMeshes && shape.type == ShapeType::kMesh))
        confirm_link_[l] = 1;
  if (std::find(confirm_link_.begin(), confirm_link_.end(), 1) != confirm_link_.end()) {
    exact_ = std::make_unique<FclLinkShapes>(m, scene.obstacles(), m.params().link_padding, m.params().self_padding);
    const std::size_t columns = nl + scene.obstacles().size();
    memo_stamp_.assign(nl * columns, 0);
    memo_hit_.assign(nl * columns, 0);
  }

  // Self pairs: those with a moving body are checked per query, the rest once below.
  std::vector<int> fixed_geom_bodies;
  std::vector<PairTask> fixed_pairs;
  const bool exact_static = m.params().exact_static_links;
  for (int b = 0; b < nb; ++b)
    if (!is_moving_[b] && bodies[b].bound_radius >= 0) fixed_geom_bodies.push_back(b);
  for (int a = 0; a < nb; ++a) {
    for (int b = a + 1; b < nb; ++b) {
      if (m.allowed(a, b) != AllowedReason::kChecked) continue;
      const bool masked = m.has_link_exceptions(a, b);
      PairTask t{a, b, false, masked};
      // Put the body checked through spheres first and a static body second.
      if (exact_static && bodies[a].is_static) t = {b, a, true, masked};
      else if (exact_static && bodies[b].is_static) t = {a, b, true, masked};
      if (is_moving_[a] || is_moving_[b]) {
        // Keep the moving body first when both are sphere bodies (its spheres are computed anyway).
        if (!t.b_static && !is_moving_[t.a]) std::swap(t.a, t.b);
        pairs_.push_back(t);
      } else {
        fixed_pairs.push_back(t);
      }
    }
  }

  // Pose everything at q_fixed once; fixed bodies keep these poses.
  q_full_.assign(q_fixed_.data(), q_fixed_.data() + nq);
  q_tmp_.resize(active_.size());
  m.BodyPoses(q_full_.data(), &X_WB_);
  centers_.resize(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) centers_[s] = X_WB_[spheres[s].body] * spheres[s].p_BS;
  bound_W_.resize(nb);
  for (int b = 0; b < nb; ++b) bound_W_[b] = X_WB_[b] * bodies[b].bound_center_B;
  cluster_of_sphere_.assign(spheres.size(), -1);
  for (int c = 0; c < static_cast<int>(m.clusters().size()); ++c)
    for (int t = m.clusters()[c].sphere_begin; t < m.clusters()[c].sphere_end; ++t) cluster_of_sphere_[t] = c;
  cluster_stamp_.assign(m.clusters().size(), 0);
  Run<true>(fixed_geom_bodies, fixed_pairs, &fixed_report_);
  // Static meshes (no spheres) against the obstacles, exactly, once.
  for (const StaticPrimitive& sp : m.static_primitives()) {
    if (sp.shape.type != ShapeType::kMesh) continue;
    for (const CollisionObject& o : scene.obstacles())
      if (const auto depth = FclPenetration(sp.shape, o, m.params().link_padding))
        AddContact(&fixed_report_, m.robot().links()[sp.link].name, o.name, true, *depth);
  }
  std::sort(fixed_report_.contacts.begin(), fixed_report_.contacts.end(),
            [](const CollisionContact& x, const CollisionContact& y) { return x.depth > y.depth; });
}

GroupCollisionChecker::~GroupCollisionChecker() = default;

void GroupCollisionChecker::Prepare(const double* q_active) const {
  ++stamp_;
  for (std::size_t i = 0; i < active_.size(); ++i) q_full_[active_[i]] = q_active[i];
  // Forward kinematics of the moving bodies only (topological order: parents first).
  const auto& bodies = model_->bodies();
  for (int b : moving_bodies_) {
    const RigidBody& body = bodies[b];
    const RigidTransform& X_WP = X_WB_[body.parent];
    RigidTransform& X = X_WB_[b];
    const double q = q_full_[body.joint];
    const double c = std::cos(q), s = std::sin(q);
    const Eigen::Matrix3d R_WJ = X_WP.R * body.X_PJ.R;
    X.p.noalias() = X_WP.R * body.X_PJ.p;
    X.p += X_WP.p;
    if (body.prismatic) {
      X.R = R_WJ;
      X.p.noalias() += R_WJ * (body.axis * q);
    } else if (body.axis.x() == 0 && body.axis.y() == 0) {
      const double sz = body.axis.z() > 0 ? s : -s;
      X.R.col(0) = c * R_WJ.col(0) + sz * R_WJ.col(1);
      X.R.col(1) = -sz * R_WJ.col(0) + c * R_WJ.col(1);
      X.R.col(2) = R_WJ.col(2);
    } else {
      X.R.noalias() = R_WJ * Eigen::AngleAxisd(q, body.axis).toRotationMatrix();
    }
    bound_W_[b].noalias() = X.R * body.bound_center_B;
    bound_W_[b] += X.p;
  }
}

RigidTransform GroupCollisionChecker::LinkPoseW(int link) const {
  return X_WB_[model_->body_of_link(link)] * model_->X_BL(link);
}

bool GroupCollisionChecker::Confirms(int a, int b) const {
  if (!exact_) return false;
  return confirm_link_[a] || (b >= 0 && confirm_link_[b]);
}

bool GroupCollisionChecker::ConfirmObstacle(int link, int obstacle) const {
  const std::size_t columns = model_->robot().links().size() + obstacles_.size();
  const std::size_t key = link * columns + model_->robot().links().size() + obstacle;
  if (memo_stamp_[key] != stamp_) {
    memo_stamp_[key] = stamp_;
    memo_hit_[key] = exact_->LinkHitsObstacle(link, LinkPoseW(link), obstacle);
  }
  return memo_hit_[key];
}

bool GroupCollisionChecker::ConfirmLinks(int a, int b) const {
  if (a > b) std::swap(a, b);
  const std::size_t columns = model_->robot().links().size() + obstacles_.size();
  const std::size_t key = a * columns + b;
  if (memo_stamp_[key] != stamp_) {
    memo_stamp_[key] = stamp_;
    memo_hit_[key] = exact_->LinksHit(a, LinkPoseW(a), b, LinkPoseW(b));
  }
  return memo_hit_[key];
}

const Vector3& GroupCollisionChecker::Center(int sphere) const {
  // Moving spheres are posed lazily, one link cluster at a time, once per query.
  const auto& s = model_->spheres()[sphere];
  if (!is_moving_[s.body]) return centers_[sphere];
  const int c = cluster_of_sphere_[sphere];
  if (cluster_stamp_[c] != stamp_) {
    const SphereCluster& cl = model_->clusters()[c];
    const RigidTransform& X = X_WB_[s.body];
    for (int t = cl.sphere_begin; t < cl.sphere_end; ++t) {
      centers_[t].noalias() = X.R * model_->spheres()[t].p_BS;
      centers_[t] += X.p;
    }
    cluster_stamp_[c] = stamp_;
  }
  return centers_[sphere];
}

template <bool kReport>
bool GroupCollisionChecker::Run(const std::vector<int>& obstacle_bodies, const std::vector<PairTask>& pairs,
                                CollisionReport* report) const {
  const RobotCollisionModel& m = *model_;
  const auto& bodies = m.bodies();
  const auto& spheres = m.spheres();
  const auto& clusters = m.clusters();
  const auto& links = m.robot().links();
  const double link_pad = m.params().link_padding;
  const double self_pad = m.params().self_padding;
  bool hit = false;

  // Robot spheres against obstacles: body bounding sphere, then each link's cluster, then its spheres.
  for (int b : obstacle_bodies) {
    const RigidBody& body = bodies[b];
    const RigidTransform& X = X_WB_[b];
    const Vector3& bc = bound_W_[b];
    const bool several = body.cluster_end - body.cluster_begin > 1;
    for (const auto& o : obstacles_) {
      if (!internal::SphereHits(o, bc, body.bound_radius + link_pad)) continue;
      for (int c = body.cluster_begin; c < body.cluster_end; ++c) {
        const SphereCluster& cl = clusters[c];
        if (several && !internal::SphereHits(o, X * cl.center_B, cl.radius + link_pad)) continue;
        for (int s = cl.sphere_begin; s < cl.sphere_end; ++s) {
          if (!internal::SphereHits(o, Center(s), r_obstacle_[s])) continue;
          if (Confirms(cl.link, -1) && !ConfirmObstacle(cl.link, o.index)) break;  // the link's shapes are clear
          if constexpr (!kReport) return true;
          hit = true;
          AddContact(report, links[spheres[s].link].name, obstacle_names_[o.index], true,
                     internal::SpherePenetration(o, Center(s), r_obstacle_[s]));
        }
      }
    }
  }

  // Self-collision pairs outside the ACM, culled the same way on both sides.
  for (const PairTask& t : pairs) {
    const RigidBody& A = bodies[t.a];
    const RigidBody& B = bodies[t.b];
    const RigidTransform& XA = X_WB_[t.a];
    const Vector3& ca = bound_W_[t.a];
    if (t.b_static) {
      for (const auto& prim : statics_) {
        const StaticPrimitive& sp = m.static_primitives()[prim.index];
        if (sp.body != t.b) continue;
        if (!internal::SphereHits(prim, ca, A.bound_radius + self_pad)) continue;
        for (int c = A.cluster_begin; c < A.cluster_end; ++c) {
          const SphereCluster& cl = clusters[c];
          if (t.masked && m.link_allowed(cl.link, sp.link)) continue;
          if (!internal::SphereHits(prim, XA * cl.center_B, cl.radius + self_pad)) continue;
          for (int s = cl.sphere_begin; s < cl.sphere_end; ++s) {
            if (!internal::SphereHits(prim, Center(s), r_self_[s])) continue;
            if (Confirms(cl.link, sp.link) && !ConfirmLinks(cl.link, sp.link)) break;
            if constexpr (!kReport) return true;
            hit = true;
            AddContact(report, links[spheres[s].link].name, links[sp.link].name, false,
                       internal::SpherePenetration(prim, Center(s), r_self_[s]));
          }
        }
      }
    } else {
      const RigidTransform& XB = X_WB_[t.b];
      const Vector3& cb = bound_W_[t.b];
      if (!internal::SpheresHit(ca, A.bound_radius + self_pad, cb, B.bound_radius + self_pad)) continue;
      for (int c = A.cluster_begin; c < A.cluster_end; ++c) {
        const SphereCluster& cla = clusters[c];
        const Vector3 pa = XA * cla.center_B;
        if (!internal::SpheresHit(pa, cla.radius + self_pad, cb, B.bound_radius + self_pad)) continue;
        for (int d = B.cluster_begin; d < B.cluster_end; ++d) {
          const SphereCluster& clb = clusters[d];
          if (t.masked && m.link_allowed(cla.link, clb.link)) continue;
          if (!internal::SpheresHit(pa, cla.radius + self_pad, XB * clb.center_B, clb.radius + self_pad)) continue;
          bool clear = false;  // confirmed free on the exact shapes
          for (int s = cla.sphere_begin; s < cla.sphere_end && !clear; ++s) {
            const Vector3& ps = Center(s);
            for (int u = clb.sphere_begin; u < clb.sphere_end; ++u) {
              const Vector3& pu = Center(u);
              if (!internal::SpheresHit(ps, r_self_[s], pu, r_self_[u])) continue;
              if (Confirms(cla.link, clb.link) && !ConfirmLinks(cla.link, clb.link)) {
                clear = true;
                break;
              }
              if constexpr (!kReport) return true;
              hit = true;
              AddContact(report, links[spheres[s].link].name, links[spheres[u].link].name, false,
                         r_self_[s] + r_self_[u] - (ps - pu).norm());
            }
          }
        }
      }
    }
  }
  return hit;
}

bool GroupCollisionChecker::IsFree(const double* q_active) const {
  ++num_checks_;
  if (fixed_report_.in_collision) return false;
  Prepare(q_active);
  return !Run<false>(moving_geom_bodies_, pairs_, nullptr);
}

CollisionReport GroupCollisionChecker::Check(const VectorX& q_active, std::size_t max_contacts) const {
  if (q_active.size() != dim()) Throw("GroupCollisionChecker::Check: {} values for {} active joints", q_active.size(), dim());
  ++num_checks_;
  Prepare(q_active.data());
  CollisionReport report = fixed_report_;
  Run<true>(moving_geom_bodies_, pairs_, &report);
  std::sort(report.contacts.begin(), report.contacts.end(),
            [](const CollisionContact& x, const CollisionContact& y) { return x.depth > y.depth; });
  if (report.contacts.size() > max_contacts) report.contacts.resize(max_contacts);
  return report;
}

double GroupCollisionChecker::MotionBound(const double* a, const double* b) const {
  double bound = 0;
  for (const auto& chain : chains_) {
    double d = 0;
    for (int i : chain) d += std::abs(b[i] - a[i]) * lever_[i];
    bound = std::max(bound, d);
  }
  return bound;
}

int GroupCollisionChecker::MotionSteps(const double* a, const double* b, double resolution) const {
  const double steps = std::ceil(MotionBound(a, b) / resolution);
  return std::max(1, static_cast<int>(std::min(steps, 1e7)));
}

bool GroupCollisionChecker::IsMotionFree(const double* a, const double* b, double resolution) const {
  if (!IsFree(b)) return false;
  return internal::InteriorFreeBisection(a, b, dim(), MotionSteps(a, b, resolution), q_tmp_.data(),
                                         [this](const double* q) { return IsFree(q); });
}

bool GroupCollisionChecker::CheckMotionPrefix(const double* a, const double* b, double resolution,
                                              double* last_valid_fraction) const {
  return internal::PrefixFree(a, b, dim(), MotionSteps(a, b, resolution), q_tmp_.data(), last_valid_fraction,
                              [this](const double* q) { return IsFree(q); });
}

VectorX GroupCollisionChecker::FullConfiguration(const double* q_active) const {
  VectorX q = q_fixed_;
  for (std::size_t i = 0; i < active_.size(); ++i) q[active_[i]] = q_active[i];
  return q;
}

}  // namespace vsrrt
