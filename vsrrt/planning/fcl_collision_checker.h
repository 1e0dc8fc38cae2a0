#pragma once
// An FCL-based collision checker over the same planning scene: the test oracle for the sphere checker
// and the baseline of the planning benchmark (FCL stays behind this header).

#include <memory>
#include <string>

#include "vsrrt/planning/planning_scene.h"

namespace vsrrt {

/// What the FCL checker puts in place of the robot.
enum class FclGeometry {
  /// The very spheres of RobotCollisionModel (and its exact static-link primitives), with the same
  /// padding semantics: an exact oracle for the sphere checker ("same geometry").
  kSpheres,
  /// The URDF collision primitives of the links (boxes, cylinders, spheres), like MoveIt's FCL checker.
  /// Padding grows each primitive (box extents + 2 pad, cylinder radius + pad and length + 2 pad,
  /// sphere radius + pad) instead of rounding it; with zero padding the geometry is exact.
  kLinkPrimitives,
};

/// "spheres" or "link_primitives".
std::string to_string(FclGeometry geometry);

/// Whole-robot collision checking with FCL (broadphase: dynamic AABB trees for robot and world;
/// self pairs filtered by the model's ACM). Copies the scene's obstacles when built. Not thread-safe.
class FclCollisionChecker {
 public:
  explicit FclCollisionChecker(const PlanningScene& scene, FclGeometry geometry = FclGeometry::kSpheres);
  ~FclCollisionChecker();
  FclCollisionChecker(const FclCollisionChecker&) = delete;
  FclCollisionChecker& operator=(const FclCollisionChecker&) = delete;

  FclGeometry geometry() const;
  /// True when the full configuration q [rad] is collision-free. @throws vsrrt::Error on a wrong size.
  bool IsFree(const VectorX& q);
  /// Contacts at q (one per link / other pair, depth from FCL when it reports one).
  CollisionReport Check(const VectorX& q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt
