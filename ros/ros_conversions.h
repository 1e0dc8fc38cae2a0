#pragma once
// Between ROS 1 messages and the project's plain types: images (through cv_bridge), camera info,
// poses and transforms, organized point clouds, joint states, the obstacles and the planned path as
// RViz markers, the simulator's ground truth (a truth scene as markers, contact counts) and the servo's
// reference. Every reader checks what it is given and throws vsrrt::Error naming the field.

#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>
#include <vsrrt_msgs/RobotContacts.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/obstacle.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/pipeline/robot_interface.h"
#include "vsrrt/sim/collision_monitor.h"

namespace vsrrt::ros1 {

// ---- images --------------------------------------------------------------------------------------
/// An 8-bit image as rgb8 (3 channels) or mono8 (1 channel).
sensor_msgs::Image ToImageMsg(const ImageU8& image, const std_msgs::Header& header);
/// A float image as 32FC1 (e.g. metric depth [m], NaN = unknown).
sensor_msgs::Image ToImageMsg(const ImageF& image, const std_msgs::Header& header);
/// Any colour or grey encoding cv_bridge knows, as RGB (3 channels).
/// @throws vsrrt::Error naming `what` and the encoding when it cannot be converted.
ImageU8 RgbFromImageMsg(const sensor_msgs::Image& msg, const std::string& what);
/// mono8 (or any 8-bit grey), 1 channel. @throws vsrrt::Error naming `what` and the encoding.
ImageU8 MonoFromImageMsg(const sensor_msgs::Image& msg, const std::string& what);
/// 32FC1 [m] or 16UC1 [mm] (0 = unknown) as metres, NaN = unknown. @throws vsrrt::Error naming `what`.
ImageF DepthFromImageMsg(const sensor_msgs::Image& msg, const std::string& what);

// ---- cameras and poses ---------------------------------------------------------------------------
/// A pinhole camera's info: K, P (no rectification), plumb_bob D.
sensor_msgs::CameraInfo ToCameraInfo(const CameraIntrinsics& intrinsics, const std_msgs::Header& header);
/// The intrinsics of a camera info (K, plumb_bob or no D).
/// @throws vsrrt::Error naming `what` and the field on a zero size, a non-positive focal length or
/// an unknown distortion model.
CameraIntrinsics FromCameraInfo(const sensor_msgs::CameraInfo& msg, const std::string& what);
/// X as a ROS pose (translation [m], unit quaternion).
geometry_msgs::Pose ToPoseMsg(const Pose& X);
/// A ROS pose as X (the quaternion normalized). @throws vsrrt::Error naming `what` on a non-finite or zero one.
Pose FromPoseMsg(const geometry_msgs::Pose& msg, const std::string& what);
/// X as a ROS transform.
geometry_msgs::Transform ToTransformMsg(const Pose& X);
/// A ROS transform as X. @throws vsrrt::Error naming `what` on a non-finite or zero quaternion.
Pose FromTransformMsg(const geometry_msgs::Transform& msg, const std::string& what);

// ---- clouds and joints ---------------------------------------------------------------------------
/// A cloud as PointCloud2 with fields x y z (float32) and, when it has colours, rgb (float32 holding
/// 0x00RRGGBB, as PCL and openni write it); width x height kept (organized), NaN points kept.
sensor_msgs::PointCloud2 ToPointCloud2(const PointCloud& cloud, const std_msgs::Header& header);
/// A PointCloud2 with float32 x y z (and rgb or rgba when present) as a cloud, organization kept.
/// @throws vsrrt::Error naming `what` and the field when x, y or z is missing or not float32, or the
/// data is shorter than width x height points.
PointCloud FromPointCloud2(const sensor_msgs::PointCloud2& msg, const std::string& what);
/// A pedestal frame from an organized cloud in the camera's optical frame: cloud_C (and the colour view
/// when the cloud has colours), the intrinsics, the camera's pose X_WC (from tf) and the joints q.
/// @throws vsrrt::Error as FromPointCloud2.
PedestalFrame ToPedestalFrame(const sensor_msgs::PointCloud2& cloud, const CameraIntrinsics& intrinsics,
                              const Pose& X_WC, VectorX q, const std::string& what);
/// The positions of `names` in a joint state [rad].
/// @throws vsrrt::Error naming `what` and the first joint it lacks, or a position count unlike the names'.
VectorX JointPositionsFromState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                                const std::string& what);
/// The velocities of `names` [rad/s]; zeros when the message has none.
/// @throws vsrrt::Error as JointPositionsFromState.
VectorX JointVelocitiesFromState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                                 const std::string& what);

// ---- markers -------------------------------------------------------------------------------------
/// The obstacles as CUBE markers (namespace "obstacles", one id per obstacle, the table grey, objects
/// orange, half transparent) after a DELETEALL of the namespace.
visualization_msgs::MarkerArray ObstacleMarkers(const std::vector<Obstacle>& obstacles, const std_msgs::Header& header);
/// A LINE_STRIP marker (namespace "planned_path") through points p_W [m], 5 mm wide, green.
visualization_msgs::Marker PathMarker(const std::vector<Vector3>& points, const std_msgs::Header& header);

/// A truth scene as markers, one per shape, in the order of scene.shapes: CUBE (scale = full extents),
/// CYLINDER (2r, 2r, length), SPHERE (2r); namespace = the truth ("table", "robot", "other", "object",
/// object shapes' text = "<index>:<name>"); the floor as a "floor" CUBE at floor_z. Mesh shapes are
/// left out (the truth labelling needs primitives).
visualization_msgs::MarkerArray TruthSceneMarkers(const SyntheticScene& scene, const std_msgs::Header& header);
/// The truth scene back: shapes, objects (a box object's box, a cylinder's d x d x h box, yaw free),
/// the table's normal and top from its first "table" CUBE, the floor.
/// @throws vsrrt::Error naming the marker on an unknown namespace or type, or a bad object text.
SyntheticScene TruthSceneFromMarkers(const visualization_msgs::MarkerArray& msg);

// ---- contacts ------------------------------------------------------------------------------------
/// A collision monitor's counts (cumulative) as a message.
vsrrt_msgs::RobotContacts ToContactsMsg(const CollisionMonitor& monitor, const std_msgs::Header& header);
/// The contacts between two cumulative messages: records and a summary line of the pairs that grew,
/// e.g. "3 contacts: left_hand - table (3, 0.8 mm)" or "no contact".
ContactTally ContactsBetween(const vsrrt_msgs::RobotContacts& before, const vsrrt_msgs::RobotContacts& after);

}  // namespace vsrrt::ros1
