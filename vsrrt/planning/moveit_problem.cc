#include "vsrrt/planning/moveit_problem.h"

#include <algorithm>
#include <filesystem>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/fcl_collision_checker.h"

namespace vsrrt {
namespace fs = std::filesystem;

CollisionModelParams MoveItCollisionParams() {
  CollisionModelParams p;
  p.link_padding = 0;
  p.self_padding = 0;
  p.exact_confirmation = ExactConfirmation::kAll;
  return p;
}

CollisionModelParams MoveItSphereParams() {
  CollisionModelParams p = MoveItCollisionParams();
  p.exact_confirmation = ExactConfirmation::kNone;
  p.exact_static_links = false;
  return p;
}

SpheresThenExact MoveItSpheresThenExact(const CollisionModelParams& base) {
  SpheresThenExact two{base, base};
  two.spheres.exact_confirmation = MoveItSphereParams().exact_confirmation;
  two.spheres.exact_static_links = MoveItSphereParams().exact_static_links;
  two.exact.exact_confirmation = MoveItCollisionParams().exact_confirmation;
  return two;
}

PlanResult PlanSpheresThenExact(const PlanningScene& spheres, const std::function<const PlanningScene&()>& exact,
                                const PlanRequest& request, const PlannerParams& params, bool* used_exact) {
  PlanResult result = Plan(spheres, request, params);
  const bool refused = result.status == PlanStatus::kStartInCollision || result.status == PlanStatus::kGoalInCollision;
  if (used_exact) *used_exact = refused;
  if (!refused) return result;
  const std::string why = result.message;
  result = Plan(exact(), request, params);
  const std::string note = "the spheres refused it (" + why + "); planned on MoveIt's exact geometry";
  result.message = result.message.empty() ? note : result.message + "; " + note;
  return result;
}

PlannerParams MoveItPlannerParams(const MoveItRequest& request, PlannerParams base) {
  base.planner = "FastRRTConnect";
  if (request.allowed_planning_time > 0) base.time_limit_s = request.allowed_planning_time;
  base.range = 0.5;
  base.motion_resolution_m = 0.03;
  return base;
}

MoveItProblem LoadMoveItProblem(const RobotDescription& description, const std::string& scene_path,
                                const std::string& request_path, const CollisionModelParams& params) {
  MoveItScene ms = LoadMoveItScene(scene_path);
  MoveItRequest mr = LoadMoveItRequest(request_path);
  CollisionModelParams p = params;
  for (const auto& pair : AllowedLinksIn(ms, *description.model)) p.allowed_links.push_back(pair);
  PlanningScene scene(description, p);
  scene.SetObstacles(ms.obstacles);
  std::vector<std::string> ignored;
  PlanRequest request = ToPlanRequest(mr, *description.model, ms.robot_state, &ignored);
  return {scene_path, request_path, std::move(ms), std::move(mr), std::move(scene), std::move(request), std::move(ignored)};
}

std::string ExactModelConflict(const MoveItProblem& problem) {
  const RobotModel& model = problem.scene.robot();
  FclCollisionChecker fcl(problem.scene, FclGeometry::kLinkPrimitives);
  const CollisionReport start = fcl.Check(problem.request.start);
  if (start.in_collision) return "start: " + start.Describe();
  VectorX goal = problem.request.start;
  for (const auto& [name, value] : problem.request.goal_joints) {
    const auto j = model.FindJoint(name);
    if (!j || model.movable_index(*j) < 0) Throw("{}: goal joint '{}' is not a movable joint of '{}'", problem.request_path, name, model.name());
    goal[model.movable_index(*j)] = value;
  }
  const CollisionReport g = fcl.Check(goal);
  if (g.in_collision) return "goal: " + g.Describe();
  return "";
}

std::vector<std::pair<std::string, std::string>> FindMoveItProblems(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) Throw("'{}' is not a folder of MoveIt problems", dir);
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const auto at = name.find("scene");
    if (at == std::string::npos || entry.path().extension() != ".yaml") continue;
    const fs::path request = entry.path().parent_path() / (name.substr(0, at) + "request" + name.substr(at + 5));
    if (fs::is_regular_file(request, ec)) out.emplace_back(entry.path().string(), request.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace vsrrt
