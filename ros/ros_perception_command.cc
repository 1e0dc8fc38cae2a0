// vsrrt ros-perception: the perception stage as a ROS 1 node, cloud in -> obstacles out (ros/perception_node.h).
#include <memory>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/mission_run.h"
#include "apps/vsrrt/scene_options.h"
#include "ros/ros_nodes.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/robot/robot_description.h"

namespace vsrrt::app {
namespace {

struct RosPerceptionOptions {
  SceneOptions scene;
  std::string config;
  double master_timeout = 10;  // [s]
};

int RunRosPerception(const RosPerceptionOptions& o, const std::vector<std::string>& ros_args) {
  const RobotConfig robot = ResolveRobotConfig(o.scene);
  const MissionParams params = RobotMissionParams(robot, o.config);
  const auto model = std::make_shared<const RobotModel>(LoadRobotModel(RobotBaseScene(robot).robot.Source()));
  ros1::RunPerceptionNodeMain(model, params.segmentation, {ros_args, o.master_timeout});
  return kExitOk;
}

const int kRosPerceptionRegistered = RegisterCommand({
    "ros-perception",
    "Perception as a ROS 1 node: every PointCloud2 in, its obstacles out as a MarkerArray (until Ctrl-C)",
    62,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<RosPerceptionOptions>();
      AddRobotOptions(sub, &o->scene);
      sub.add_option("--config", o->config, "Mission parameters (as vsrrt run --config): the perception section")
          ->check(CLI::ExistingFile);
      sub.add_option("--master-timeout", o->master_timeout, "Wait this long [s] for the ROS master (default 10)")
          ->check(CLI::PositiveNumber);
      sub.allow_extras();
      sub.footer(
          "Subscribes ~cloud_topic (/camera/depth_registered/points, organized, its pose on tf) and\n"
          "~joint_states_topic (/robot/joint_states, for the self-filter); publishes the obstacles of every\n"
          "cloud on ~obstacles_topic (/vsrrt/perception/obstacles), stamped like the cloud, frame ~world_frame.\n"
          "Example: vsrrt ros-perception & rosbag play recorded.bag");
      CLI::App* app = &sub;
      return [o, app] { return RunRosPerception(*o, app->remaining()); };
    },
});

}  // namespace
}  // namespace vsrrt::app
