#pragma once
// MoveIt interop: PlanningScene YAML (world.collision_objects with box / cylinder / sphere primitives)
// to obstacles, and MotionPlanRequest YAML (start joint state, joint goal constraints, group) to a
// PlanRequest. Frames: objects must be in the planning frame "world" (= the robot's root link = our W).

#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/planning/collision_object.h"

namespace vsrrt {

/// What we read from a MoveIt PlanningScene.
struct MoveItScene {
  std::string name;                             ///< The scene's `name` (may be empty).
  std::vector<CollisionObject> obstacles;              ///< One per primitive: name = object id, or "id/k" when it has several.
  std::map<std::string, double> robot_state;    ///< robot_state.joint_state by name [rad] (may be empty).
  /// Link pairs the scene's allowed_collision_matrix allows (entry_names x entry_values, by name).
  std::vector<std::pair<std::string, std::string>> allowed_collisions;
};

/// The scene's allowed pairs between links that `model` has with collision geometry (for
/// CollisionModelParams::allowed_links, so that MoveIt's ACM of the problem applies).
std::vector<std::pair<std::string, std::string>> AllowedLinksIn(const MoveItScene& scene, const RobotModel& model);

/// Parses a PlanningScene node. Each object's pose X_WO (field `pose`, identity when absent) is
/// composed with each primitive_poses[k]; positions as [x, y, z] or {x, y, z}, orientations as
/// [x, y, z, w] or {x, y, z, w} (ROS order). Dimensions: box [x, y, z], sphere [r], cylinder [height, radius].
/// Every obstacle gets `padding` [m].
/// @throws vsrrt::Error naming `context` when the node is not a planning scene (no world.collision_objects),
/// or naming the object and field on an unsupported primitive (cone, mesh, plane), a bad size or frame.
MoveItScene ParseMoveItScene(const YAML::Node& node, const std::string& context, double padding = 0);

/// Reads ParseMoveItScene from a file. @throws vsrrt::Error naming the file.
MoveItScene LoadMoveItScene(const std::string& path, double padding = 0);

/// What we read from a MoveIt MotionPlanRequest.
struct MoveItRequest {
  std::string group;                           ///< group_name.
  std::string planner_id;                      ///< planner_id (e.g. "RRTConnectkConfigDefault"), may be empty.
  double allowed_planning_time = 0;            ///< [s], 0 when absent.
  std::map<std::string, double> start;         ///< start_state.joint_state by name [rad].
  std::map<std::string, double> goal;          ///< goal_constraints[0].joint_constraints by name [rad].
  int num_goal_constraints = 0;                ///< How many goal constraint sets the request had (we use the first).
};

/// Parses a MotionPlanRequest node.
/// @throws vsrrt::Error naming `context` and the field when it is not a request with joint goal constraints.
MoveItRequest ParseMoveItRequest(const YAML::Node& node, const std::string& context);

/// Reads ParseMoveItRequest from a file. @throws vsrrt::Error naming the file.
MoveItRequest LoadMoveItRequest(const std::string& path);

/// A PlanRequest from a MoveIt request: the start is the scene's robot_state overridden by the request's
/// start_state (model joints named by neither: 0 clamped to the limits); names that are not movable joints
/// of `model` (fingers, virtual joints) are skipped and listed in `ignored`.
PlanRequest ToPlanRequest(const MoveItRequest& request, const RobotModel& model,
                          const std::map<std::string, double>& scene_state = {},
                          std::vector<std::string>* ignored = nullptr);

}  // namespace vsrrt
