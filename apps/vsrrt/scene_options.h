#pragma once
// The options every scene-based subcommand shares: --robot, --package-path, --scene, --seed, --out.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "vsrrt/pipeline/robot_config.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt::app {

struct SceneOptions {
  std::string robot;                        ///< Robot config; empty: configs/robots/baxter.yaml.
  std::vector<std::string> package_paths;   ///< Folders searched first for package:// URIs.
  std::string scene_file;                   ///< Empty: the robot's default scene.
  std::optional<std::uint64_t> seed;        ///< Set: draw a random tabletop from this seed.
  std::string out;                          ///< Output folder.
};

/// Adds --robot and --package-path to `sub`.
void AddRobotOptions(CLI::App& sub, SceneOptions* options);

/// Adds --robot, --package-path, --scene, --seed and (when `out_required`) a required --out to `sub`.
void AddSceneOptions(CLI::App& sub, SceneOptions* options, bool out_required = true);

/// The robot config (--robot, or the default), --package-path folders first in its search path.
/// @throws vsrrt::Error naming the file and field.
RobotConfig ResolveRobotConfig(const SceneOptions& options);

/// The scene file (or the robot's default scene) read over the robot's base scene, then the seeded
/// scene drawn on it when --seed was given. @throws vsrrt::Error naming the file, field and value.
Scene ResolveScene(const SceneOptions& options, const RobotConfig& robot);

/// As above with ResolveRobotConfig(options).
Scene ResolveScene(const SceneOptions& options);

}  // namespace vsrrt::app
