#include "ros/perception_node.h"

#include <mutex>

#include <fmt/format.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "ros/node_init.h"
#include "ros/ros_conversions.h"
#include "ros/ros_params.h"
#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/perception_simulation.h"

namespace vsrrt::ros1 {

PerceptionNodeOptions PerceptionNodeOptions::FromParams(const ros::NodeHandle& p) {
  PerceptionNodeOptions o;
  ReadParam(p, "cloud_topic", &o.cloud);
  ReadParam(p, "joint_states_topic", &o.joint_states);
  ReadParam(p, "world_frame", &o.world_frame);
  ReadParam(p, "obstacles_topic", &o.obstacles);
  return o;
}

void RunPerceptionNode(std::shared_ptr<const RobotModel> model, const SegmentationParams& params,
                       const PerceptionNodeOptions& options) {
  Segmenter segmenter(params);
  const std::vector<std::string> names = model->movable_joint_names();
  ros::NodeHandle node;
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  ros::Publisher obstacles_pub = node.advertise<visualization_msgs::MarkerArray>(options.obstacles, 10);
  std::mutex mutex;
  std::optional<VectorX> q;  // the latest joint state (the arm is at rest while the camera looks)
  const auto on_joints = [&](const sensor_msgs::JointStateConstPtr& msg) {
    try {
      const VectorX latest = JointPositionsFromState(*msg, names, options.joint_states);
      std::lock_guard<std::mutex> lock(mutex);
      q = latest;
    } catch (const Error& e) {
      LogToRos(LogLevel::kWarn, e.what());
    }
  };
  const auto on_cloud = [&](const sensor_msgs::PointCloud2ConstPtr& msg) {
    std::optional<VectorX> joints;
    {
      std::lock_guard<std::mutex> lock(mutex);
      joints = q;
    }
    if (!joints) {
      LogToRos(LogLevel::kWarn, fmt::format("{}: cloud skipped, no joint state on {} yet", options.cloud, options.joint_states));
      return;
    }
    try {
      const Pose X_WC = FromTransformMsg(
          tf.lookupTransform(options.world_frame, msg->header.frame_id, ros::Time(0), ros::Duration(1.0)).transform, "tf");
      PedestalFrame frame = ToPedestalFrame(*msg, CameraIntrinsics{}, X_WC, *joints, options.cloud);
      const PerceptionSimulationResult r = SegmentPedestalFrame(std::move(frame), segmenter, *model);
      if (!r.segmentation.ok()) {
        LogToRos(LogLevel::kWarn,
                 fmt::format("{}: {}: {}", options.cloud, to_string(r.segmentation.status), r.segmentation.message));
        return;
      }
      std_msgs::Header header;
      header.stamp = msg->header.stamp;
      header.frame_id = options.world_frame;
      obstacles_pub.publish(ObstacleMarkers(r.segmentation.obstacles, header));
    } catch (const std::exception& e) {
      LogToRos(LogLevel::kWarn, fmt::format("{}: cloud skipped: {}", options.cloud, e.what()));
    }
  };
  const auto hints = ros::TransportHints().tcpNoDelay();
  ros::Subscriber joints_sub = node.subscribe<sensor_msgs::JointState>(
      options.joint_states, 10, boost::function<void(const sensor_msgs::JointStateConstPtr&)>(on_joints),
      ros::VoidConstPtr(), hints);
  ros::Subscriber cloud_sub = node.subscribe<sensor_msgs::PointCloud2>(
      options.cloud, 2, boost::function<void(const sensor_msgs::PointCloud2ConstPtr&)>(on_cloud), ros::VoidConstPtr(), hints);
  ros::spin();
}

}  // namespace vsrrt::ros1
