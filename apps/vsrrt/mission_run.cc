#include "apps/vsrrt/mission_run.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/pipeline/report.h"
#include "vsrrt/pipeline/simulated_robot.h"
#include "vsrrt/pipeline/servo_figures.h"

namespace vsrrt::app {
namespace {

// Progress on stderr: one line per stage; the servo's images update one line in place on a terminal.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr))) {}
  void operator()(const MissionProgress& p) {
    if (!enabled_) return;
    if (p.servo) {
      const ServoIterationRecord& r = *p.servo;
      if (!tty_ && r.iteration % 25 != 0) return;
      fmt::print(stderr, "{}  [{:6.1f} s] servo        image {:3d}: {:3d} matches, error {:7.2f} px, {:6.2f} mm{}",
                 tty_ ? "\r" : "", p.elapsed_s, r.iteration, r.inliers, r.mean_error_px, r.position_error_mm,
                 tty_ ? "\033[K" : "\n");
      in_place_ = tty_;
      return;
    }
    if (in_place_) fmt::print(stderr, "\n");
    in_place_ = false;
    if (!p.stage_done) {
      fmt::print(stderr, "  [{:6.1f} s] {:<12} ...\n", p.elapsed_s, to_string(p.stage));
    } else {
      fmt::print(stderr, "  [{:6.1f} s] {:<12} {}: {}\n", p.elapsed_s, to_string(p.stage), p.ok ? "ok" : "FAILED",
                 p.message);
    }
  }

 private:
  bool enabled_, tty_;
  bool in_place_ = false;
};

}  // namespace

void AddMissionRunOptions(CLI::App& sub, MissionRunOptions* o, bool out_required) {
  AddSceneOptions(sub, &o->scene, out_required);
  sub.add_option("--config", o->config,
                 "Mission parameters: YAML with sections perception, collision, planner, timing, servo, execution, "
                 "success (see vsrrt/pipeline/mission.h), or a run.json to repeat its run; the flags below override it")
      ->check(CLI::ExistingFile);
  sub.add_option("--planner", o->planner, "Planner: FastRRTConnect (default; RRT-Connect with balanced trees on the SIMD checker), or OMPL's RRTConnect, RRT, RRTstar, InformedRRTstar, BalancedRRTConnect, ...");
  sub.add_option("--planning-time", o->planning_time, "Planner time limit [s] (default 1; RRT* uses all of it)");
  sub.add_option("--detector", o->detector, "Servo keypoint detector: surf (default), sift, orb, akaze, brisk");
  sub.add_option("--ratio", o->ratio, "Lowe's ratio test threshold in (0, 1] (default 0.5)");
  sub.add_option("--max-matches", o->max_matches, "Keep the N best matches (0 = all, the default)");
  sub.add_option("--perception-method", o->perception_method,
                 "Perception: fast (default: this project's RANSAC and image-space clusters) or paper (PCL's "
                 "SACSegmentation plane and k-d tree EuclideanClusterExtraction, as the paper)");
  sub.add_option("--perception-obstacles", o->obstacles,
                 "What objects become for planning and the servo's step check: boxes (default, the paper's), hulls "
                 "(convex hulls filled down to the table) or octomap (an OctoMap occupancy map); perception: {obstacles}");
  sub.add_flag("--servo-during-execution", o->servo_during_execution,
               "The servo rides the trajectory from execution.servo_handover_distance_m (0.15 m) before the goal, "
               "its correction added to the trajectory's commands, instead of starting after the trajectory and its "
               "settling; execution: {servo_during_execution}");
  sub.add_flag("--self-calibrate-camera", o->self_calibrate_camera,
               "Correct the pedestal camera's pose before segmenting by registering the robot's own model points to "
               "the cloud (point-to-plane ICP; the links and the floor of the robot config's "
               "perception.camera_calibration); perception: {self_calibrate_camera}; with a noisy depth sensor average "
               "frames too: execution: {pedestal_frames_averaged: 4}");
  sub.add_option("--servo-occlusion-hold", o->servo_occlusion_hold,
                 "Servo through occlusion: with too few matches the arm holds up to S seconds for the view to clear "
                 "(held images do not count towards the iteration limit), then resumes; 0: the default patience of "
                 "3 images; servo: {servo: {occlusion_hold_s}}")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--quiet", o->quiet, "No progress display on stderr");
  sub.add_flag("--no-report", o->no_report, "Do not write report.html");
}

