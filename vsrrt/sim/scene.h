#pragma once
// The description of a tabletop world (plain data): robot, table, objects, cameras and the goal.
// Loaded from a scene file (YAML, see scenes/tabletop.yaml) or drawn at random from a seed.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/robot/kinematic_error.h"
#include "vsrrt/robot/robot_description.h"

namespace vsrrt {

enum class ObjectShape { kBox, kCylinder };

/// A static object on the table.
struct SceneObject {
  std::string name;
  ObjectShape shape = ObjectShape::kBox;
  Vector3 size = Vector3::Constant(0.1);  ///< box: full extents [m]; cylinder: (diameter, diameter, height) [m].
  Pose X_WO = Pose::Identity();           ///< Pose of the object's centre in world.
  std::uint32_t texture_seed = 0;         ///< Seed of its generated texture.
  /// Painted one flat colour instead of its texture (the fault matrix's texture-less target).
  bool flat_colour = false;
};

/// The table: a box whose top face is at X_WT.translation().z() + size.z() / 2.
struct TableSpec {
  Vector3 size{0.8, 1.4, 0.04};  ///< Full extents of the top slab [m].
  Pose X_WT = Pose::Identity();  ///< Centre of the top slab in world.
  double leg_height = 0.7;       ///< Legs drawn below the slab [m] (visual and collision).
  std::uint32_t texture_seed = 0;
  double top_z() const { return X_WT.translation().z() + size.z() / 2; }
};

/// Depth noise: sigma(z) = sigma_base + sigma_quadratic * z^2 [m], plus a fraction of dropped pixels.
struct DepthNoise {
  bool enabled = false;
  double sigma_base = 0.0005;       ///< [m]
  double sigma_quadratic = 0.0015;  ///< [1/m] (Kinect-like: 1.5 mm at 1 m)
  double dropout = 0.0;             ///< Fraction of pixels set to NaN.
  std::uint64_t seed = 0;
};

/// The pedestal RGB-D camera overlooking the table.
struct DepthCameraSpec {
  CameraIntrinsics intrinsics = CameraIntrinsics::FromHorizontalFov(640, 480, 58.0 * 3.14159265358979 / 180);
  Pose X_WC = Pose::Identity();   ///< True pose of the optical frame (x right, y down, z forward) in world.
  double z_near = 0.1, z_far = 6.0;  ///< Clipping planes [m].
  DepthNoise noise;
  /// Calibration error of the pose handed to perception: X_WC_reported = X_WC * X_error.
  Pose calibration_error = Pose::Identity();
};

/// The wrist RGB camera, rigidly at the robot's hand-camera link.
struct WristCameraSpec {
  std::string link = "left_hand_camera";  ///< Optical frame link of the camera in the URDF.
  CameraIntrinsics intrinsics;            ///< Default 640x400, fx = fy = 404 (set in scene.cc).
  double z_near = 0.01, z_far = 4.0;      ///< [m]
};

/// The robot: its URDF (nominal), initial joint positions and kinematic error. A robot config
/// (configs/robots/*.yaml) fills it; the defaults are the default robot's.
struct RobotSpec {
  std::string urdf = "models/baxter/baxter.urdf";  ///< A path (ResolveDataPath) or a package:// URI.
  PackageSearchPath package_path;                    ///< For package:// URIs of the URDF and its meshes.
  std::vector<AddedLink> added_links;                ///< Links added to the URDF (a camera frame it lacks).
  std::map<std::string, double> initial_q;           ///< [rad] by joint name; absent joints start at 0.
  KinematicErrorParams kinematic_error;
  std::string arm_chain_base = "base";               ///< The arm the servo and the goal's IK use: from here...
  std::string arm_chain_tip = "left_hand_camera";    ///< ...to the wrist camera's optical frame.
  /// The URDF, package path and added links (no SRDF: the simulator needs none).
  RobotDescriptionSource Source() const { return {urdf, "", package_path, added_links}; }
};

/// A thin textured slab that can pass between the wrist camera and what it looks at (the fault
/// matrix's occluder): a MuJoCo mocap body, rendered by every camera, colliding with nothing (it is
/// moved by Simulator::SetOccluderPose, not by physics), parked out of every camera's range until then.
struct OccluderSpec {
  bool enabled = false;
  Vector3 size{0.2, 0.1, 0.005};  ///< Full extents [m] in its own frame (z: its thickness).
  std::uint32_t texture_seed = 0;
};

/// A whole scene. World frame = the robot's root link frame (x forward, z up); the floor is at floor_z.
struct Scene {
  std::string name = "tabletop";
  std::string source;  ///< File it came from, or "seed N".
  std::uint64_t seed = 0;
  double floor_z = -0.93;  ///< [m]
  RobotSpec robot;
  TableSpec table;
  std::vector<SceneObject> objects;
  std::string target;  ///< Name of the target object (the one the goal looks at).
  Pose goal_X_WC = Pose::Identity();  ///< Goal pose of the wrist camera optical frame in world.
  DepthCameraSpec depth_camera;
  WristCameraSpec wrist_camera;
  OccluderSpec occluder;  ///< None unless a fault adds it.
};

/// Loads a scene file over `base` (a robot config's scene, or the struct defaults): fields absent from
/// the file keep base's values; its objects replace base's.
/// @throws vsrrt::Error naming the file, the field and the value on any problem.
Scene LoadScene(const std::string& path, const Scene& base);
/// LoadScene over DefaultSceneStructs().
Scene LoadScene(const std::string& path);

/// Reads a wrist camera section ({link, width, height, fx, fy, cx, cy, distortion, z_near, z_far}) over
/// `camera`; fields absent keep its values. @throws vsrrt::Error naming `context` and the field.
void ReadWristCameraSpec(const YAML::Node& node, const std::string& context, WristCameraSpec* camera);

/// The default scene file (scenes/tabletop.yaml under DataDir()).
std::string DefaultScenePath();

/// A Scene with every struct at its default (cameras, robot error model), no table objects.
Scene DefaultSceneStructs();

/// Goal pose of the wrist camera looking straight down at the top of `target` from `standoff` [m]
/// above it, turned by `yaw` [rad] about the world z axis.
Pose TopDownView(const SceneObject& target, double standoff, double yaw);

}  // namespace vsrrt
