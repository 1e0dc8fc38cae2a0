#pragma once
// What `vsrrt run` and `vsrrt demo` share: options, the progress display, and the outputs of a mission.

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/vsrrt/scene_options.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/pipeline/robot_config.h"

namespace vsrrt::app {

/// Options of one mission run.
struct MissionRunOptions {
  SceneOptions scene;
  std::string config;    ///< Mission parameters (YAML, MissionParams::FromYaml); flags override it.
  std::string planner;   ///< Planner name (default FastRRTConnect).
  double planning_time = 0;  ///< Planner time limit [s] (0: the config's / 1 s).
  std::string detector;  ///< Keypoint detector (default surf).
  double ratio = 0;      ///< Lowe's ratio (0: the config's / 0.5).
  int max_matches = -1;  ///< N best matches (-1: the config's / all).
  std::string perception_method;  ///< "fast" or "paper" (empty: the config's / fast).
  std::string obstacles;  ///< "boxes", "hulls" or "octomap" (empty: the config's / boxes).
  bool servo_during_execution = false;  ///< Hand the trajectory's end over to the servo (else: the config's).
  bool self_calibrate_camera = false;   ///< Correct the pedestal camera's pose by ICP (else: the config's).
  double servo_occlusion_hold = -1;     ///< servo.servo.occlusion_hold_s [s] (< 0: the config's).
  bool quiet = false;    ///< No progress display.
  bool no_report = false;  ///< Skip report.html.
};

/// Adds the mission options (--scene, --seed, --config, --planner, ...) to `sub`.
void AddMissionRunOptions(CLI::App& sub, MissionRunOptions* options, bool out_required);

/// Everything a mission run is given, checked before anything runs.
struct MissionInputs {
  RobotConfig robot;              ///< The robot config (--robot).
  RobotDescription description;   ///< Its URDF and SRDF, checked against the config.
  MissionParams params;           ///< The robot's parameters, --config over them, then the flags.
  Scene scene;                    ///< --scene / --seed over the robot's base scene.
  std::string scene_name;         ///< The scene file, or the scene's name.
};

/// The robot's mission parameters (its config's `mission` sections), with `config` (a YAML file or a
/// run.json; empty: none) over them. @throws vsrrt::Error naming the file and field.
MissionParams RobotMissionParams(const RobotConfig& robot, const std::string& config);

/// Resolves the robot, the parameters (with the flags) and the scene of `options`; prints the SRDF's
/// warnings on stderr. @throws vsrrt::Error on bad input, naming the file, field or value.
MissionInputs PrepareMissionInputs(const MissionRunOptions& options, const std::string& command);

/// The progress display on stderr (one line per stage, the servo's images in place); a no-op when
/// `enabled` is false.
MissionProgressCallback MakeProgressDisplay(bool enabled);

/// run.json's content: MissionRunJson plus robot, scene_source and target, then the fields of `extra`.
/// `seed`: the scene's seed (nullopt: the scene as given).
nlohmann::json MissionRunRecord(const MissionResult& result, const MissionInputs& inputs, std::optional<std::uint64_t> seed,
                                const nlohmann::json& extra = nlohmann::json::object());

/// Writes `run` (MissionRunRecord's), report.html (unless `no_report`) and the images into `out`
/// (created), run.json last. Prints nothing. @throws vsrrt::Error naming a file that cannot be written.
void WriteMissionFiles(const MissionResult& result, const MissionParams& params, const nlohmann::json& run,
                       const std::string& out, bool no_report);

/// Writes run.json (MissionRunRecord), report.html and its images into options.scene.out, run.json last
/// (WriteMissionFiles); prints the one-line summary (stdout). Returns the exit code: 0 success, 1 a stage failed.
int WriteMissionOutputs(const MissionResult& result, const MissionInputs& inputs, const MissionRunOptions& options,
                        const nlohmann::json& extra = nlohmann::json::object());

/// Runs the mission and writes run.json, report.html and its images into options.scene.out; prints the
/// progress (stderr) and the one-line summary (stdout). Returns the exit code: 0 success, 1 a stage failed.
/// @throws vsrrt::Error on bad input (before anything is written).
int RunMissionAndWrite(const MissionRunOptions& options, const std::string& command);

}  // namespace vsrrt::app
