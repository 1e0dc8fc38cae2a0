// vsrrt.Scene, vsrrt.Simulator and vsrrt.run_mission (vsrrt/sim, vsrrt/pipeline), through the functions the
// command-line tool calls (apps/vsrrt: scene_options.h, scene_obstacles.h, sim_outputs.h, mission_run.h).
#include <cmath>

#include "apps/vsrrt/mission_run.h"
#include "apps/vsrrt/scene_obstacles.h"
#include "apps/vsrrt/scene_options.h"
#include "apps/vsrrt/sim_outputs.h"
#include "python/src/conversions.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt::python {
namespace {

using ScenePtr = std::shared_ptr<SceneHandle>;

// A robot config's path from None (the default), a path, or a Robot loaded from a config.
std::string RobotConfigPath(py::handle robot) {
  if (robot.is_none()) return "";
  if (py::isinstance<py::str>(robot)) return robot.cast<std::string>();
  const auto& handle = robot.cast<const RobotHandle&>();
  if (!handle.config) Throw("robot: a Robot from a robot config (Robot.from_config / Robot.baxter) is needed here");
  return handle.config->file;
}

ScenePtr MakeScene(const std::string& file, std::optional<std::uint64_t> seed, py::handle robot) {
  app::SceneOptions options;
  options.robot = RobotConfigPath(robot);
  options.scene_file = file;
  options.seed = seed;
  auto s = std::make_shared<SceneHandle>();
  py::gil_scoped_release release;
  s->robot = app::ResolveRobotConfig(options);
  s->scene = app::ResolveScene(options, s->robot);
  s->seed = seed;
  s->file = file;
  return s;
}

// Scene from None (the robot's default), a path or a vsrrt.Scene; `seed` only goes with the first two.
ScenePtr ToScene(py::handle scene, std::optional<std::uint64_t> seed, py::handle robot) {
  if (py::isinstance<SceneHandle>(scene)) {
    if (seed) Throw("seed goes with a scene file (or none), not with a vsrrt.Scene (give Scene(seed=...))");
    return scene.cast<ScenePtr>();
  }
  return MakeScene(scene.is_none() ? "" : scene.cast<std::string>(), seed, robot);
}

// vsrrt.Simulator: the simulator and the scene it was built from.
struct SimHandle {
  ScenePtr scene;
  std::unique_ptr<Simulator> sim;
};

void SetJoints(Simulator& sim, py::handle q, bool teleport) {
  if (py::isinstance<py::dict>(q)) {
    const auto values = ToJointMap(q, "q");
    teleport ? sim.SetJointPositions(values) : sim.CommandJointPositions(values);
  } else {
    const VectorX values = ToVector(q, "q", sim.num_joints());
    teleport ? sim.SetJointPositions(values) : sim.CommandJointPositions(values);
  }
}

}  // namespace

