#pragma once
// Random cluttered tabletops: object count, sizes, poses and textures, a target object and a goal
// pose of the wrist camera (a pre-grasp view of the target) that the nominal arm can reach.

#include <cstdint>
#include <string>

#include <yaml-cpp/yaml.h>

#include "vsrrt/sim/scene.h"

namespace vsrrt {

/// Ranges the generator draws from; the defaults give 3-6 objects on the default table.
struct SceneGeneratorParams {
  int min_objects = 3, max_objects = 6;
  double min_side = 0.05, max_side = 0.18;      ///< Box footprint sides / cylinder diameters [m].
  double min_height = 0.04, max_height = 0.25;  ///< [m]
  double target_max_height = 0.15;              ///< The target is kept low enough to look down on [m].
  double min_gap = 0.04;                        ///< Clearance between object footprints [m].
  double min_standoff = 0.25, max_standoff = 0.35;  ///< Camera height above the target's top [m].
  double max_goal_yaw = 0.8;                    ///< |yaw| of the goal view about world z [rad].
  double min_goal_clearance = 0.10;             ///< Goal camera above any nearby object's top [m].
  /// Where the target's centre is drawn, in the table frame [m] (x away from the robot, y to its left),
  /// each range clipped to keep the target on the table. The defaults: the left arm's comfortable region
  /// of the default scene.
  double target_x_min = -1e9, target_x_max = 0.05;  ///< Also within +-(half the table's length - 0.15).
  double target_y_min = 0.0, target_y_max = 0.45;   ///< Also within +-(half the table's width - 0.12).
};

/// Reads SceneGeneratorParams (fields as in the struct) from YAML; absent fields keep `defaults`.
/// @throws vsrrt::Error naming `context` and the field on an unknown or bad value.
SceneGeneratorParams ParseSceneGeneratorParams(const YAML::Node& node, const std::string& context,
                                               const SceneGeneratorParams& defaults = {});

/// Draws a scene from `seed` on top of `base` (its robot, table and cameras; its objects are replaced).
/// Deterministic: the same seed and base give the same scene. The kinematic error seed becomes `seed`.
/// @throws vsrrt::Error when no reachable goal was found (after many draws; should not happen with
/// the default table).
Scene GenerateScene(std::uint64_t seed, const Scene& base, const SceneGeneratorParams& params = {});

}  // namespace vsrrt
