#pragma once
// A robot as the mission uses it, from a robot config (configs/robots/<name>.yaml): its URDF and SRDF
// (and where package:// URIs are found), the group the mission plans, the wrist camera (its link, or a
// mount on a link when the URDF has no camera frame, and its intrinsics), the mission parameters it
// needs (the arms the self-filter removes, the crop box...) and the simulator's extras (its default
// scene: table, pedestal camera, start pose; and where the scene generator puts targets).
//
// Relative paths in a config are against the config file's folder; `urdf` and `srdf` may be package://
// URIs. A config names no code: a robot the project has never seen is a new config file.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/robot/robot_description.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/scene_generator.h"

namespace vsrrt {

/// The robot config. Plain data; LoadRobotConfig fills it.
struct RobotConfig {
  std::string name;                    ///< `name`, else the config file's stem.
  std::string file;                    ///< The config file it came from (resolved).
  RobotDescriptionSource description;  ///< URDF, SRDF, package search path; the camera mount as an added link.
  std::string planning_group;          ///< The SRDF group the mission plans; it must move the camera link.
  std::string arm_base_link;           ///< The servo's and the goal IK's chain: from this link...
  WristCameraSpec wrist_camera;        ///< ...to wrist_camera.link, its optical frame (z forward, x right, y down).
  std::string scene;                   ///< The robot's default scene file (resolved).
  SceneGeneratorParams scene_generator;  ///< Where `--seed N` scenes put their objects and target.
  /// Mission parameter sections (as `vsrrt run --config` reads them) the robot needs, under the user's.
  YAML::Node mission;
};

/// configs/robots/baxter.yaml under DataDir(): the default robot.
std::string DefaultRobotConfigPath();

/// Reads a robot config. Fields: name, urdf (required), srdf, package_paths (list), planning_group
/// (required), arm_base_link (required), wrist_camera {link (required), mount {parent, xyz, rpy_deg},
/// width, height, fx, fy, cx, cy, distortion, z_near, z_far}, scene (required), scene_generator {...as
/// SceneGeneratorParams}, mission {...sections}. `extra_package_paths` (e.g. from --package-path) come
/// before the config's own; $ROS_PACKAGE_PATH after them.
/// @throws vsrrt::Error naming the file and the field on an unknown field or a bad value.
RobotConfig LoadRobotConfig(const std::string& path, const std::vector<std::string>& extra_package_paths = {});

/// Loads the description and checks the config against it: the planning group exists and moves the
/// camera link, the arm base link and the camera link exist, the camera link is below the base, and
/// the self-filter's arms (mission.perception.self_filter.arms) name links of the URDF.
/// @throws vsrrt::Error naming the config file and the field, or the URDF / SRDF and the element.
RobotDescription LoadRobotConfigDescription(const RobotConfig& config);

/// Puts the robot into a scene: URDF, package path, camera mount, arm chain and wrist camera.
void PlaceRobot(const RobotConfig& config, Scene* scene);

/// The scene every scene of this robot starts from: the struct defaults with the robot placed; a scene
/// file is read over it.
Scene RobotBaseScene(const RobotConfig& config);

/// The robot's default scene (config.scene read over RobotBaseScene).
/// @throws vsrrt::Error naming the scene file.
Scene RobotDefaultScene(const RobotConfig& config);

/// JSON of the config for run records: name, file, urdf, srdf, package paths, group, camera link.
nlohmann::json ToJson(const RobotConfig& config);

}  // namespace vsrrt
