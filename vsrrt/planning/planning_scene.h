#pragma once
// The planning scene: the robot's collision model plus the obstacles of the world, with collision
// queries for whole-robot configurations that say which links and obstacles collide.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "vsrrt/planning/collision_object.h"
#include "vsrrt/planning/robot_collision_model.h"

namespace vsrrt {

/// One colliding pair: a robot link against an obstacle or another robot link.
struct CollisionContact {
  std::string link;            ///< Robot link name.
  std::string other;           ///< CollisionObject name, or the other robot link's name.
  bool with_obstacle = false;  ///< True: `other` is an obstacle; false: self-collision.
  double depth = 0;            ///< Penetration of the (padded) sphere model [m], > 0.
};

/// Result of a collision query.
struct CollisionReport {
  bool in_collision = false;
  std::vector<CollisionContact> contacts;  ///< One entry per (link, other) pair, deepest first.
  /// "link 'wrist' hits obstacle 'box_1' (depth 0.012 m); link 'hand' hits link 'base'", or "free".
  std::string Describe(std::size_t max_items = 4) const;
};

/// Robot collision model + obstacles. Queries take a full configuration q (RobotModel movable joints,
/// in q order) [rad]. Not thread-safe for concurrent modification; queries are const.
class PlanningScene {
 public:
  /// Builds the collision model of a robot description (URDF + SRDF) with `params`.
  /// @throws vsrrt::Error on invalid parameters.
  explicit PlanningScene(RobotDescription description, const CollisionModelParams& params = {});
  /// A robot without SRDF (its ACM is sampled: a few ms).
  explicit PlanningScene(std::shared_ptr<const RobotModel> robot, const CollisionModelParams& params = {});
  /// Shares an existing collision model.
  explicit PlanningScene(std::shared_ptr<const RobotCollisionModel> collision_model);

  const RobotModel& robot() const { return model_->robot(); }
  /// The robot's semantic description (empty groups when it has no SRDF).
  const Srdf& srdf() const { return model_->description().srdf; }
  const RobotCollisionModel& collision_model() const { return *model_; }
  const std::shared_ptr<const RobotCollisionModel>& collision_model_ptr() const { return model_; }

  /// Clears all obstacles and installs `obstacles` in one call; on an error the scene is unchanged.
  /// @throws vsrrt::Error naming an invalid obstacle or a duplicate name.
  void SetObstacles(std::vector<CollisionObject> obstacles);
  /// Adds one obstacle. @throws vsrrt::Error on an invalid obstacle or a duplicate name.
  void AddObstacle(const CollisionObject& obstacle);
  /// Removes all obstacles.
  void ClearObstacles() { obstacles_.clear(); ++version_; }
  const std::vector<CollisionObject>& obstacles() const { return obstacles_; }
  /// Increases whenever the obstacles change.
  std::uint64_t version() const { return version_; }

  /// True when q is free of obstacle collisions and of self-collisions outside the ACM.
  /// @throws vsrrt::Error when q has the wrong size.
  bool IsCollisionFree(const VectorX& q) const;
  /// All contacts at q (up to `max_contacts`). @throws vsrrt::Error when q has the wrong size.
  CollisionReport CheckCollision(const VectorX& q, std::size_t max_contacts = 32) const;
  /// True when every state along the straight motion q0 -> q1, sampled so that no robot point moves
  /// more than `resolution` [m] between samples (RobotCollisionModel::MotionBound), is free; q0 included.
  bool IsMotionFree(const VectorX& q0, const VectorX& q1, double resolution = 0.01) const;

  /// Checks q's size, finiteness and joint limits (tolerance [rad]).
  /// @throws vsrrt::Error "`what`: joint 'elbow' = 3.1 rad is outside [-0.05, 2.618]" and the like.
  void CheckConfiguration(const VectorX& q, const std::string& what, double tolerance = 1e-9) const;

 private:
  std::shared_ptr<const RobotCollisionModel> model_;
  std::vector<CollisionObject> obstacles_;
  std::uint64_t version_ = 0;
};

/// 0, 1, ..., n - 1: every movable joint of a robot with n of them, as a checker's group.
std::vector<int> AllJoints(int n);

}  // namespace vsrrt
