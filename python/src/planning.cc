// vsrrt.PlanningScene, vsrrt.plan and the MoveIt readers (vsrrt/planning).
#include <chrono>

#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "python/src/conversions.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/planning/moveit_io.h"
#include "vsrrt/planning/moveit_problem.h"
#include "vsrrt/planning/motion_planner.h"

namespace vsrrt::python {
namespace {

// A dict of parameters as the YAML node the stages' parsers read (JSON is YAML).
YAML::Node ToYaml(py::handle dict, const std::string& what) {
  if (dict.is_none()) return YAML::Node();
  if (!py::isinstance<py::dict>(dict)) Throw("{}: expected a dict", what);
  return YAML::Load(ToJson(dict, what).dump());
}

// vsrrt.PlanningScene: the robot's collision model (rebuilt when its parameters change, e.g. a MoveIt
// scene's allowed pairs) and the obstacles.
struct SceneState {
  std::shared_ptr<RobotHandle> robot;
  CollisionModelParams params;
  std::unique_ptr<PlanningScene> scene;
  std::map<std::string, double> robot_state;  ///< A MoveIt scene's robot state [rad] (may be empty).
  /// After load_moveit: the exact model plan() falls back to when the spheres refuse the start or the goal
  /// (as `vsrrt plan --moveit-scene`), and its scene, built on first use.
  std::optional<CollisionModelParams> exact_params;
  std::unique_ptr<PlanningScene> exact_scene;

