#include "vsrrt/planning/moveit_problem.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <random>

#include <fmt/format.h>

#include "vsrrt/common/cpu_time.h"
#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/planning/batch_collision_checker.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/group_collision_checker.h"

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

namespace {

// A configuration near `q` (group values) that the spheres call free, reached from q by a straight motion
// free in the exact geometry: random directions at distances growing from 0.05 to 1 rad (the covers refuse
// contacts of a few centimetres at most; 500 tries escape 104 of the 105 refused Baxter dev plans of seeds
// 0-4). nullopt when none of the tries does.
std::optional<VectorX> EscapeTheCovers(const BatchCollisionChecker& spheres, const GroupCollisionChecker& exact,
                                       const VectorX& q, const VectorX& lower, const VectorX& upper,
                                       double resolution, std::mt19937_64& rng) {
  if (spheres.IsFree(q.data())) return q;
  if (!exact.IsFree(q)) return std::nullopt;
  std::normal_distribution<double> normal;
  constexpr int kTries = 500;
  for (int k = 0; k < kTries; ++k) {
    VectorX u(q.size());
    for (int i = 0; i < u.size(); ++i) u[i] = normal(rng);
    const double step = 0.05 + 0.95 * k / (kTries - 1);
    const VectorX near = (q + step * u.normalized()).cwiseMax(lower).cwiseMin(upper);
    if (spheres.IsFree(near.data()) && exact.IsMotionFree(q.data(), near.data(), resolution)) return near;
  }
  return std::nullopt;
}

// Plan() on the spheres between configurations near the start and the goal that they accept, each joined to
// its end by a motion checked in the exact geometry. The path is then valid in the exact geometry (the spheres
// contain it). False (nothing planned) for pose goals or when no escape is found.
bool PlanThroughEscapes(const PlanningScene& spheres, const PlanningScene& exact, const PlanRequest& request,
                        const PlannerParams& params, const PlanResult& refused, PlanResult* out) {
  if (request.goal_pose || refused.joints.empty()) return false;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  const RobotModel& model = spheres.robot();
  const std::vector<int>& joints = refused.joints;
  const std::vector<std::string> names = model.movable_joint_names();
  VectorX goal_full = request.start;
  for (const auto& [name, value] : request.goal_joints) goal_full[model.movable_index(model.JointIndex(name))] = value;
  VectorX lower(joints.size()), upper(joints.size()), start(joints.size()), goal(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = model.joints()[model.movable_joints()[joints[i]]];
    lower[i] = j.lower, upper[i] = j.upper;
    start[i] = request.start[joints[i]], goal[i] = goal_full[joints[i]];
  }
  // The spheres asked as the planner asks them (float lanes and their margin), so an escape it accepts is one
  // the planner accepts too.
  const BatchCollisionChecker on_spheres(spheres, joints, request.start);
  const GroupCollisionChecker on_exact(exact, joints, request.start);
  std::mt19937_64 rng(static_cast<std::uint64_t>(std::max<std::int64_t>(params.seed, 0)));
  const auto near_start = EscapeTheCovers(on_spheres, on_exact, start, lower, upper, params.motion_resolution_m, rng);
  const auto near_goal = near_start ? EscapeTheCovers(on_spheres, on_exact, goal, lower, upper, params.motion_resolution_m, rng)
                                    : std::nullopt;
  if (!near_goal) return false;
  PlanRequest inner = request;
  inner.start = on_exact.FullConfiguration(near_start->data());
  for (std::size_t i = 0; i < joints.size(); ++i) inner.goal_joints[names[joints[i]]] = (*near_goal)[i];
  const double search_s = SecondsSince(t0), search_cpu_s = ThreadCpuSeconds() - cpu0;
  PlannerParams within = params;  // the budget left
  within.time_limit_s = std::max(1e-3, params.time_limit_s - refused.planning_time_s - search_s);
  PlanResult r = Plan(spheres, inner, within);
  if (!r.ok()) return false;
  const auto join = [&](std::vector<VectorX>* path) {
    if (*near_start != start) path->insert(path->begin(), request.start);
    if (*near_goal != goal) path->push_back(goal_full);
  };
  join(&r.path);
  join(&r.raw_path);
  r.path_length_rad = PathLength(r.path);
  r.raw_path_length_rad = PathLength(r.raw_path);
  r.ee_path_length_m = LinkPathLength(exact.collision_model(), r.path, model.LinkIndex(r.tip_link));
  r.goal_states = {goal_full};
  r.planning_time_s += refused.planning_time_s + search_s;
  r.planning_cpu_s += refused.planning_cpu_s + search_cpu_s;
  r.collision_checks += refused.collision_checks;
  std::string ends;
  if (*near_start != start) ends = fmt::format("from {:.3f} rad off the start", (*near_start - start).norm());
  if (*near_goal != goal)
    ends += fmt::format("{}to {:.3f} rad off the goal", ends.empty() ? "" : " and ", (*near_goal - goal).norm());
  const std::string note = fmt::format(
      "the spheres refused it ({}); planned on them {}, joined to the end{} in MoveIt's exact geometry",
      refused.message, ends, *near_start != start && *near_goal != goal ? "s" : "");
  r.message = r.message.empty() ? note : r.message + "; " + note;
  *out = std::move(r);
  return true;
}

}  // namespace

PlanResult PlanSpheresThenExact(const PlanningScene& spheres, const std::function<const PlanningScene&()>& exact,
                                const PlanRequest& request, const PlannerParams& params, bool* used_exact) {
  PlanResult result = Plan(spheres, request, params);
  const bool refused = result.status == PlanStatus::kStartInCollision || result.status == PlanStatus::kGoalInCollision;
  if (used_exact) *used_exact = refused;
  if (!refused) return result;
  const PlanningScene& exact_scene = exact();  // built (the caller's cost) before the clock starts
  PlanResult escaped;
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  if (PlanThroughEscapes(spheres, exact_scene, request, params, result, &escaped)) return escaped;
  const double tried_s = SecondsSince(t0), tried_cpu_s = ThreadCpuSeconds() - cpu0;  // the escapes that failed
  const PlanResult first = result;
  result = Plan(exact_scene, request, params);
  result.planning_time_s += first.planning_time_s + tried_s;
  result.planning_cpu_s += first.planning_cpu_s + tried_cpu_s;
  result.collision_checks += first.collision_checks;
  const std::string note = "the spheres refused it (" + first.message + "); planned on MoveIt's exact geometry";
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