MissionProgressCallback MakeProgressDisplay(bool enabled) {
  auto display = std::make_shared<ProgressDisplay>(enabled);
  return [display](const MissionProgress& p) { (*display)(p); };
}

MissionParams RobotMissionParams(const RobotConfig& robot, const std::string& config) {
  return config.empty() ? MissionParams::FromYaml(robot.mission, robot.file + ": mission")
                        : MissionParams::FromFile(config, robot.mission);
}

MissionInputs PrepareMissionInputs(const MissionRunOptions& o, const std::string& command) {
  // The robot (its config, checked against its URDF and SRDF), then the parameters: the robot's, the
  // config file over them, then the flags; all checked before anything runs.
  MissionInputs in;
  in.robot = ResolveRobotConfig(o.scene);
  in.description = LoadRobotConfigDescription(in.robot);
  const RobotConfig& robot = in.robot;
  for (const std::string& w : in.description.srdf.warnings)
    fmt::print(stderr, "vsrrt {}: {}: {}\n", command, in.description.srdf_path, w);
  MissionParams& params = in.params;
  params = RobotMissionParams(robot, o.config);
  if (!o.planner.empty()) params.planner.planner = o.planner;
  if (o.planning_time != 0) params.planner.time_limit_s = o.planning_time;
  if (!o.detector.empty()) params.servo.servo.features.detector = o.detector;
  if (o.ratio != 0) params.servo.servo.matching.ratio = o.ratio;
  if (o.max_matches >= 0) params.servo.servo.matching.max_matches = o.max_matches;
  if (!o.perception_method.empty())
    params.segmentation.method = WithErrorContext("--perception-method", [&] { return ParseSegmentationMethod(o.perception_method); });
  if (!o.obstacles.empty())
    params.segmentation.obstacles = WithErrorContext("--perception-obstacles", [&] { return ParseObstacleModel(o.obstacles); });
  if (o.servo_during_execution) params.servo_during_execution = true;
  if (o.self_calibrate_camera) params.segmentation.self_calibrate_camera = true;
  if (o.servo_occlusion_hold >= 0) params.servo.servo.occlusion_hold_s = o.servo_occlusion_hold;
  if (o.scene.seed) params.planner.seed = static_cast<std::int64_t>(*o.scene.seed % 4294967295ULL);
  WithErrorContext("invalid parameter", [&] { params.Validate(); });
  {
    const auto names = PlannerNames();
    std::string bare = params.planner.planner;
    if (std::find(names.begin(), names.end(), bare) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      Throw("unknown planner '{}' (known: {})", bare, list);
    }
  }
  in.scene = ResolveScene(o.scene, robot);
  in.scene_name = o.scene.scene_file.empty() ? in.scene.name : o.scene.scene_file;
  return in;
}

int RunMissionAndWrite(const MissionRunOptions& o, const std::string& command) {
  MissionInputs in = PrepareMissionInputs(o, command);
  // Faults (none unless the config has a faults: section) act where the true robot is simulated: the
  // world it is built from, then the simulated robot's cameras and actuators.
  ApplySceneFaults(in.params.faults, &in.scene);
  Simulator sim(in.scene);
  const std::string config = o.config.empty() ? in.robot.file + ": mission" : o.config;
  SimulatedRobot robot = WithErrorContext(config, [&] { return SimulatedRobot(sim, in.params.faults); });
  if (!o.quiet)
    fmt::print(stderr, "vsrrt {}: robot {}, scene '{}' ({}), planner {}, detector {} at ratio {}\n", command,
               in.robot.name, in.scene.name, in.scene.source, in.params.planner.planner,
               in.params.servo.servo.features.detector, in.params.servo.servo.matching.ratio);
  const MissionResult result = RunMission(robot, MissionRobot{in.description.srdf, in.robot.planning_group}, in.params,
                                          MakeProgressDisplay(!o.quiet));
  return WriteMissionOutputs(result, in, o);
}

