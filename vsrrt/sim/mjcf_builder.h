#pragma once
// Turns a Scene and the TRUE robot model into MuJoCo MJCF text (plain strings, no MuJoCo types), plus
// the list of textures to generate and copy into the compiled model.

#include <cstdint>
#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/sim_options.h"
#include "vsrrt/sim/texture.h"

namespace vsrrt {

/// Names used in the generated model (geoms, cameras, actuators).
namespace mjcf_names {
inline constexpr const char* kRobotGeomPrefix = "robot:";    ///< "robot:<link>:<shape index>"
inline constexpr const char* kObjectGeomPrefix = "object:";  ///< "object:<scene object name>"
inline constexpr const char* kTableGeom = "table";           ///< The table's top slab.
inline constexpr const char* kTableLegPrefix = "table_leg:";  ///< "table_leg:<0..3>"
inline constexpr const char* kFloorGeom = "floor";
inline constexpr const char* kDepthCamera = "depth";   ///< The pedestal RGB-D camera.
inline constexpr const char* kWristCamera = "wrist";   ///< The wrist RGB camera.
inline constexpr const char* kServoPrefix = "servo:";  ///< "servo:<joint>" position actuators.
inline constexpr const char* kOccluder = "occluder";   ///< The occluder's mocap body and its geom.
}  // namespace mjcf_names

/// A texture declared in the MJCF as a flat builtin of the right size, whose pixels the simulator
/// replaces with GenerateTexture / GenerateCubeTexture output after compiling.
struct MjcfTexture {
  std::string name;
  bool cube = false;        ///< Cube texture (6 stacked faces) or 2D.
  int width = 0;            ///< [texel] (cube: the face side)
  int height = 0;           ///< [texel] (cube: the face side; MuJoCo stores 6 * height rows)
  std::uint32_t seed = 0;
  TextureStyle style = TextureStyle::kObject;
};

/// The generated model.
struct MjcfModel {
  std::string xml;
  std::vector<MjcfTexture> textures;
};

/// Builds the MJCF of the world: the true robot's bodies (one per link, nested as the URDF tree), hinge
/// joints with the URDF limits, collision primitives as geoms (URDF colours), position servos, the table,
/// the objects, floor, lights, the pedestal camera and the wrist camera on scene.wrist_camera.link, and
/// scene.occluder when enabled (a mocap body at OccluderParkedPosition, contype and conaffinity 0).
/// Robot geoms collide only with non-robot geoms (contype 1 / conaffinity 2 vs. 2 / 1), so the arm never
/// self-collides in physics. Cameras follow MuJoCo's convention (look along -z, y up): optical frame
/// rotated by pi about x. `offscreen_width` x `offscreen_height` sizes the offscreen buffer [px].
/// @throws vsrrt::Error when the wrist camera link is not in the model, an object has a non-positive
/// size or two objects share a name.
/// Where the occluder waits until it is moved [m, world]: 30 m below the floor, out of every camera's
/// range (and hidden by the floor from above).
Vector3 OccluderParkedPosition(const Scene& scene);

MjcfModel BuildMjcf(const Scene& scene, const RobotModel& true_robot, const SimOptions& options,
                    int offscreen_width, int offscreen_height);

}  // namespace vsrrt
