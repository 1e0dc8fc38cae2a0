// vsrrt plan: planning on its own. A scene (`--scene F` / `--seed N`: obstacles and goal from its ground
// truth, path.png drawn over the pedestal camera's view), a MoveIt problem (`--moveit-scene S.yaml
// --moveit-request R.yaml`) or obstacles from perception (`--obstacles obstacles.json` with --goal-pose /
// --goal-joints). Writes plan.json and trajectory.json into --out.
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/ranges.h>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_obstacles.h"
#include "apps/vsrrt/scene_options.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/path_drawing.h"
#include "vsrrt/planning/moveit_io.h"
#include "vsrrt/planning/moveit_problem.h"
#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/planning/trajectory.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt::app {
namespace {

struct PlanOptions {
  std::string moveit_scene, moveit_request, obstacles, config, out, scene_file;
  std::string group, tip_link, planner, goal_pose, goal_joints, start;
  std::string urdf, srdf;  ///< A robot from its files (instead of a robot config).
  SceneOptions robot;      ///< --robot and --package-path.
  double time = -1, range = -1, padding = 0;
  std::optional<std::int64_t> seed;  ///< OMPL's seed; in scene mode also the seed the scene is drawn from.
  std::vector<std::string> allow;
};

std::vector<std::string> SplitList(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

double ParseNumber(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v)) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    Throw("{}: '{}' is not a finite number", option, text);
  }
}

// "name=value,name=value" [rad].
std::map<std::string, double> ParseJointValues(const std::string& text, const std::string& option) {
  std::map<std::string, double> out;
  for (const std::string& item : SplitList(text, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) Throw("{}: '{}' is not name=value", option, item);
    out[item.substr(0, eq)] = ParseNumber(item.substr(eq + 1), option);
  }
  return out;
}

// "x,y,z,roll,pitch,yaw" [m, rad].
Pose ParsePose(const std::string& text) {
  const auto parts = SplitList(text, ',');
  if (parts.size() != 6) Throw("--goal-pose: expected x,y,z,roll,pitch,yaw, got '{}'", text);
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = ParseNumber(parts[i], "--goal-pose");
  return MakePose(Vector3(v[0], v[1], v[2]), Vector3(v[3], v[4], v[5]));
}

// The pedestal camera's RGB view of the scene (robot at the start) with the planned path drawn over it.
ImageU8 RenderPathImage(const Scene& scene, const RobotModel& model, const std::string& tip_link,
                        const VectorX& start, const Pose& goal_X_WT, const Trajectory& trajectory, double rate_hz) {
  Simulator sim(scene);
  return DrawPlannedPath(sim.RenderRgb(SimCamera::kDepth), sim.Intrinsics(SimCamera::kDepth),
                         sim.TrueCameraPose(SimCamera::kDepth), model, tip_link, start, goal_X_WT, trajectory, rate_hz);
}

// The modes and the --config file's sections, checked before anything is read.
struct PlanSettings {
  bool moveit = false, scene_mode = false;
  YAML::Node config;  ///< The --config file (a map), or null.
  std::string config_name;
  CollisionModelParams collision;
  std::optional<CollisionModelParams> exact_fallback;  ///< MoveIt problems: the geometry if the spheres refuse.
  PlannerParams params;
  TimingParams timing;

  YAML::Node Section(const char* name) const { return config.IsMap() ? config[name] : YAML::Node(); }
  /// True when the config sets section.field.
  bool InConfig(const char* section, const char* field) const { return Section(section) && Section(section)[field]; }
};