nlohmann::json MissionRunRecord(const MissionResult& result, const MissionInputs& in, std::optional<std::uint64_t> seed,
                                const nlohmann::json& extra) {
  nlohmann::json run = MissionRunJson(result, in.params, seed, in.scene_name);
  run["robot"] = ToJson(in.robot);
  run["scene_source"] = in.scene.source;
  run["target"] = in.scene.target;
  for (const auto& [key, value] : extra.items()) run[key] = value;
  return run;
}

void WriteMissionFiles(const MissionResult& result, const MissionParams& params, const nlohmann::json& run,
                       const std::string& out, bool no_report) {
  // Images in memory first, then the files; run.json last (it says the run is complete).
  std::map<std::string, ImageU8> images;
  images["overview.png"] = result.overview;
  images["overview_final.png"] = result.overview_final;
  if (result.perception) images["pedestal_rgb.png"] = result.perception->image.rgb;
  images["segmentation.png"] = result.segmentation_image;
  images["path.png"] = result.path_image;
  if (result.servo) {
    const ServoSimulationResult& s = *result.servo;
    images["wrist_reference.png"] = s.reference.image;
    if (!s.frames.empty()) {
      images["wrist_open_loop.png"] = s.frames.front().image;
      images["wrist_final.png"] = s.frames.back().image;
      images["frames.png"] = DrawServoFrames(StartMiddleEnd(s.frames), s.reference.image);
    }
    if (!s.history.empty())
      images["error.png"] = DrawServoErrorCurves(s.history, params.servo.servo.convergence_threshold_px);
  }
  const auto image = [&](const char* name) { return images.count(name) ? images.at(name) : ImageU8(); };
  ReportFigures figures;
  figures.overview = result.overview_final.empty() ? result.overview : result.overview_final;
  figures.pedestal_rgb = image("pedestal_rgb.png");
  figures.segmentation = result.segmentation_image;
  figures.path = result.path_image;
  figures.servo_frames = image("frames.png");
  figures.wrist_reference = image("wrist_reference.png");
  figures.wrist_open_loop = image("wrist_open_loop.png");
  figures.wrist_final = image("wrist_final.png");
  const std::string html = no_report ? std::string() : RenderReportHtml(run, figures);

  MakeDirectories(out);
  for (const auto& [name, picture] : images)
    if (!picture.empty()) WritePng(out + "/" + name, picture);
  if (!no_report) WriteFileAtomic(out + "/report.html", html);
  WriteJson(out + "/run.json", run);
}

int WriteMissionOutputs(const MissionResult& result, const MissionInputs& in, const MissionRunOptions& o,
                        const nlohmann::json& extra) {
  const MissionParams& params = in.params;
  const Scene& scene = in.scene;
  const nlohmann::json run = MissionRunRecord(result, in, o.scene.seed, extra);
  WriteMissionFiles(result, params, run, o.scene.out, o.no_report);

  fmt::print("{}: {} | {} obstacles | {} {} | open loop {} | servo {} in {} images | final {} | {} collisions | "
             "{:.1f} s -> {}\n",
             scene.source.empty() ? scene.name : scene.source, result.status,
             run["obstacles_detected"].is_null() ? "-" : run["obstacles_detected"].dump(), params.planner.planner,
             result.plan ? fmt::format("{:.1f} ms", 1e3 * result.plan->planning_time_s) : "-",
             std::isfinite(result.open_loop_position_error_mm)
                 ? fmt::format("{:.1f} mm {:.2f} deg", result.open_loop_position_error_mm,
                               result.open_loop_orientation_error_deg)
                 : "-",
             result.servo ? result.servo->status_name() : "-", result.servo ? result.servo->iterations : 0,
             std::isfinite(result.final_position_error_mm)
                 ? fmt::format("{:.2f} mm {:.3f} deg", result.final_position_error_mm,
                               result.final_orientation_error_deg)
                 : "-",
             result.collisions, result.wall_time_s, o.scene.out);
  return result.success ? kExitOk : kExitFailure;
}

}  // namespace vsrrt::app
