#pragma once
// Perception as a ROS 1 node (`vsrrt ros-perception`): every organized cloud on the pedestal camera's
// topic -> its pose from tf, the joints at its stamp from the joint states -> the same segmentation as
// the mission's (SegmentPedestalFrame, nominal self-filter) -> the obstacles as RViz markers stamped
// like the cloud. The rosbag replay test and the latency benchmark drive it.

#include <memory>
#include <string>

#include <ros/node_handle.h>

#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt::ros1 {

/// Topics and frames of the perception node (its private parameters of the same names).
struct PerceptionNodeOptions {
  std::string cloud = "/camera/depth_registered/points";  ///< cloud_topic: sensor_msgs/PointCloud2, organized.
  std::string joint_states = "/robot/joint_states";       ///< joint_states_topic: for the self-filter.
  std::string world_frame = "base";                       ///< world_frame: the obstacles' frame.
  std::string obstacles = "/vsrrt/perception/obstacles";  ///< obstacles_topic: visualization_msgs/MarkerArray.

  /// The defaults overridden by the node's private parameters. @throws vsrrt::Error on a wrong type.
  static PerceptionNodeOptions FromParams(const ros::NodeHandle& private_node);
};

/// Segments every cloud until ROS shuts down. A cloud whose pose or joints are unknown is skipped with
/// a ROS warning; a segmentation that fails publishes no obstacles (a ROS warning names its status).
/// `model`: the nominal robot (its movable joints are looked up in the joint states).
/// @throws vsrrt::Error on invalid parameters.
void RunPerceptionNode(std::shared_ptr<const RobotModel> model, const SegmentationParams& params,
                       const PerceptionNodeOptions& options);

}  // namespace vsrrt::ros1
