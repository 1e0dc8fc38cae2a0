// vsrrt servo: take the reference at the goal, land where the open loop lands, and servo the wrist camera
// onto the goal with IBVS; score the true hand camera against the goal.
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/servo_figures.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt::app {
namespace {

struct ServoOptions {
  SceneOptions scene;
  std::string config;
  std::string detector = "surf";
  double ratio = 0.5;
  int max_features = 0;
  int max_matches = 0;
  int max_iterations = 0;
  double gain = 0;
  std::string interaction;
  bool no_mask = false;
  bool save_reference = false;
  bool save_frames = false;
};

int RunServo(const ServoOptions& o, const CLI::App& sub) {
  // Parameters: the config file (if any), then the flags given on the command line; all checked before
  // anything runs.
  const RobotConfig robot = ResolveRobotConfig(o.scene);
  ServoSimulationParams params = ServoSimulationParams::FromYaml(
      MergeYaml(robot.mission["servo"], o.config.empty() ? YAML::Node() : LoadYamlFile(o.config)),
      o.config.empty() ? robot.file + ": mission.servo" : o.config);
  auto given = [&](const char* name) { return sub.get_option(name)->count() > 0; };
  ServoParams& servo = params.servo;
  if (given("--detector")) servo.features.detector = o.detector;
  if (given("--ratio")) servo.matching.ratio = o.ratio;
  if (given("--max-features")) servo.features.max_features = o.max_features;
  if (given("--max-matches")) servo.matching.max_matches = o.max_matches;
  if (given("--max-iterations")) servo.max_iterations = o.max_iterations;
  if (given("--gain")) servo.gain = o.gain;
  if (given("--interaction")) servo.interaction = ParseInteractionMatrixType(o.interaction);
  if (given("--no-mask")) params.mask_robot = !o.no_mask;
  WithErrorContext("invalid parameter", [&] {
    params.Validate();
  });
  const Scene scene = ResolveScene(o.scene, robot);

  // The run, then every output in memory, then the files.
  Simulator sim(scene);
  const ServoSimulationResult result = RunServoInSimulation(sim, params);
  nlohmann::json json = result.ToJson();
  json["scene"] = scene.name;
  json["scene_source"] = scene.source;
  json["seed"] = o.scene.seed ? nlohmann::json(*o.scene.seed) : nlohmann::json();
  json["target"] = scene.target;
  json["params"] = params.ToJson();
  const ImageU8 frames = DrawServoFrames(StartMiddleEnd(result.frames), result.reference.image);
  const ImageU8 curves = DrawServoErrorCurves(result.history, params.servo.convergence_threshold_px);

  MakeDirectories(o.scene.out);
  if (o.save_reference) SaveServoReference(result.reference, o.scene.out + "/reference");
  if (o.save_frames) {
    MakeDirectories(o.scene.out + "/frames");
    for (const ServoFrame& f : result.frames)
      WritePng(fmt::format("{}/frames/iteration_{:04d}.png", o.scene.out, f.iteration), f.image);
  }
  WritePng(o.scene.out + "/frames.png", frames);
  WritePng(o.scene.out + "/error.png", curves);
  WriteJson(o.scene.out + "/servo.json", json);

  const double last_error = result.history.empty() ? NAN : result.history.back().mean_error_px;
  fmt::print("servo: scene '{}' ({}), {} at ratio {}: {} after {} iterations ({:.2f} px)\n", scene.name,
             scene.source, params.servo.features.detector, params.servo.matching.ratio, to_string(result.status),
             result.iterations, last_error);
  fmt::print("  true hand camera vs goal: {:.2f} mm, {:.3f} deg at the start -> {:.2f} mm, {:.3f} deg at the end -> {}\n",
             result.initial_position_error_mm, result.initial_orientation_error_deg, result.final_position_error_mm,
             result.final_orientation_error_deg, o.scene.out);
  return result.converged() ? kExitOk : kExitFailure;
}

const int kServoRegistered = RegisterCommand({
    "servo",
    "Visual servoing in simulation: reference at the goal, open-loop landing, IBVS to the goal",
    40,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ServoOptions>();
      AddSceneOptions(sub, &o->scene, /*out_required=*/true);
      sub.add_option("--config", o->config, "Servo parameters (YAML: servo: {...}, mask_robot, ...); flags override it");
      sub.add_option("--detector", o->detector, "Keypoint detector: surf, sift, orb, akaze, brisk")->capture_default_str();
      sub.add_option("--ratio", o->ratio, "Lowe's ratio test threshold in (0, 1]; 1 keeps every nearest neighbour")
          ->capture_default_str();
      sub.add_option("--max-features", o->max_features, "Keep the N strongest keypoints per image (0 = all)");
      sub.add_option("--max-matches", o->max_matches, "Keep the N best matches (0 = all)");
      sub.add_option("--max-iterations", o->max_iterations, "Images before the run stops with iteration_limit");
      sub.add_option("--gain", o->gain, "IBVS gain lambda [1/s]");
      sub.add_option("--interaction", o->interaction, "Interaction matrix at: desired (default), current, mean");
      sub.add_flag("--no-mask", o->no_mask, "Do not hide the gripper fingers from the detector");
      sub.add_flag("--save-reference", o->save_reference, "Also write the reference (image, mask, features) to OUT/reference");
      sub.add_flag("--save-frames", o->save_frames,
                   "Also write the kept live images (max_frames_kept of them, spread over the run) to "
                   "OUT/frames/iteration_NNNN.png");
      sub.footer(
          "Calibration: the TRUE robot at the goal takes the reference wrist image. Open loop: the nominal\n"
          "model's IK solution of the goal, run on the true robot, lands 1-3 cm off. Closed loop: each wrist\n"
          "image is matched to the reference, ViSP's IBVS law gives the camera twist, the nominal Jacobian the\n"
          "joint velocities. Writes servo.json (status, errors against ground truth, per-iteration error_px,\n"
          "normalized_error, matches, the measured q and the commanded q_dot), frames.png (start, middle,\n"
          "end: live above, reference below) and error.png. Exit code 0 when converged, 1 otherwise, 2 on bad\n"
          "input.");
      return [o, &sub] { return RunServo(*o, sub); };
    },
});

}  // namespace
}  // namespace vsrrt::app