  void Rebuild() {
    std::vector<CollisionObject> obstacles = scene ? scene->obstacles() : std::vector<CollisionObject>{};
    auto fresh = std::make_unique<PlanningScene>(robot->description, params);
    fresh->SetObstacles(std::move(obstacles));
    scene = std::move(fresh);
    exact_scene.reset();
  }
  void SetObstacles(std::vector<CollisionObject> obstacles) {
    scene->SetObstacles(std::move(obstacles));
    exact_scene.reset();
  }
  const PlanningScene& ExactScene() {
    if (!exact_scene) {
      exact_scene = std::make_unique<PlanningScene>(robot->description, *exact_params);
      exact_scene->SetObstacles(scene->obstacles());
    }
    return *exact_scene;
  }
  // Plan() as `vsrrt plan` does: on the spheres, then the exact model when they refuse (MoveIt scenes).
  PlanResult PlanOn(const PlanRequest& request, const PlannerParams& p, bool* used_exact = nullptr) {
    if (!exact_params) {
      if (used_exact) *used_exact = false;
      return Plan(*scene, request, p);
    }
    return PlanSpheresThenExact(*scene, [this]() -> const PlanningScene& { return ExactScene(); }, request, p, used_exact);
  }
};
using SceneStatePtr = std::shared_ptr<SceneState>;

// Obstacles from a list of CollisionObject, segment()'s Obstacle (boxes, names kept) or dicts in the
// format of obstacles.json entries (CollisionObjectsFromJson).
std::vector<CollisionObject> ToCollisionObjectList(py::handle items) {
  if (!py::isinstance<py::sequence>(items) || py::isinstance<py::str>(items))
    Throw("obstacles: expected a list of CollisionObject, Obstacle or dict");
  std::vector<CollisionObject> out;
  std::size_t k = 0;
  for (py::handle item : items) {
    if (py::isinstance<CollisionObject>(item)) {
      out.push_back(item.cast<CollisionObject>());
    } else if (py::isinstance<Obstacle>(item)) {
      out.push_back(ToCollisionObjects({item.cast<Obstacle>()}).front());
    } else if (py::isinstance<py::dict>(item)) {
      const std::string what = fmt::format("obstacles[{}]", k);
      out.push_back(CollisionObjectsFromJson(nlohmann::json::array({ToJson(item, what)}), what).front());
    } else {
      Throw("obstacles[{}]: expected a CollisionObject, an Obstacle or a dict, got {}", k,
            std::string(py::str(py::type::of(item))));
    }
    ++k;
  }
  return out;
}

// plan()'s arguments as the request and parameters Plan() takes (`params`, then the keywords over it).
PlanRequest ToPlanCall(const SceneState& scene, py::handle start, py::handle goal_pose, py::handle goal_joints,
                       py::handle planner, py::handle time, std::int64_t seed, const std::string& group,
                       const std::string& tip_link, py::handle range, py::handle params, PlannerParams* p) {
  const RobotModel& model = scene.robot->model();
  *p = ParsePlannerParams(ToYaml(params, "params"), "params");
  if (!planner.is_none()) p->planner = planner.cast<std::string>();
  if (!time.is_none()) p->time_limit_s = time.cast<double>();
  if (!range.is_none()) p->range = range.cast<double>();
  p->seed = seed;
  PlanRequest request;
  request.start = py::isinstance<py::dict>(start) ? model.PositionsFromMap(ToJointMap(start, "start"))
                                                  : ToVector(start, "start", model.num_movable());
  if (goal_pose.is_none() == goal_joints.is_none()) Throw("give exactly one of goal_pose and goal_joints");
  if (!goal_pose.is_none()) request.goal_pose = ToPose(goal_pose, "goal_pose");
  else request.goal_joints = ToJointMap(goal_joints, "goal_joints");
  request.group = group.empty() && scene.robot->config ? scene.robot->config->planning_group : group;
  if (request.group.empty())
    Throw("no planning group: give group= (the robot's groups: {})",
          fmt::join(PlanningGroupNames(scene.robot->description.srdf, model), ", "));
  request.tip_link = tip_link;
  return request;
}

// vsrrt.PlanResult: the C++ result and the robot it is for.
struct PlanHandle {
  PlanResult result;
  std::shared_ptr<const RobotModel> model;
  bool used_exact = false;  ///< A MoveIt scene's exact model answered (the spheres refused start or goal).
};

}  // namespace

namespace {

// Collision objects and the planning scene.
void BindPlanningScene(py::module_& m) {
  BindEnum<PlanStatus>(m, "PlanStatus",
                       {PlanStatus::kSuccess, PlanStatus::kInvalidInput, PlanStatus::kStartInCollision,
                        PlanStatus::kGoalInCollision, PlanStatus::kNoIkSolution, PlanStatus::kTimeout,
                        PlanStatus::kApproximateOnly, PlanStatus::kPlannerFailure},
                       "Outcome of plan().");

  py::class_<CollisionObject>(m, "CollisionObject", "A planning obstacle in the world: box, cylinder, sphere or mesh.")
      .def_readonly("name", &CollisionObject::name, "The object's id (MoveIt's CollisionObject id).")
      .def_property_readonly("type", [](const CollisionObject& o) { return ShapeName(o.type); }, "'box', 'cylinder', ...")
      .def_property_readonly("size", [](const CollisionObject& o) { return VectorArray(o.size); },
                             "box: extents; cylinder: (radius, length, 0); sphere: (radius, 0, 0) [m].")
      .def_property_readonly("pose", [](const CollisionObject& o) { return PoseArray(o.X_WO); }, "4x4 X_WO.")
      .def_readonly("padding", &CollisionObject::padding, "[m]")
      .def("to_dict", [](const CollisionObject& o) { return ToPython(ToJson(o)); }, "As an obstacles.json entry.")
      .def("__repr__", [](const CollisionObject& o) { return fmt::format("<vsrrt.CollisionObject {} {}>", ShapeName(o.type), o.name); });
  m.def(
      "box",
      [](const std::string& name, py::handle size, py::handle pose, double padding) {
        return MakeBox(name, ToVector3(size, "size"), ToPose(pose, "pose"), padding);
      },
      py::arg("name"), py::arg("size"), py::arg("pose"), py::arg("padding") = 0.0,
      "A box obstacle of full extents `size` [m] centred at the 4x4 pose.");

  py::class_<SceneState, SceneStatePtr>(m, "PlanningScene",
                                        "The robot's collision model (spheres over its URDF shapes, the SRDF's allowed "
                                        "pairs) and the world's obstacles.")
      .def(py::init([](std::shared_ptr<RobotHandle> robot, py::handle collision) {
             auto s = std::make_shared<SceneState>();
             s->robot = std::move(robot);
             s->params = ParseCollisionModelParams(ToYaml(collision, "collision"), "collision");
             py::gil_scoped_release release;
             s->Rebuild();
             return s;
           }),
           py::arg("robot"), py::arg("collision") = py::none(),
           "collision: CollisionModelParams fields as a dict (link_padding, self_padding, allowed_links, ...); the "
           "defaults are `vsrrt plan`'s.")
      .def(
          "set_obstacles",
          [](SceneState& s, py::handle obstacles) { s.SetObstacles(ToCollisionObjectList(obstacles)); },
          py::arg("obstacles"),
          "Replaces every obstacle: a list of Segmentation.obstacles, CollisionObject (Scene.obstacles) or dicts "
          "as obstacles.json's entries ({'name', 'type', 'size', 'pose': {'position', 'quaternion_wxyz'}}).")
      .def("clear_obstacles", [](SceneState& s) { s.SetObstacles({}); }, "Removes every obstacle.")
      .def_property_readonly("obstacles", [](const SceneState& s) { return s.scene->obstacles(); }, "The obstacles (CollisionObject list).")
      .def_property_readonly("robot", [](const SceneState& s) { return s.robot; }, "The Robot this scene is for.")
      .def_property_readonly("collision_params", [](const SceneState& s) { return ToPython(ToJson(s.params)); }, "The collision model parameters in use, as a dict (collision: of a plan config).")
      .def_property_readonly("robot_state", [](const SceneState& s) { return s.robot_state; },
                             "The MoveIt scene's robot state {joint: value} (empty unless load_moveit read one).")
      .def(
          "load_moveit",
          [](SceneState& s, const std::string& path, double padding) {
            py::gil_scoped_release release;
            const MoveItScene ms = LoadMoveItScene(path, padding);
            // As `vsrrt plan --moveit-scene` checks such problems: MoveIt's (no robot padding, the scene's ACM),
            // first on the sphere covers alone, then on the exact link shapes when they refuse start or goal.
            CollisionModelParams base = s.params;
            const CollisionModelParams moveit = MoveItCollisionParams();
            base.link_padding = moveit.link_padding;
            base.self_padding = moveit.self_padding;
            for (const auto& pair : AllowedLinksIn(ms, s.robot->model())) base.allowed_links.push_back(pair);
            SpheresThenExact two = MoveItSpheresThenExact(base);
            s.params = std::move(two.spheres);
            s.exact_params = std::move(two.exact);
            s.scene.reset();
            s.Rebuild();
            s.SetObstacles(ms.obstacles);
            s.robot_state = ms.robot_state;
          },
          py::arg("scene_yaml"), py::arg("padding") = 0.0,
          "Reads a MoveIt PlanningScene YAML: its obstacles replace these, its allowed collisions join the ACM, "
          "and the collision model becomes MoveIt's (no robot padding) as `vsrrt plan --moveit-scene` checks it: "
          "plan() first on the sphere covers alone and, when they refuse the start or the goal, again on the exact "
          "URDF shapes (PlanResult.used_exact_geometry, the message says so). Give its planner settings with "
          "MoveItRequest.planner_params() to get the tool's answer.")
      .def(
          "is_collision_free",
          [](const SceneState& s, py::handle q) {
            return s.scene->IsCollisionFree(ToVector(q, "q", s.robot->model().num_movable()));
          },
          py::arg("q"), "True when full q is free of obstacles and of self-collision outside the ACM.")
      .def(
          "check_collision",
          [](const SceneState& s, py::handle q) {
            return s.scene->CheckCollision(ToVector(q, "q", s.robot->model().num_movable())).Describe(32);
          },
          py::arg("q"), "'free', or which links hit which obstacles or links.");
}

// Planning requests, results and the planner list.
void BindPlan(py::module_& m) {
  py::class_<PlanHandle, std::shared_ptr<PlanHandle>>(m, "PlanResult", "What plan() found.")
      .def_property_readonly("status", [](const PlanHandle& h) { return h.result.status; }, "PlanStatus.")
      .def_property_readonly("ok", [](const PlanHandle& h) { return h.result.ok(); }, "True when status is SUCCESS.")
      .def_property_readonly("message", [](const PlanHandle& h) { return h.result.message; }, "Why it failed, or notes (e.g. the exact-geometry fallback); empty when plain success.")
      .def_property_readonly("planner", [](const PlanHandle& h) { return h.result.planner; }, "The planner that ran.")
      .def_property_readonly("group", [](const PlanHandle& h) { return h.result.group; }, "The planning group.")
      .def_property_readonly("tip_link", [](const PlanHandle& h) { return h.result.tip_link; }, "The goal pose's link (empty for a joint goal).")
      .def_property_readonly("path", [](const PlanHandle& h) { return PathArray(h.result.path, h.model->num_movable()); },
                             "(K, num_joints) waypoints, full q [rad].")
      .def_property_readonly("raw_path",
                             [](const PlanHandle& h) { return PathArray(h.result.raw_path, h.model->num_movable()); },
                             "The planner's path before simplification, full q [rad].")
      .def_property_readonly("goal_states",
                             [](const PlanHandle& h) { return PathArray(h.result.goal_states, h.model->num_movable()); },
                             "The goal configurations tried (IK solutions of a goal pose), full q [rad].")
      .def_property_readonly("used_exact_geometry", [](const PlanHandle& h) { return h.used_exact; },
                             "True when a MoveIt scene's sphere covers refused the start or the goal and the exact "
                             "link shapes answered (PlanningScene.load_moveit).")
      .def_property_readonly("planning_time_s", [](const PlanHandle& h) { return h.result.planning_time_s; }, "Planning wall time [s].")
      .def_property_readonly("simplify_time_s", [](const PlanHandle& h) { return h.result.simplify_time_s; }, "Simplification wall time [s].")
      .def_property_readonly("ik_time_s", [](const PlanHandle& h) { return h.result.ik_time_s; }, "IK of the goal pose, wall time [s].")
      .def_property_readonly("path_length_rad", [](const PlanHandle& h) { return h.result.path_length_rad; }, "Joint-space length of path [rad].")
      .def_property_readonly("ee_path_length_m", [](const PlanHandle& h) { return h.result.ee_path_length_m; }, "Length of the tip's path [m].")
      .def("to_dict", [](const PlanHandle& h) { return ToPython(ToJson(h.result, *h.model)); },
           "As plan.json's planning fields (status, message, times, lengths, waypoints by joint name).")
      .def("__repr__", [](const PlanHandle& h) {
        return fmt::format("<vsrrt.PlanResult {} {}: {} waypoints>", h.result.planner, to_string(h.result.status),
                           h.result.path.size());
      });

  m.def(
      "plan",
      [](const std::shared_ptr<SceneState>& scene, py::handle start, py::handle goal_pose, py::handle goal_joints,
         py::handle planner, py::handle time, std::int64_t seed, const std::string& group, const std::string& tip_link,
         py::handle range, py::handle params) {
        PlannerParams p;
        const PlanRequest request =
            ToPlanCall(*scene, start, goal_pose, goal_joints, planner, time, seed, group, tip_link, range, params, &p);
        auto handle = std::make_shared<PlanHandle>();
        handle->model = scene->robot->description.model;
        {
          py::gil_scoped_release release;
          handle->result = scene->PlanOn(request, p, &handle->used_exact);
        }
        return handle;
      },
      py::arg("scene"), py::arg("start"), py::arg("goal_pose") = py::none(), py::arg("goal_joints") = py::none(),
      py::arg("planner") = py::none(), py::arg("time") = py::none(), py::arg("seed") = 0, py::arg("group") = "",
      py::arg("tip_link") = "", py::arg("range") = py::none(), py::arg("params") = py::none(),
      "Plans from full q `start` (array, or {joint: value}) to a 4x4 goal_pose of tip_link (default: the group's "
      "tip) or to goal_joints {joint: value}, around the scene's obstacles.\n"
      "planner: 'FastRRTConnect' (the default, as the command-line tool's: RRT-Connect on the SIMD checker) or "
      "an OMPL name (RRTConnect, RRT, RRTstar, ...); time [s] (default 1); seed as `vsrrt plan --seed`; group: "
      "default the robot config's planning group; params: PlannerParams fields as a dict.\n"
      "Planning outcomes are statuses; bad input (unknown planner, NaN, wrong size) raises vsrrt.Error.");

  // For bench/python_overhead.py: the C++ cost of plan() with the same arguments, timed in C++ (no Python
  // in the loop): seconds per call, the mean of `repeats` calls.
  m.def(
      "_cpp_plan_seconds",
      [](const std::shared_ptr<SceneState>& scene, py::handle start, py::handle goal_pose, py::handle planner,
         std::int64_t seed, const std::string& tip_link, int repeats) {
        PlannerParams p;
        const PlanRequest request = ToPlanCall(*scene, start, goal_pose, py::none(), planner, py::none(), seed, "",
                                               tip_link, py::none(), py::none(), &p);
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < repeats; ++k)
          if (!scene->PlanOn(request, p).ok()) Throw("plan failed in the timing loop");
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
      },
      py::arg("scene"), py::arg("start"), py::arg("goal_pose"), py::arg("planner") = py::none(), py::arg("seed") = 0,
      py::arg("tip_link") = "", py::arg("repeats") = 10);