PlanSettings ReadPlanSettings(const PlanOptions& o) {
  PlanSettings s;
  s.moveit = !o.moveit_scene.empty() || !o.moveit_request.empty();
  if (s.moveit && (o.moveit_scene.empty() || o.moveit_request.empty()))
    Throw("give both --moveit-scene and --moveit-request");
  if (s.moveit && !o.obstacles.empty()) Throw("give either the MoveIt files or --obstacles, not both");
  // Neither: the scene mode (the default scene, --scene F and/or --seed N).
  s.scene_mode = !s.moveit && o.obstacles.empty();
  if (!s.scene_mode && !o.scene_file.empty()) Throw("--scene goes without --moveit-scene/--moveit-request/--obstacles");
  if (s.scene_mode && (!o.goal_pose.empty() || !o.goal_joints.empty() || !o.start.empty()))
    Throw("--goal-pose, --goal-joints and --start go with --obstacles (a scene brings its start and goal)");
  if (o.seed && (*o.seed < 0 || *o.seed > 4294967294LL)) Throw("--seed: {} is outside [0, 4294967294]", *o.seed);
  if (!o.config.empty()) {
    s.config = LoadYamlFile(o.config);
    if (!s.config.IsMap()) Throw("{}: expected a map with sections planner:, collision:, timing:", o.config);
    for (const auto& kv : s.config) {
      const std::string key = kv.first.as<std::string>();
      if (key != "planner" && key != "collision" && key != "timing")
        Throw("{}: unknown section '{}' (expected planner, collision, timing)", o.config, key);
    }
  }
  s.config_name = o.config.empty() ? "config" : o.config;
  s.collision = ParseCollisionModelParams(s.Section("collision"), s.config_name + ": collision");
  s.params = ParsePlannerParams(s.Section("planner"), s.config_name + ": planner");
  s.timing = ParseTimingParams(s.Section("timing"), s.config_name + ": timing");
  for (const std::string& pair : o.allow) {
    const auto links = SplitList(pair, ',');
    if (links.size() != 2) Throw("--allow-collision: expected LINK_A,LINK_B, got '{}'", pair);
    s.collision.allowed_links.emplace_back(links[0], links[1]);
  }
  return s;
}

// The robot: its URDF + SRDF (--urdf/--srdf), or a robot config (--robot, default Baxter's) into *robot.
RobotDescription LoadPlanRobot(const PlanOptions& o, bool scene_mode, std::optional<RobotConfig>* robot) {
  RobotDescription description;
  if (!o.urdf.empty()) {
    if (scene_mode) Throw("--urdf goes with --moveit-scene/--moveit-request or --obstacles; a scene takes a --robot config");
    if (!o.robot.robot.empty()) Throw("give either --robot or --urdf (with --srdf), not both");
    RobotDescriptionSource source;
    source.urdf = o.urdf;
    source.srdf = o.srdf;
    source.package_path.paths = o.robot.package_paths;
    description = LoadRobotDescription(source);
  } else {
    if (!o.srdf.empty()) Throw("--srdf goes with --urdf");
    *robot = ResolveRobotConfig(o.robot);
    description = LoadRobotConfigDescription(**robot);
  }
  for (const std::string& w : description.srdf.warnings) fmt::print(stderr, "vsrrt plan: {}: {}\n", description.srdf_path, w);
  return description;
}

// What to plan: the request, the obstacles, and for plan.json the inputs and the request's ignored joints.
struct PlanProblemInput {
  PlanRequest request;
  std::vector<CollisionObject> obstacles;
  std::vector<std::string> ignored;
  nlohmann::json inputs;
  Scene world;  ///< Scene mode only.
};

PlanProblemInput ReadSceneProblem(const PlanOptions& o, const RobotConfig& robot, const RobotModel& model) {
  PlanProblemInput in;
  SceneOptions so = o.robot;
  so.scene_file = o.scene_file;
  if (o.seed) so.seed = static_cast<std::uint64_t>(*o.seed);
  in.world = ResolveScene(so, robot);
  in.obstacles = SceneObstacles(in.world, o.padding);
  in.request.group = robot.planning_group;
  in.request.tip_link = in.world.robot.arm_chain_tip;
  in.request.start = model.PositionsFromMap(in.world.robot.initial_q);
  in.request.goal_pose = in.world.goal_X_WC;
  in.inputs = {{"scene", o.scene_file.empty() ? DefaultScenePath() : o.scene_file},
               {"scene_name", in.world.name},
               {"scene_source", in.world.source},
               {"scene_seed", o.seed ? nlohmann::json(*o.seed) : nlohmann::json(nullptr)},
               {"target", in.world.target},
               {"goal_X_WC", ToJson(in.world.goal_X_WC)}};
  return in;
}