namespace {

// Scenes: the default, drawn from a seed, or read from a file.
void BindScene(py::module_& m) {
  py::class_<SceneHandle, ScenePtr>(m, "Scene",
                                    "A tabletop scene as `--scene` / `--seed` make it: robot start, table, objects, "
                                    "cameras, the wrist camera's goal.")
      .def(py::init([](py::handle path, std::optional<std::uint64_t> seed, py::handle robot) {
             return MakeScene(path.is_none() ? "" : path.cast<std::string>(), seed, robot);
           }),
           py::arg("path") = py::none(), py::arg("seed") = py::none(), py::arg("robot") = py::none(),
           "path: a scene file (default: the robot's default scene); seed: a random cluttered tabletop drawn on it "
           "(as `vsrrt ... --seed N`); robot: a robot config path or Robot.from_config (default Baxter's).")
      .def_property_readonly("name", [](const SceneHandle& s) { return s.scene.name; }, "The scene's name.")
      .def_property_readonly("source", [](const SceneHandle& s) { return s.scene.source; }, "File, or 'seed N'.")
      .def_property_readonly("seed", [](const SceneHandle& s) { return s.seed; }, "The seed it was drawn from, or None for a scene file.")
      .def_property_readonly("target", [](const SceneHandle& s) { return s.scene.target; }, "The object the goal looks at.")
      .def_property_readonly("initial_q", [](const SceneHandle& s) { return s.scene.robot.initial_q; },
                             "The robot's start {joint: value} [rad].")
      .def_property_readonly("goal_pose", [](const SceneHandle& s) { return PoseArray(s.scene.goal_X_WC); },
                             "4x4 goal of the wrist camera's optical frame in the world.")
      .def_property_readonly("tip_link", [](const SceneHandle& s) { return s.scene.robot.arm_chain_tip; },
                             "The link goal_pose is for (the wrist camera).")
      .def_property_readonly("planning_group", [](const SceneHandle& s) { return s.robot.planning_group; }, "The SRDF group the mission plans for.")
      .def(
          "obstacles", [](const SceneHandle& s, double padding) { return app::SceneObstacles(s.scene, padding); },
          py::arg("padding") = 0.0,
          "The ground truth as planning obstacles (the table's top slab, every object), as `vsrrt plan --seed` "
          "plans around them.")
      .def("__repr__", [](const SceneHandle& s) {
        return fmt::format("<vsrrt.Scene '{}' ({}): {} objects>", s.scene.name, s.scene.source, s.scene.objects.size());
      });
}

// The simulator: state, cameras, commands, ground truth.
void BindSimulator(py::module_& m) {
  py::class_<SimHandle, std::shared_ptr<SimHandle>>(m, "Simulator",
                                                    "The MuJoCo world of a scene: the TRUE robot (its kinematics differ "
                                                    "from the model's), position-servoed joints, the pedestal RGB-D "
                                                    "camera and the wrist camera, rendered headless.")
      .def(py::init([](py::handle scene, std::optional<std::uint64_t> seed, py::handle robot) {
             auto h = std::make_shared<SimHandle>();
             h->scene = ToScene(scene, seed, robot);
             py::gil_scoped_release release;
             h->sim = std::make_unique<Simulator>(h->scene->scene);
             return h;
           }),
           py::arg("scene") = py::none(), py::arg("seed") = py::none(), py::arg("robot") = py::none(),
           "scene: a vsrrt.Scene or a scene file (default: the robot's default scene); seed as Scene's.")
      .def_property_readonly("scene", [](const SimHandle& h) { return h.scene; }, "The Scene simulated.")
      .def_property_readonly("joint_names", [](const SimHandle& h) { return h.sim->joint_names(); }, "The simulated robot's joints, in the order of set_joint_targets.")
      .def_property_readonly("time", [](const SimHandle& h) { return h.sim->time(); }, "Simulated time [s].")
      .def_property_readonly("timestep", [](const SimHandle& h) { return h.sim->timestep(); }, "[s]")
      .def(
          "render_pedestal",
          [](SimHandle& h, bool noise) {
            RgbdImage image;
            {
              py::gil_scoped_release release;
              image = h.sim->RenderRgbd(SimCamera::kDepth, noise);
            }
            return py::make_tuple(ImageArray(std::move(image.rgb)), ImageArray(std::move(image.depth)));
          },
          py::arg("noise") = true,
          "(rgb uint8 (H, W, 3), depth float32 (H, W) [m], NaN = nothing in range) of the pedestal camera.")
      .def(
          "render_wrist",
          [](SimHandle& h) {
            ImageU8 image;
            {
              py::gil_scoped_release release;
              image = h.sim->RenderRgb(SimCamera::kWrist);
            }
            return ImageArray(std::move(image));
          },
          "The wrist camera's rgb uint8 (H, W, 3).")
      .def(
          "render_overview",
          [](SimHandle& h, int width, int height) {
            ImageU8 image;
            {
              py::gil_scoped_release release;
              image = h.sim->RenderOverview(width, height);
            }
            return ImageArray(std::move(image));
          },
          py::arg("width") = 1280, py::arg("height") = 960, "A picture of the whole scene.")
      .def(
          "camera",
          [](const SimHandle& h, const std::string& name) {
            const SimCamera camera = ParseSimCamera(name);
            py::dict d = IntrinsicsDict(h.sim->Intrinsics(camera));
            d["true_pose"] = PoseArray(h.sim->TrueCameraPose(camera));
            if (camera == SimCamera::kDepth) d["reported_pose"] = PoseArray(h.sim->ReportedCameraPose(camera));
            return d;
          },
          py::arg("name") = "pedestal",
          "Intrinsics and poses of 'pedestal' or 'wrist': width, height, fx, fy, cx, cy, distortion, true_pose "
          "(4x4 X_WC of the optical frame), and for the pedestal reported_pose (what perception is told).")
      .def(
          "segment_pedestal",
          [](SimHandle& h, py::handle params) {
            // As `vsrrt segment --seed N`: the robot config's perception parameters, then `params` over them
            // (a dict as the YAML's perception section, or a YAML file's path).
            YAML::Node over;
            if (py::isinstance<py::str>(params)) over = LoadYamlFile(params.cast<std::string>());
            else if (!params.is_none()) over = YAML::Load(ToJson(params, "params").dump());
            const RobotConfig& robot = h.scene->robot;
            const SegmentationParams p = SegmentationParams::FromYaml(
                MergeYaml(robot.mission["perception"], over), params.is_none() ? robot.file + ": mission.perception" : "params");
            auto segmentation = std::make_shared<SegmentationResult>();
            auto cloud = std::make_shared<PointCloud>();
            nlohmann::json metrics;
            {
              py::gil_scoped_release release;
              Segmenter segmenter(p);
              PerceptionSimulationResult r = SegmentInSimulation(*h.sim, segmenter);
              *segmentation = std::move(r.segmentation);
              *cloud = std::move(r.cloud);
              metrics = r.MetricsJson();
            }
            return py::make_tuple(segmentation, cloud, ToPython(metrics));
          },
          py::arg("params") = py::none(),
          "Perception as `vsrrt segment --seed N` runs it: the pedestal camera's depth in the world (the reported "
          "camera pose), the nominal model's self-filter at the encoders' q, the robot config's parameters (`params` "
          "over them). Returns (Segmentation, the world cloud, metrics against ground truth as metrics.json).")
      .def(
          "set_joint_targets", [](SimHandle& h, py::handle q) { SetJoints(*h.sim, q, false); }, py::arg("q"),
          "Commands the joints' position servos: full q [rad] or {joint: value} (nominal joint coordinates).")
      .def(
          "set_joint_positions", [](SimHandle& h, py::handle q) { SetJoints(*h.sim, q, true); }, py::arg("q"),
          "Teleports the robot to q at rest (and commands it there).")
      .def("joint_positions", [](const SimHandle& h) { return VectorArray(h.sim->JointPositions()); }, "Encoders [rad].")
      .def(
          "step",
          [](SimHandle& h, double seconds) {
            if (!std::isfinite(seconds) || seconds < 0) Throw("step: seconds = {} must be finite and >= 0", seconds);
            const int n = static_cast<int>(std::lround(seconds / h.sim->timestep()));
            py::gil_scoped_release release;
            h.sim->Step(n);
          },
          py::arg("seconds"), "Advances the physics by `seconds` [s] (rounded to whole time steps).")
      .def(
          "settle",
          [](SimHandle& h, py::handle q, double max_time) {
            const VectorX target = ToVector(q, "q", h.sim->num_joints());
            py::gil_scoped_release release;
            return h.sim->SettleAt(target, max_time).settled;
          },
          py::arg("q"), py::arg("max_time") = 3.0, "Commands q and steps until the joints rest there; True if they did.")
      .def(
          "ground_truth", [](const SimHandle& h) { return ToPython(app::GroundTruthJson(*h.sim)); },
          "The state as `vsrrt render` writes ground_truth.json: objects, table, target, goal, true and nominal "
          "hand-camera poses, cameras, joint positions, the kinematic error.")
      .def(
          "true_link_pose", [](const SimHandle& h, const std::string& link) { return PoseArray(h.sim->TrueLinkPose(link)); },
          py::arg("link"), "4x4 pose of a link of the TRUE robot.")
      .def("contacts", [](const SimHandle& h) { return h.sim->collision_monitor().num_contacts(); },
           "Robot-world contact records since construction.")
      .def("contact_summary", [](const SimHandle& h) { return h.sim->collision_monitor().Summary(); },
           "The robot's contacts so far, as text ('no robot contacts in N steps' when none).");
}

// The whole mission in one call.
void BindRunMission(py::module_& m) {
  m.def(
      "run_mission",
      [](std::optional<std::uint64_t> seed, py::handle scene, py::handle config, py::handle out, py::handle robot,
         py::handle planner, py::handle planning_time, py::handle detector, py::handle ratio,
         py::handle perception_method, bool report) {
        app::MissionRunOptions o;
        o.scene.robot = RobotConfigPath(robot);
        o.scene.scene_file = scene.is_none() ? "" : scene.cast<std::string>();
        o.scene.seed = seed;
        o.scene.out = out.is_none() ? "" : out.cast<std::string>();
        o.config = config.is_none() ? "" : config.cast<std::string>();
        if (!planner.is_none()) o.planner = planner.cast<std::string>();
        if (!planning_time.is_none()) o.planning_time = planning_time.cast<double>();
        if (!detector.is_none()) o.detector = detector.cast<std::string>();
        if (!ratio.is_none()) o.ratio = ratio.cast<double>();
        if (!perception_method.is_none()) o.perception_method = perception_method.cast<std::string>();
        o.quiet = true;
        o.no_report = !report;
        nlohmann::json run;
        {
          py::gil_scoped_release release;
          const app::MissionInputs in = app::PrepareMissionInputs(o, "run_mission");
          Simulator sim(in.scene);
          const MissionResult result =
              RunMission(sim, MissionRobot{in.description.srdf, in.robot.planning_group}, in.params);
          run = app::MissionRunRecord(result, in, o.scene.seed);
          if (!o.scene.out.empty()) app::WriteMissionFiles(result, in.params, run, o.scene.out, o.no_report);
        }
        return ToPython(run);
      },
      py::arg("seed") = py::none(), py::arg("scene") = py::none(), py::arg("config") = py::none(),
      py::arg("out") = py::none(), py::arg("robot") = py::none(), py::arg("planner") = py::none(),
      py::arg("planning_time") = py::none(), py::arg("detector") = py::none(), py::arg("ratio") = py::none(),
      py::arg("perception_method") = py::none(), py::arg("report") = true,
      "The whole mission as `vsrrt run`: sense, plan, execute open-loop, servo, score against ground truth. "
      "Returns run.json's content (a dict); with out= also writes run.json, report.html (unless report=False) "
      "and the images there. Arguments as the flags of `vsrrt run` (seed, scene file, config file or run.json, "
      "robot config, planner, planning_time [s], detector, ratio, perception_method).\n"
      "A failed stage is the dict's 'status'; bad input raises vsrrt.Error.");
}

}  // namespace

void BindSimulation(py::module_& m) {
  BindScene(m);
  BindSimulator(m);
  BindRunMission(m);
}

}  // namespace vsrrt::python