  m.def("planner_names", &PlannerNames, "The planner names plan() accepts.");
}

// MoveIt problem files.
void BindMoveIt(py::module_& m) {
  py::class_<MoveItRequest>(m, "MoveItRequest", "A MoveIt MotionPlanRequest (joint goal).")
      .def_readonly("group", &MoveItRequest::group, "The planning group.")
      .def_readonly("planner_id", &MoveItRequest::planner_id, "The MoveIt planner configuration named (kept, not used).")
      .def_readonly("allowed_planning_time", &MoveItRequest::allowed_planning_time, "[s]")
      .def_readonly("start", &MoveItRequest::start, "{joint: value} [rad]")
      .def_readonly("goal", &MoveItRequest::goal, "{joint: value} [rad] (the first goal constraint set)")
      .def_readonly("num_goal_constraints", &MoveItRequest::num_goal_constraints, "How many goal constraint sets the request has.")
      .def(
          "start_positions",
          [](const MoveItRequest& r, const RobotHandle& robot, py::handle scene_state) {
            const std::map<std::string, double> state =
                scene_state.is_none() ? std::map<std::string, double>{} : ToJointMap(scene_state, "scene_state");
            return VectorArray(ToPlanRequest(r, robot.model(), state).start);
          },
          py::arg("robot"), py::arg("scene_state") = py::none(),
          "Full start q: scene_state (PlanningScene.robot_state) under the request's start state; joints named by "
          "neither at 0 clamped into their limits.")
      .def(
          "planner_params",
          [](const MoveItRequest& r) {
            const PlannerParams p = MoveItPlannerParams(r);
            py::dict d;
            d["planner"] = p.planner;
            d["time_limit_s"] = p.time_limit_s;
            d["range"] = p.range;
            d["motion_resolution_m"] = p.motion_resolution_m;
            return d;
          },
          "The planner settings `vsrrt plan --moveit-request` uses for it, as plan(params=...) takes them: "
          "FastRRTConnect, the request's allowed_planning_time, range 0.5 rad, motion_resolution_m 0.03.");
  m.def("load_moveit_request", &LoadMoveItRequest, py::arg("path"), "Reads a MoveIt MotionPlanRequest YAML.");
}

}  // namespace

void BindPlanning(py::module_& m) {
  BindPlanningScene(m);
  BindPlan(m);
  BindMoveIt(m);
}

}  // namespace vsrrt::python