// A MoveIt problem, planned as MoveIt would; the settings it implies go into *s where the config is silent.
PlanProblemInput ReadMoveItProblem(const PlanOptions& o, const RobotModel& model, PlanSettings* s) {
  PlanProblemInput in;
  const MoveItScene ms = LoadMoveItScene(o.moveit_scene, o.padding);
  const MoveItRequest mr = LoadMoveItRequest(o.moveit_request);
  in.obstacles = ms.obstacles;
  // As MoveIt would: the scene's ACM applies, no robot padding. Unless the config says how hits are
  // confirmed: first the spheres alone (MoveItSphereParams: conservative, checked in SIMD lanes), and
  // MoveIt's exact link geometry (MoveItCollisionParams) when their excess refuses the start or the goal.
  CollisionModelParams& collision = s->collision;
  for (const auto& p : AllowedLinksIn(ms, model)) collision.allowed_links.push_back(p);
  const CollisionModelParams moveit_collision = MoveItCollisionParams();
  if (!s->InConfig("collision", "link_padding")) collision.link_padding = moveit_collision.link_padding;
  if (!s->InConfig("collision", "self_padding")) collision.self_padding = moveit_collision.self_padding;
  if (!s->InConfig("collision", "exact_confirmation") && !s->InConfig("collision", "exact_static_links")) {
    const SpheresThenExact two = MoveItSpheresThenExact(collision);
    collision = two.spheres;
    s->exact_fallback = two.exact;
  } else if (!s->InConfig("collision", "exact_confirmation")) {
    collision.exact_confirmation = moveit_collision.exact_confirmation;
  }
  in.request = ToPlanRequest(mr, model, ms.robot_state, &in.ignored);
  // MoveItPlannerParams where the config does not say (requests name MoveIt configurations, e.g.
  // BKPIECEGood, whose settings are not in the request; the name is kept in plan.json's inputs;
  // docs/BENCHMARKS.md measures with these settings).
  PlannerParams& params = s->params;
  const PlannerParams moveit_planner = MoveItPlannerParams(mr, params);
  if (o.planner.empty() && !s->InConfig("planner", "planner")) params.planner = moveit_planner.planner;
  if (o.time <= 0 && !s->InConfig("planner", "time_limit_s")) params.time_limit_s = moveit_planner.time_limit_s;
  if (!s->InConfig("planner", "range")) params.range = moveit_planner.range;
  if (!s->InConfig("planner", "motion_resolution_m")) params.motion_resolution_m = moveit_planner.motion_resolution_m;
  in.inputs = {{"moveit_scene", o.moveit_scene}, {"moveit_request", o.moveit_request}, {"scene_name", ms.name},
               {"goal_constraint_sets", mr.num_goal_constraints}, {"request_planner_id", mr.planner_id}};
  return in;
}

