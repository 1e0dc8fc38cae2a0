#include "vsrrt/perception/self_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {
namespace {

// Points that bound a shape (box corners, cylinder rims), and a radius to add (spheres), in the root.
void ShapeSamples(const Shape& s, const Pose& X_WL, std::vector<std::pair<Vector3, double>>* out) {
  const Pose X_WS = X_WL * s.X_LS;
  switch (s.type) {
    case ShapeType::kBox:
      for (int i = 0; i < 8; ++i) {
        const Vector3 c((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
        out->push_back({X_WS * Vector3(c.cwiseProduct(s.size)), 0.0});
      }
      break;
    case ShapeType::kCylinder: {
      // A 32-gon circumscribing each rim (radius / cos(pi/32)) so the samples bound the cylinder.
      const int kN = 32;
      const double r = s.size.x() / std::cos(M_PI / kN), h = s.size.y() / 2;
      for (int k = 0; k < kN; ++k) {
        const double a = 2 * M_PI * k / kN;
        for (double z : {-h, h}) out->push_back({X_WS * Vector3(r * std::cos(a), r * std::sin(a), z), 0.0});
      }
      break;
    }
    case ShapeType::kSphere:
      out->push_back({X_WS.translation(), s.size.x()});
      break;
    case ShapeType::kMesh:
      // A capsule around every vertex bounds the mesh (a segment's distance is convex).
      if (s.mesh)
        for (const Vector3& v : s.mesh->vertices) out->push_back({X_WS * v, 0.0});
      break;
  }
}

// Links fixed to `link` that are not on the chain (recursively through fixed joints), or the whole
// subtree when `all`.
void AttachedLinks(const RobotModel& model, int link, const std::vector<bool>& on_chain, bool all, std::vector<int>* out) {
  for (int j : model.links()[link].child_joints) {
    const Joint& joint = model.joints()[j];
    if (on_chain[joint.child_link]) continue;
    if (!all && joint.type != JointType::kFixed) continue;
    out->push_back(joint.child_link);
    AttachedLinks(model, joint.child_link, on_chain, all, out);
  }
}

// Radius covering every sample (points plus their own radius) around the capsule's segment.
double CoveringRadius(const Capsule& c, const std::vector<std::pair<Vector3, double>>& samples) {
  double radius = 0;
  for (const auto& [p, r] : samples) radius = std::max(radius, c.SegmentDistance(p) + r);
  return radius;
}

// A capsule along the principal axis of the samples (the longest direction of a link's shapes),
// spanning their extent along it, with the radius that covers them all.
Capsule FitCapsule(const std::vector<std::pair<Vector3, double>>& samples, const std::string& link) {
  Capsule c;
  c.link = link;
  Vector3 mean = Vector3::Zero();
  for (const auto& [p, r] : samples) mean += p;
  mean /= double(samples.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& [p, r] : samples) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Vector3 axis = eig.eigenvectors().col(2);  // largest eigenvalue last
  double lo = 0, hi = 0;
  for (const auto& [p, r] : samples) {
    lo = std::min(lo, (p - mean).dot(axis));
    hi = std::max(hi, (p - mean).dot(axis));
  }
  c.p0 = mean + lo * axis;
  c.p1 = mean + hi * axis;
  c.radius = CoveringRadius(c, samples);
  return c;
}

}  // namespace

double Capsule::SegmentDistance(const Vector3& p) const {
  const Vector3 ab = p1 - p0;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - p0).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (p0 + t * ab)).norm();
}

