#pragma once
// The options every scene-based subcommand shares: --scene, --seed, --out.

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "vsrrt/sim/scene.h"

namespace vsrrt::app {

struct SceneOptions {
  std::string scene_file;              ///< Empty: the built-in default scene.
  std::optional<std::uint64_t> seed;   ///< Set: draw a random tabletop from this seed.
  std::string out;                     ///< Output folder.
};

/// Adds --scene, --seed and (when `out_required`) a required --out to `sub`.
void AddSceneOptions(CLI::App& sub, SceneOptions* options, bool out_required = true);

/// Loads the scene file (or the default), then draws the seeded scene on it when --seed was given.
/// @throws vsrrt::Error naming the file, field and value.
Scene ResolveScene(const SceneOptions& options);

}  // namespace vsrrt::app
