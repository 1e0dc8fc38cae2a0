#pragma once
// The whole mission over ROS 1 (`vsrrt ros-mission`): the robot behind topics (TopicRobot), the same
// RunMission as `vsrrt run`, the status published as it goes (vsrrt_msgs/MissionStatus, latched), the
// obstacles and the planned wrist-camera path as RViz markers. The mission first waits for its topics;
// when one stays silent the run ends with the status "waiting_for_topics: ..." and no stage runs.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <ros/node_handle.h>

#include "ros/ros_nodes.h"
#include "ros/topic_robot.h"
#include "vsrrt/pipeline/mission.h"

namespace vsrrt::ros1 {

/// The mission node's topics (private parameters status_topic, markers_topic) and its robot's.
struct MissionNodeOptions {
  TopicRobotOptions robot;
  std::string status_topic = "/vsrrt/mission/status";    ///< vsrrt_msgs/MissionStatus, latched.
  std::string markers_topic = "/vsrrt/mission/markers";  ///< visualization_msgs/MarkerArray, latched.

  /// The defaults overridden by the node's private parameters.
  /// @throws vsrrt::Error naming the parameter on a bad value.
  static MissionNodeOptions FromParams(const ros::NodeHandle& private_node);
};

/// The status of a mission that never started because a topic stayed silent.
inline constexpr const char* kWaitingForTopics = "waiting_for_topics";

/// Waits for the topics, then runs the mission on the robot behind them (see the file comment);
/// `display` also gets every progress event. `nominal`: the controllers' model; `task`: the chain and
/// the goal (replaced by the goal topic's when options.robot.goal_from_topic). Call after ros::init.
/// @throws vsrrt::Error only on invalid parameters.
RosMissionRun RunMissionOverRos(std::shared_ptr<const RobotModel> nominal, const ArmTask& task,
                                const MissionRobot& robot, const MissionParams& params,
                                const MissionNodeOptions& options, const MissionProgressCallback& display = {});

}  // namespace vsrrt::ros1