std::vector<Capsule> ArmCapsules(const RobotModel& model, const VectorX& q, const SelfFilterParams& params) {
  const std::size_t dof = model.movable_joints().size();
  if (std::size_t(q.size()) != dof)
    Throw("self-filter: got {} joint positions, but the robot model '{}' has {} movable joints", q.size(),
          model.name(), dof);
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      Throw("self-filter: joint '{}' has a non-finite position {}", model.joints()[model.movable_joints()[i]].name, q[i]);
  const std::vector<Pose> X_WL = model.LinkPoses(q);
  std::vector<Capsule> capsules;
  for (const ArmChainSpec& arm : params.arms) {
    const std::optional<int> base = model.FindLink(arm.base_link);
    const std::optional<int> tip = model.FindLink(arm.tip_link);
    if (!base) Throw("self-filter: base link '{}' is not in the robot model '{}'", arm.base_link, model.name());
    if (!tip) Throw("self-filter: tip link '{}' is not in the robot model '{}'", arm.tip_link, model.name());
    // The chain from the tip up to the base.
    std::vector<int> chain{*tip};
    while (chain.back() != *base) {
      const int j = model.links()[chain.back()].parent_joint;
      if (j < 0) Throw("self-filter: tip link '{}' is not below base link '{}'", arm.tip_link, arm.base_link);
      chain.push_back(model.joints()[j].parent_link);
    }
    std::reverse(chain.begin(), chain.end());  // base, ..., tip
    std::vector<bool> on_chain(model.links().size(), false);
    for (int l : chain) on_chain[l] = true;

    // Capsules start at the child of the chain's first movable joint: the links before it (torso,
    // arm mount) are the robot's body, not the arm.
    std::size_t first = chain.size();
    for (std::size_t k = 1; k < chain.size(); ++k)
      if (model.joints()[model.links()[chain[k]].parent_joint].type != JointType::kFixed) {
        first = k;
        break;
      }
    if (first == chain.size())
      Throw("self-filter: the chain from '{}' to '{}' has no movable joint", arm.base_link, arm.tip_link);
    for (std::size_t k = first; k < chain.size(); ++k) {
      const int link = chain[k];
      const bool is_tip = k + 1 == chain.size();
      // The hand (the tip's subtree: gripper, fingers) gets its own capsules when fitted per link.
      const bool hand_per_link = is_tip && params.hand_link_capsules && params.radius_from_model;
      std::vector<int> covered{link};
      if (!hand_per_link) AttachedLinks(model, link, on_chain, is_tip, &covered);
      std::vector<std::pair<Vector3, double>> samples;
      for (int l : covered)
        for (const Shape& s : model.links()[l].collision) ShapeSamples(s, X_WL[l], &samples);

      Capsule c;
      c.link = model.links()[link].name;
      c.p0 = X_WL[link].translation();
      if (!is_tip) {
        c.p1 = X_WL[chain[k + 1]].translation();
        // Shapes fixed to the link can run past the next joint (an upper arm or forearm
        // cylinders hang on the short s1 -> e0 and e1 -> w0 links): lengthen the segment along its
        // own direction over them, so the radius stays the arm's, not the length of the overhang.
        const double length = (c.p1 - c.p0).norm();
        if (params.radius_from_model && length > 1e-9) {
          const Vector3 dir = (c.p1 - c.p0) / length;
          double reach = length;
          for (const auto& [p, r] : samples) reach = std::max(reach, (p - c.p0).dot(dir));
          c.p1 = c.p0 + dir * reach;
        }
      } else {
        // Along the tip's z axis over its shapes, then the extension.
        const Vector3 z = X_WL[link].linear().col(2);
        double reach = 0;
        for (const auto& [p, r] : samples) reach = std::max(reach, (p - c.p0).dot(z) + r);
        c.p1 = c.p0 + z * (reach + params.tip_extension);
      }
      double radius = params.radius;
      if (params.radius_from_model && !samples.empty()) radius = CoveringRadius(c, samples);
      if (auto it = params.link_radius.find(c.link); it != params.link_radius.end()) radius = it->second;
      c.radius = radius;
      capsules.push_back(c);

      if (hand_per_link) {
        std::vector<int> hand;
        AttachedLinks(model, link, on_chain, /*all=*/true, &hand);
        for (int l : hand) {
          std::vector<std::pair<Vector3, double>> own;
          for (const Shape& s : model.links()[l].collision) ShapeSamples(s, X_WL[l], &own);
          if (own.empty()) continue;
          Capsule h = FitCapsule(own, model.links()[l].name);
          if (auto it = params.link_radius.find(h.link); it != params.link_radius.end()) h.radius = it->second;
          capsules.push_back(h);
        }
      }
    }
  }
  return capsules;
}

CapsuleSet::CapsuleSet(std::vector<Capsule> capsules, double padding)
    : CapsuleSet(std::move(capsules), padding, Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity()),
                 Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity())) {}

CapsuleSet::CapsuleSet(std::vector<Capsule> capsules, double padding, const Eigen::Vector3f& region_lo,
                       const Eigen::Vector3f& region_hi)
    : capsules_(std::move(capsules)), padding_(padding) {
  lo_.setConstant(std::numeric_limits<float>::infinity());
  hi_.setConstant(-std::numeric_limits<float>::infinity());
  for (const Capsule& c : capsules_) {
    Fast f;
    const float r = float(c.radius + padding);
    f.a = c.p0.cast<float>();
    f.ab = (c.p1 - c.p0).cast<float>();
    const float len2 = f.ab.squaredNorm();
    f.inv_len2 = len2 > 0 ? 1.f / len2 : 0.f;
    f.r2 = r * r;
    f.lo = c.p0.cwiseMin(c.p1).cast<float>() - Eigen::Vector3f::Constant(r);
    f.hi = c.p0.cwiseMax(c.p1).cast<float>() + Eigen::Vector3f::Constant(r);
    // Contains accepts a point inside f's box only: a box that misses the region holds none of its points.
    if ((f.hi.array() < region_lo.array()).any() || (f.lo.array() > region_hi.array()).any()) continue;
    lo_ = lo_.cwiseMin(f.lo);
    hi_ = hi_.cwiseMax(f.hi);
    fast_.push_back(f);
  }
  // Groups of up to 3 consecutive capsules: a point far from an arm segment skips it in one test.
  constexpr std::size_t kGroup = 3;
  for (std::size_t b = 0; b < fast_.size(); b += kGroup) {
    Group g{fast_[b].lo, fast_[b].hi, b, std::min(fast_.size(), b + kGroup)};
    for (std::size_t k = b; k < g.end; ++k) {
      g.lo = g.lo.cwiseMin(fast_[k].lo);
      g.hi = g.hi.cwiseMax(fast_[k].hi);
    }
    groups_.push_back(g);
  }
}

bool CapsuleSet::ContainsSlow(const Eigen::Vector3f& p) const {
  for (const Group& g : groups_) {
    if ((p.array() < g.lo.array()).any() || (p.array() > g.hi.array()).any()) continue;
    for (std::size_t k = g.begin; k < g.end; ++k) {
      const Fast& f = fast_[k];
      if ((p.array() < f.lo.array()).any() || (p.array() > f.hi.array()).any()) continue;
      const Eigen::Vector3f ap = p - f.a;
      const float t = std::clamp(ap.dot(f.ab) * f.inv_len2, 0.f, 1.f);
      if ((ap - t * f.ab).squaredNorm() <= f.r2) return true;
    }
  }
  return false;
}

}  // namespace vsrrt
