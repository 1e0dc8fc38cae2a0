#pragma once
// What `vsrrt run` and `vsrrt demo` share: options, the progress display, and the outputs of a mission.

#include <string>

#include <CLI/CLI.hpp>

#include "apps/vsrrt/scene_options.h"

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
  bool quiet = false;    ///< No progress display.
  bool no_report = false;  ///< Skip report.html.
};

/// Adds the mission options (--scene, --seed, --config, --planner, ...) to `sub`.
void AddMissionRunOptions(CLI::App& sub, MissionRunOptions* options, bool out_required);

/// Runs the mission and writes run.json, report.html and its images into options.scene.out; prints the
/// progress (stderr) and the one-line summary (stdout). Returns the exit code: 0 success, 1 a stage failed.
/// @throws vsrrt::Error on bad input (before anything is written).
int RunMissionAndWrite(const MissionRunOptions& options, const std::string& command);

}  // namespace vsrrt::app
