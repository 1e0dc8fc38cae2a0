#pragma once
// What the render and demo subcommands write: images of the scene and its ground truth as JSON.

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "vsrrt/common/image.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt::app {

/// The images of one look at the scene, kept in memory until every one exists.
struct SceneImages {
  std::map<std::string, ImageU8> rgb;   ///< File name -> 8-bit image.
  std::map<std::string, ImageU16> u16;  ///< File name -> 16-bit image.
};

/// Renders overview.png, rgb.png (pedestal colour), depth.png (colour-mapped), depth_mm.png and
/// wrist.png of the simulator's current state.
SceneImages RenderSceneImages(Simulator& sim);

/// Ground truth of the current state: objects (pose, size, world box), table, target, goal pose,
/// the true and the nominal hand-camera pose and their difference, cameras (intrinsics, true and
/// reported poses), joint positions, the kinematic error applied and the scene's source.
nlohmann::json GroundTruthJson(const Simulator& sim);

/// Writes every image into `dir` (which must exist); each file appears whole or not at all.
void WriteImages(const std::string& dir, const SceneImages& images);

}  // namespace vsrrt::app