PlanProblemInput ReadObstaclesProblem(const PlanOptions& o, const std::optional<RobotConfig>& robot,
                                      const RobotModel& model) {
  PlanProblemInput in;
  in.obstacles = LoadCollisionObjectsJson(o.obstacles, o.padding);
  if (robot) in.request.group = robot->planning_group;
  // The start: --start over the robot's default scene's initial pose (a robot config), or over zeros
  // clamped into the limits (--urdf).
  std::map<std::string, double> start = robot ? RobotDefaultScene(*robot).robot.initial_q : std::map<std::string, double>{};
  for (const auto& [name, value] : ParseJointValues(o.start, "--start")) start[name] = value;
  in.request.start = model.PositionsFromMap(start);
  if (!robot)
    for (int k = 0; k < model.num_movable(); ++k) {
      const Joint& j = model.joints()[model.movable_joints()[k]];
      if (!start.count(j.name)) in.request.start[k] = std::clamp(0.0, j.lower, j.upper);
    }
  if (o.goal_pose.empty() == o.goal_joints.empty()) Throw("with --obstacles give exactly one of --goal-pose, --goal-joints");
  if (!o.goal_pose.empty()) in.request.goal_pose = ParsePose(o.goal_pose);
  else in.request.goal_joints = ParseJointValues(o.goal_joints, "--goal-joints");
  in.inputs = {{"obstacles", o.obstacles}};
  return in;
}

// Plans in *scene; with an exact fallback (MoveIt problems), the spheres first and the exact geometry when
// they refuse, which then replaces *scene and s->collision.
PlanResult PlanInScene(const RobotDescription& description, const PlanProblemInput& in, PlanSettings* s,
                       std::unique_ptr<PlanningScene>* scene) {
  if (!s->exact_fallback) return Plan(**scene, in.request, s->params);
  std::unique_ptr<PlanningScene> exact;
  const auto make_exact = [&]() -> const PlanningScene& {
    exact = std::make_unique<PlanningScene>(description, *s->exact_fallback);
    exact->SetObstacles(in.obstacles);
    return *exact;
  };
  bool used_exact = false;
  PlanResult result = PlanSpheresThenExact(**scene, make_exact, in.request, s->params, &used_exact);
  if (used_exact) {
    s->collision = *s->exact_fallback;
    *scene = std::move(exact);
  }
  return result;
}

int RunPlan(const PlanOptions& o) {
  // ---- Read and check everything first: bad input writes nothing ----
  PlanSettings s = ReadPlanSettings(o);
  std::optional<RobotConfig> robot;
  const RobotDescription description = LoadPlanRobot(o, s.scene_mode, &robot);
  const std::shared_ptr<const RobotModel> model = description.model;
  PlanProblemInput in = s.scene_mode ? ReadSceneProblem(o, *robot, *model)
                        : s.moveit   ? ReadMoveItProblem(o, *model, &s)
                                     : ReadObstaclesProblem(o, robot, *model);
  PlanRequest& request = in.request;
  PlannerParams& params = s.params;
  if (!o.group.empty()) request.group = o.group;
  if (!o.tip_link.empty()) request.tip_link = o.tip_link;
  if (!o.planner.empty()) params.planner = o.planner;
  if (o.time > 0) params.time_limit_s = o.time;
  if (o.range >= 0) params.range = o.range;
  params.seed = o.seed.value_or(0);

  // ---- Plan, time, check ----
  if (request.group.empty())
    Throw("no planning group: give --group (the robot's groups: {})", fmt::join(PlanningGroupNames(description.srdf, *model), ", "));
  auto scene = std::make_unique<PlanningScene>(description, s.collision);
  scene->SetObstacles(in.obstacles);
  const PlanResult result = PlanInScene(description, in, &s, &scene);
  nlohmann::json record = ToJson(result, *model);
  Trajectory trajectory;
  if (result.ok()) {
    std::vector<int> stops;
    trajectory = TimeParameterizeCollisionFree(
        scene->collision_model(), result.path, s.timing, [&](const VectorX& q) { return scene->IsCollisionFree(q); }, &stops);
    record["duration_s"] = trajectory.duration();
    record["trajectory_stops"] = stops;
  } else {
    record["duration_s"] = nullptr;
  }
  record["inputs"] = in.inputs;
  record["ignored_joints"] = in.ignored;
  record["num_obstacles"] = in.obstacles.size();
  record["params"] = {{"planner", ToJson(params)}, {"collision", ToJson(s.collision)}, {"timing", ToJson(s.timing)},
                      {"obstacle_padding_m", o.padding}, {"urdf", description.urdf_path}, {"srdf", description.srdf_path},
                      {"robot", robot ? ToJson(*robot) : nlohmann::json(nullptr)}};
  // The picture is made before anything is written (a render failure leaves nothing behind).
  ImageU8 path_image;
  if (s.scene_mode) {
    const std::string tip =
        request.tip_link.empty() ? MakePlanningGroup(*model, description.srdf, request.group).tip_link : request.tip_link;
    path_image = RenderPathImage(in.world, *model, tip, request.start, *request.goal_pose, trajectory,
                                 s.timing.control_rate_hz);
  }

  // ---- Write ----
  MakeDirectories(o.out);
  WriteJson(o.out + "/plan.json", record);
  if (result.ok()) {
    nlohmann::json traj = ToJson(trajectory, s.timing.control_rate_hz);
    traj["joint_names"] = model->movable_joint_names();
    WriteJson(o.out + "/trajectory.json", traj);
  }
  if (s.scene_mode) WritePng(o.out + "/path.png", path_image);
  fmt::print("{} {} ({}): {}, planning {:.2f} ms, simplify {:.2f} ms, {} waypoints, {:.3f} rad (raw {:.3f}), "
             "end effector {:.3f} m, duration {:.2f} s -> {}\n",
             result.planner, result.group,
             s.scene_mode ? fmt::format("scene {}", in.world.source) : s.moveit ? o.moveit_request : o.obstacles,
             to_string(result.status), 1e3 * result.planning_time_s, 1e3 * result.simplify_time_s, result.path.size(),
             result.path_length_rad, result.raw_path_length_rad, result.ee_path_length_m, trajectory.duration(), o.out);
  if (!result.ok()) {
    fmt::print(stderr, "vsrrt plan: {}: {}\n", to_string(result.status), result.message);
    return result.status == PlanStatus::kInvalidInput ? kExitBadInput : kExitFailure;
  }
  return kExitOk;
}

