#pragma once
// An FCL-based collision checker over the same planning scene: the test oracle for the sphere checker
// and the baseline of the planning benchmark (FCL stays behind this header).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsrrt/planning/planning_scene.h"

namespace vsrrt {

/// What the FCL checker puts in place of the robot.
enum class FclGeometry {
  /// The very spheres of RobotCollisionModel (and its exact static-link primitives), with the same
  /// padding semantics: an exact oracle for the sphere checker ("same geometry").
  kSpheres,
  /// The URDF collision shapes of the links (boxes, cylinders, spheres, meshes as BVH surfaces), like
  /// MoveIt's FCL checker. Padding grows each primitive (box extents + 2 pad, cylinder radius + pad and
  /// length + 2 pad, sphere radius + pad) instead of rounding it; meshes do not grow. With zero padding
  /// the geometry is exact.
  kLinkPrimitives,
};

/// "spheres" or "link_primitives".
std::string to_string(FclGeometry geometry);

/// Whether two collision objects meet (FCL; meshes as BVH surfaces), the primitives grown by their
/// paddings and `extra_padding` [m] (box extents + 2 pad, cylinder radius + pad and length + 2 pad, sphere
/// radius + pad: a superset of the rounded padding; a mesh cannot grow, so its padding goes to the
/// other object). Returns the penetration depth FCL reports [m] (>= 0), or nullopt when free.
std::optional<double> FclPenetration(const CollisionObject& a, const CollisionObject& b, double extra_padding = 0);

/// Exact tests of links' URDF collision shapes (FCL; meshes as BVH surfaces), for confirming the sphere
/// checker's hits (CollisionModelParams::exact_confirmation). Paddings: against an obstacle, the obstacle
/// (a primitive) grows by `link_padding` plus its own; between links, primitives grow by `self_padding`
/// and a pair with a mesh (which cannot grow) hits when closer than twice the self padding (FCL distance).
/// Queries are const; not thread-safe.
class FclLinkShapes {
 public:
  FclLinkShapes(const RobotCollisionModel& model, const std::vector<CollisionObject>& obstacles, double link_padding,
                double self_padding);
  ~FclLinkShapes();
  FclLinkShapes(const FclLinkShapes&) = delete;
  FclLinkShapes& operator=(const FclLinkShapes&) = delete;

  /// True when the link has a collision mesh.
  bool has_mesh(int link) const;
  /// True when the link's shapes at X_WL [m] meet obstacle `obstacle` (index into the obstacles given).
  bool LinkHitsObstacle(int link, const RigidTransform& X_WL, int obstacle) const;
  /// True when the shapes of links a and b at their poses meet (padded as above).
  bool LinksHit(int a, const RigidTransform& X_WA, int b, const RigidTransform& X_WB) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Collision checking with FCL, configured as an FCL user would for a planning group: the robot objects
/// that no active joint moves are posed once at q_fixed and, with the obstacles, form one dynamic AABB
/// tree that is never refitted; their pairs are checked once when built. Per query only the moving
/// objects are posed, each queried against that tree, then the moving self pairs (pre-filtered by the
/// model's ACM) after an AABB test; a yes/no query stops at the first contact. Copies the scene's
/// obstacles when built. Not thread-safe.
class FclCollisionChecker {
 public:
  /// Whole robot: every movable joint is active.
  explicit FclCollisionChecker(const PlanningScene& scene, FclGeometry geometry = FclGeometry::kSpheres);
  /// Specialized for the movable joints `active` (indices into the full q); the others stay at q_fixed [rad].
  /// @throws vsrrt::Error on an invalid or repeated index, or a q_fixed of the wrong size / not finite.
  FclCollisionChecker(const PlanningScene& scene, FclGeometry geometry, std::vector<int> active, const VectorX& q_fixed);
  ~FclCollisionChecker();
  FclCollisionChecker(const FclCollisionChecker&) = delete;
  FclCollisionChecker& operator=(const FclCollisionChecker&) = delete;

  FclGeometry geometry() const;
  /// True when the full configuration q [rad] is collision-free; only the active joints' values are
  /// read (the others are q_fixed's). @throws vsrrt::Error on a wrong size.
  bool IsFree(const VectorX& q);
  /// Contacts at q (one per link / other pair, depth from FCL when it reports one), the fixed part's included.
  CollisionReport Check(const VectorX& q);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt
