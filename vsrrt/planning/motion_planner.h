#pragma once
// Joint-space motion planning with OMPL (kept inside the .cc): a planning group moves from a start
// configuration to a goal given as joint values or as a pose of the group's tip link (IK gives several
// goal states), around the planning scene's obstacles; the path is simplified and checked again.
//
// Seeding: OMPL draws every generator's seed from one process-global seed generator. Plan() re-seeds
// it with `seed + 1` before it creates any OMPL object, so one Plan() call is reproducible on its own
// (same scene, request, parameters and seed => same path), whatever ran before in the process. This
// is process-global state: do not call Plan() from several threads at once.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/planning_scene.h"

namespace vsrrt {

/// Which collision checker answers OMPL's validity queries.
enum class CollisionBackend {
  kSpheres,         ///< GroupCollisionChecker (the fast one; default).
  kFclSpheres,      ///< FCL on the same spheres (FclGeometry::kSpheres).
  kFclPrimitives,   ///< FCL on the URDF link primitives (FclGeometry::kLinkPrimitives): the baseline.
};

/// "spheres", "fcl_spheres", "fcl_primitives".
std::string to_string(CollisionBackend backend);

/// Planner settings. Defaults: RRT-Connect (FastRRTConnect: balanced trees on the SIMD checker, the fastest),
/// 1 s, seed 0, 2 cm motion resolution, simplification on.
struct PlannerParams {
  /// FastRRTConnect or an OMPL name (see PlannerNames()); a MoveIt "...kConfigDefault" suffix is ignored.
  std::string planner = "FastRRTConnect";
  double time_limit_s = 1.0;           ///< Budget of the planner's solve() [s] (asymptotically optimal planners use it all).
  std::int64_t seed = 0;               ///< In [0, 2^32 - 2]; OMPL's seed generator gets seed + 1. -1: leave OMPL unseeded.
  double range = 0;                    ///< Max extension [rad] of tree planners; 0 keeps OMPL's default.
  double goal_bias = 0.05;             ///< Goal sampling probability of planners that have one.
  std::map<std::string, std::string> planner_params;  ///< Further OMPL planner parameters by name.
  /// No robot point moves more than this between checked states [m]. At 2 x link_padding (the default
  /// pair) no point of the unpadded robot can touch an obstacle between two free checked states.
  double motion_resolution_m = 0.02;
  bool simplify = true;                ///< Shortcut and smooth the path (OMPL PathSimplifier), then re-check it.
  double simplify_time_s = 0.1;        ///< Budget of the simplification [s].
  int ik_solutions = 8;                ///< Distinct IK solutions wanted for a pose goal (goal states).
  int ik_attempts_per_solution = 10;   ///< IK seeds tried per wanted solution.
  CollisionBackend collision_backend = CollisionBackend::kSpheres;
};

/// Reads PlannerParams from YAML (fields as in the struct; collision_backend by its to_string name).
/// @throws vsrrt::Error naming `context` and the field on a bad value.
PlannerParams ParsePlannerParams(const YAML::Node& node, const std::string& context);

/// JSON of the parameters (for run records).
nlohmann::json ToJson(const PlannerParams& params);

/// Planner names Plan() accepts: OMPL's RRT, RRTstar, RRTConnect, InformedRRTstar, BITstar, PRMstar and more,
/// and BalancedRRTConnect (ours: RRT-Connect growing the smaller tree; solves goals in pockets that OMPL's
/// RRTConnect, alternating its trees, does not; parameters "range", "larger_tree_period").
std::vector<std::string> PlannerNames();

/// A planning problem. Exactly one of goal_joints / goal_pose is set.
struct PlanRequest {
  std::string group;                           ///< A group of the robot's SRDF (see PlanningGroupNames()).
  VectorX start;                               ///< Full start configuration [rad] (RobotModel movable-joint order).
  std::map<std::string, double> goal_joints;   ///< Goal values [rad] by joint name; group joints not named keep their start value.
  std::optional<Pose> goal_pose;               ///< Goal pose X_WT of `tip_link` in the world.
  std::string tip_link;                        ///< Link of the pose goal; empty: the group's tip_link.
};

/// Outcome of Plan().
enum class PlanStatus {
  kSuccess,           ///< A collision-free path reaches the goal.
  kInvalidInput,      ///< Start or goal outside the joint limits (the message names the joint).
  kStartInCollision,  ///< The start configuration collides (message: links and obstacle).
  kGoalInCollision,   ///< Every goal configuration collides (message: links and obstacle of the first).
  kNoIkSolution,      ///< No IK solution for the goal pose (out of reach or blocked by joint limits).
  kTimeout,           ///< Nothing found within the time limit.
  kApproximateOnly,   ///< Only a path ending short of the goal was found (path returned, flagged).
  kPlannerFailure,    ///< OMPL reported another failure (message says which).
};

/// "success", "invalid_input", "start_in_collision", "goal_in_collision", "no_ik_solution", "timeout",
/// "approximate_only", "planner_failure".
std::string to_string(PlanStatus status);

/// Result of Plan(). Paths hold full configurations (the group's joints changing, the others at start).
struct PlanResult {
  PlanStatus status = PlanStatus::kPlannerFailure;
  std::string message;                 ///< Why, for every status other than success (and notes on success).
  std::string planner;                 ///< OMPL name used.
  std::string group;
  std::vector<int> joints;             ///< The group's joints (indices into q).
  std::string tip_link;
  std::vector<VectorX> path;           ///< Final waypoints [rad] (simplified when enabled and still valid).
  std::vector<VectorX> raw_path;       ///< Waypoints as the planner returned them [rad].
  std::vector<VectorX> goal_states;    ///< Collision-free goal configurations offered to the planner [rad].
  bool simplified = false;             ///< True when `path` is the simplified path (it passed the re-check).
  double ik_time_s = 0;                ///< IK for a pose goal [s].
  double planning_time_s = 0;          ///< Planner setup + solve [s].
  double planning_cpu_s = 0;           ///< This thread's CPU time over planning_time_s [s] (other load excluded).
  double simplify_time_s = 0;          ///< Simplification + re-check [s].
  double raw_path_length_rad = 0;      ///< Joint-space length of raw_path [rad].
  double path_length_rad = 0;          ///< Joint-space length of path [rad].
  double ee_path_length_m = 0;         ///< Length of the tip link's path along `path` [m].
  double goal_distance_rad = 0;        ///< For kApproximateOnly: joint distance of the path end to the goal [rad].
  std::uint64_t collision_checks = 0;  ///< State checks made (planning + simplification).
  CollisionReport collision;           ///< Start or goal contacts for the collision statuses.
  bool ok() const { return status == PlanStatus::kSuccess; }
};

/// JSON of a result (status, message, times, lengths, waypoints by joint name).
nlohmann::json ToJson(const PlanResult& result, const RobotModel& model);

/// Plans `request` in `scene` with `params`. Returns a status for planning outcomes.
/// @throws vsrrt::Error on malformed input: unknown group, planner, planner parameter or joint name,
/// a joint not in the group, a start of the wrong size or with NaN, a NaN goal value or pose, both or
/// neither goal given, a tip link the group does not move, invalid parameters.
PlanResult Plan(const PlanningScene& scene, const PlanRequest& request, const PlannerParams& params = {});

/// Joint-space length [rad] of a polyline of configurations.
double PathLength(const std::vector<VectorX>& path);

/// Length [m] of the path of `link` along the polyline, each segment sampled so that the link moves at
/// most `resolution` [m] between samples (by the model's lever-arm bound, 2-6x loose: the chords are a few
/// mm; on a curve of radius 10 cm a 2 cm chord is 0.2 % shorter than its arc).
double LinkPathLength(const RobotCollisionModel& model, const std::vector<VectorX>& path, int link,
                      double resolution = 0.02);

}  // namespace vsrrt