const int kPlanRegistered = RegisterCommand({
    "plan",
    "Plan a collision-free joint path with OMPL (RRT, RRT*, RRT-Connect, ...) and time it",
    40,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<PlanOptions>();
      sub.add_option("--scene", o->scene_file,
                     "Scene file (YAML; default: the built-in tabletop): obstacles (table, objects) and goal from it")
          ->check(CLI::ExistingFile);
      sub.add_option("--moveit-scene", o->moveit_scene, "MoveIt PlanningScene YAML (world.collision_objects)")
          ->check(CLI::ExistingFile);
      sub.add_option("--moveit-request", o->moveit_request, "MoveIt MotionPlanRequest YAML (start, joint goal, group)")
          ->check(CLI::ExistingFile);
      sub.add_option("--obstacles", o->obstacles, "Obstacles JSON (perception's obstacles.json, frame world)")
          ->check(CLI::ExistingFile);
      sub.add_option("--goal-pose", o->goal_pose, "With --obstacles: tip link pose x,y,z,roll,pitch,yaw [m, rad]");
      sub.add_option("--goal-joints", o->goal_joints, "With --obstacles: goal joint values name=rad,...");
      sub.add_option("--start", o->start, "Start joint values name=rad,... (default: the default scene's initial pose)");
      sub.add_option("--group", o->group,
                     "Planning group of the robot's SRDF (default: the MoveIt request's group_name, else the robot "
                     "config's planning_group)");
      sub.add_option("--tip-link", o->tip_link, "Link of a pose goal (default: the wrist camera in a scene, else the group's tip)");
      sub.add_option("--planner", o->planner,
                     "OMPL planner: RRT, RRTstar, RRTConnect, InformedRRTstar, BITstar, PRMstar, ..., BalancedRRTConnect "
                     "(RRT-Connect growing the smaller tree: goals in tight pockets, e.g. the MoveIt hard problem), or "
                     "FastRRTConnect (the same without OMPL, on the SIMD checker; the fastest and the default)");
      sub.add_option("--time", o->time, "Time limit [s] (default 1, or the MoveIt request's allowed_planning_time)");
      sub.add_option("--seed", o->seed,
                     "Seed of OMPL and IK (default 0; a run is reproducible from it); in the scene mode also draws "
                     "a random tabletop from it on top of --scene");
      sub.add_option("--range", o->range, "Tree planners' max extension [rad] (default: OMPL's; 0.5 for MoveIt problems)");
      sub.add_option("--padding", o->padding, "Padding added around every obstacle [m]")->capture_default_str();
      sub.add_option("--allow-collision", o->allow, "Allow a link pair: LINK_A,LINK_B (repeatable)");
      sub.add_option("--config", o->config, "YAML with sections planner:, collision:, timing: (see vsrrt/planning/*.h)")
          ->check(CLI::ExistingFile);
      AddRobotOptions(sub, &o->robot);
      sub.add_option("--urdf", o->urdf, "A robot from its URDF (instead of --robot): meshes through package:// and "
                                        "relative paths; with --srdf for its groups and disabled collision pairs")
          ->check(CLI::ExistingFile);
      sub.add_option("--srdf", o->srdf, "The SRDF of --urdf (MoveIt's: groups, end effectors, disable_collisions)")
          ->check(CLI::ExistingFile);
      sub.add_option("--out", o->out, "Output folder")->required();
      sub.footer(
          "Modes: a scene (default; --scene F and/or --seed N), --moveit-scene with --moveit-request, or\n"
          "--obstacles with --goal-pose or --goal-joints.\n"
          "Writes plan.json (status, message, planner, planning_time_s, simplify_time_s, path_length_rad,\n"
          "raw_path_length_rad, ee_path_length_m, waypoints, duration_s, parameters) and, on success,\n"
          "trajectory.json (samples at the controller rate); in the scene mode also path.png (the hand camera's\n"
          "path over the pedestal camera's view: start green, goal red). Exit 1 when planning fails (plan.json says why),\n"
          "2 on bad input (nothing written).\n"
          "The robot: --robot CONFIG (default configs/robots/baxter.yaml), or any arm from its files with\n"
          "--urdf F --srdf F [--package-path DIR]: the group comes from the MoveIt request's group_name (or\n"
          "--group), collision meshes through package:// URIs. MoveIt problems: no padding, the scene's ACM,\n"
          "FastRRTConnect, range 0.5, on the sphere covers (conservative, checked in SIMD lanes); when their\n"
          "excess refuses the start or the goal, on the covers from a configuration near it that they accept,\n"
          "joined to it by a motion checked in MoveIt's exact geometry (every sphere hit confirmed on the URDF\n"
          "shapes), or, when none is found, on the exact geometry (plan.json's message says which).\n"
          "collision: {exact_confirmation: all} in --config plans on the exact geometry from the start.\n"
          "Examples (the recorded MotionBenchMaker problems in ../shared/data):\n"
          "  vsrrt plan --urdf ../shared/data/baxter/baxter.urdf --srdf ../shared/data/baxter/baxter.srdf \\\n"
          "    --moveit-scene S.yaml --moveit-request R.yaml --out out/mbm\n"
          "  vsrrt plan --urdf ../shared/data/panda/panda.urdf --srdf ../shared/data/panda/panda.srdf \\\n"
          "    --package-path build/ros_packages --moveit-scene S.yaml --moveit-request R.yaml --out out/panda\n"
          "With this project's Baxter (primitive shapes, the default robot) easy_0007's goal puts\n"
          "left_upper_elbow_visual 5 mm into the torso box, which MoveIt's meshes do not: --allow-collision\n"
          "left_upper_elbow_visual,torso, or the shared URDF above (docs/BENCHMARKS.md).");
      return [o] { return RunPlan(*o); };
    },
});

}  // namespace
}  // namespace vsrrt::app
