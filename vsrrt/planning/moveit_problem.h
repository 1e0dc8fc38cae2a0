#pragma once
// A MoveIt problem (a PlanningScene and a MotionPlanRequest, as MotionBenchMaker writes them) made ready
// to plan for any robot description, checked the way MoveIt checks it, and judged valid or not in the
// exact model.

#include <functional>
#include <string>
#include <vector>

#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/planning/moveit_io.h"
#include "vsrrt/planning/planning_scene.h"
#include "vsrrt/robot/robot_description.h"

namespace vsrrt {

/// The collision settings MoveIt checks such problems with: no robot padding, and every sphere hit
/// confirmed on the links' exact shapes (the answer is the URDF geometry's, as FCL's in MoveIt).
CollisionModelParams MoveItCollisionParams();

/// MoveIt's geometry (no padding, the same ACM) as spheres only: no confirmation of sphere hits, static links
/// as spheres too. Conservative by the covers' excess; what BatchCollisionChecker runs in SIMD lanes.
CollisionModelParams MoveItSphereParams();

/// The two collision models `vsrrt plan` (and vsrrt.PlanningScene.load_moveit) tries on a MoveIt problem,
/// from `base` (its paddings and allowed links kept): the sphere covers alone (as MoveItSphereParams:
/// fast, conservative by the covers' excess), then every sphere hit confirmed on the exact link geometry
/// (as MoveItCollisionParams: MoveIt's answer).
struct SpheresThenExact {
  CollisionModelParams spheres;
  CollisionModelParams exact;
};
SpheresThenExact MoveItSpheresThenExact(const CollisionModelParams& base);

/// Plan() on `spheres`; when the covers refuse the start or the goal (kStartInCollision, kGoalInCollision),
/// the scene `exact()` returns (built only then; same obstacles, the exact model) answers: for a joint goal,
/// Plan() on the spheres between configurations near the refused ends that they accept (random ones 0.05 to
/// 1 rad away), each joined to its end by a straight motion free in the exact geometry; when none is found
/// (or for a pose goal), Plan() again on `exact()`. The message says which; the planning time and checks are
/// those of every attempt. `*used_exact` (optional): the exact geometry answered (the whole path is valid
/// in it).
PlanResult PlanSpheresThenExact(const PlanningScene& spheres, const std::function<const PlanningScene&()>& exact,
                                const PlanRequest& request, const PlannerParams& params, bool* used_exact = nullptr);

/// The planner settings `vsrrt plan` uses on a MoveIt problem where its config does not set them, over
/// `base`: FastRRTConnect, the request's allowed_planning_time (when > 0), range 0.5 rad (OMPL's default,
/// a fifth of the space's extent, makes long extensions the cluttered scenes refuse; 0.5 was the best of
/// 0.25 / 0.5 / 1 on the Baxter and Panda problems) and a 0.03 m motion resolution.
PlannerParams MoveItPlannerParams(const MoveItRequest& request, PlannerParams base = {});

/// A problem ready to plan: the obstacles and the scene's ACM in a planning scene of the robot, and the
/// request (group from group_name, start from the scene's robot state then start_state, goal from the
/// joint constraints; joints the group does not move stay at the start).
struct MoveItProblem {
  std::string scene_path, request_path;
  MoveItScene moveit_scene;
  MoveItRequest moveit_request;
  PlanningScene scene;
  PlanRequest request;
  std::vector<std::string> ignored_joints;  ///< Names in the files that are not movable joints of the robot.
};

/// Reads both files for `description` with `params` (the scene's allowed pairs are added to its
/// allowed_links). @throws vsrrt::Error naming the file and field on bad input.
MoveItProblem LoadMoveItProblem(const RobotDescription& description, const std::string& scene_path,
                                const std::string& request_path,
                                const CollisionModelParams& params = MoveItCollisionParams());

/// Why the problem has no solution in the exact model (FCL on the URDF shapes, no padding, the same ACM):
/// "start: link 'a' hits ..." or "goal: ...", or "" when start and goal are free there.
std::string ExactModelConflict(const MoveItProblem& problem);

/// Every (scene, request) pair under `dir` (recursively): files named scene<ID>.yaml and request<ID>.yaml
/// (or <level>_scene<ID>.yaml / <level>_request<ID>.yaml) in the same folder, sorted by path.
std::vector<std::pair<std::string, std::string>> FindMoveItProblems(const std::string& dir);

}  // namespace vsrrt
