#pragma once
// Self-filter: capsules around the segments joining consecutive joint origins of the robot's arms
// (nominal model, current joint positions), and a fast point-in-capsules test.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

class RobotModel;

/// The points within `radius` [m] of the segment [p0, p1] (a sphere when p0 == p1), in the world.
struct Capsule {
  Vector3 p0 = Vector3::Zero();
  Vector3 p1 = Vector3::Zero();
  double radius = 0;
  std::string link;  ///< The link this capsule covers (for messages and drawings).
  /// Distance [m] from p to the segment.
  double SegmentDistance(const Vector3& p) const;
};

/// Capsules for every arm of `params` at joint positions `q` of the nominal `model`, in the model's
/// root frame (= world): one per link on the chain from the child of its first movable joint on
/// (the torso and arm mount before it are body, not arm), from the link's origin to the next
/// link's origin, lengthened along itself over the link's shapes when radius_from_model (the tip's
/// runs along its z axis over its shapes, plus tip_extension). Radius: the
/// link's collision shapes (and those of links fixed to it off the chain; the tip's whole subtree)
/// when radius_from_model, else params.radius; link_radius overrides. With hand_link_capsules (and
/// radius_from_model) the tip covers its own shapes only and every link of its subtree with shapes
/// (gripper base, fingers) gets a capsule along the principal axis of its shapes, right after the
/// tip's. Padding is NOT included.
/// @throws vsrrt::Error when q.size() differs from the model's movable joints, q is not finite, or a
/// base/tip link is unknown or the tip is not below the base.
std::vector<Capsule> ArmCapsules(const RobotModel& model, const VectorX& q, const SelfFilterParams& params);

/// A set of capsules grown by a padding, with bounding boxes for quick rejection.
class CapsuleSet {
 public:
  CapsuleSet() = default;
  /// @param padding added to every radius [m].
  CapsuleSet(std::vector<Capsule> capsules, double padding);
  /// The same for points inside the box [region_lo, region_hi] only (the segmenter's crop box): a
  /// capsule whose padded bounding box misses the region is not tested, so Contains is false for
  /// every point outside the region, and exact inside it. capsules() keeps them all.
  CapsuleSet(std::vector<Capsule> capsules, double padding, const Eigen::Vector3f& region_lo,
             const Eigen::Vector3f& region_hi);

  /// True when p is within radius + padding of some capsule's segment.
  bool Contains(const Eigen::Vector3f& p) const {
    if (fast_.empty() || (p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
    return ContainsSlow(p);
  }
  const std::vector<Capsule>& capsules() const { return capsules_; }
  double padding() const { return padding_; }
  bool empty() const { return capsules_.empty(); }
  /// Capsules Contains tests (all of capsules(), or those near the region).
  std::size_t num_tested() const { return fast_.size(); }

 private:
  bool ContainsSlow(const Eigen::Vector3f& p) const;
  struct Fast {
    Eigen::Vector3f a, ab, lo, hi;
    float inv_len2, r2;
  };
  struct Group {  // bounding box of consecutive capsules (neighbours along an arm)
    Eigen::Vector3f lo, hi;
    std::size_t begin, end;
  };
  std::vector<Capsule> capsules_;
  std::vector<Fast> fast_;
  std::vector<Group> groups_;
  double padding_ = 0;
  Eigen::Vector3f lo_ = Eigen::Vector3f::Zero(), hi_ = Eigen::Vector3f::Zero();
};

}  // namespace vsrrt
