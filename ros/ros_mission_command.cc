// vsrrt ros-mission: the whole mission against a robot's ROS 1 topics, simulated or real (ros/mission_node.h).
#include <memory>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/mission_run.h"
#include "ros/ros_nodes.h"
#include "vsrrt/robot/robot_description.h"

namespace vsrrt::app {
namespace {

struct RosMissionOptions {
  MissionRunOptions run;
  bool real_robot = false;
  double master_timeout = 10;  // [s]
};

int RunRosMission(const RosMissionOptions& o, const std::vector<std::string>& ros_args) {
  const MissionInputs in = PrepareMissionInputs(o.run, "ros-mission");
  const auto nominal = std::make_shared<const RobotModel>(LoadRobotModel(in.scene.robot.Source()));
  const ArmTask task{in.scene.robot.arm_chain_base, in.scene.robot.arm_chain_tip, in.scene.goal_X_WC};
  if (!o.run.quiet)
    fmt::print(stderr, "vsrrt ros-mission: robot {}, {}, planner {}, detector {} at ratio {}\n", in.robot.name,
               o.real_robot ? "a real robot (goal from a topic, no ground truth)"
                            : "the simulator's topics (goal from scene '" + in.scene.name + "')",
               in.params.planner.planner, in.params.servo.servo.features.detector, in.params.servo.servo.matching.ratio);
  const ros1::RosMissionRun run =
      ros1::RunMissionNode(nominal, task, MissionRobot{in.description.srdf, in.robot.planning_group}, in.params,
                           o.real_robot, {ros_args, o.master_timeout}, MakeProgressDisplay(!o.run.quiet));
  if (!o.run.quiet && !run.result.failed_stage && !run.result.success)
    fmt::print(stderr, "vsrrt ros-mission: {}\n", run.result.status);
  nlohmann::json extra;
  extra["ros"] = run.ros;
  return WriteMissionOutputs(run.result, in, o.run, extra);
}

const int kRosMissionRegistered = RegisterCommand({
    "ros-mission",
    "The whole mission against a robot's ROS 1 topics (vsrrt ros-sim or a real Baxter)",
    61,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<RosMissionOptions>();
      AddMissionRunOptions(sub, &o->run, /*out_required=*/true);
      sub.add_flag("--real-robot", o->real_robot,
                   "A real robot: the goal from the PoseStamped on ~goal_topic (/vsrrt/goal), no ground truth "
                   "(the truth fields of run.json are null)");
      sub.add_option("--master-timeout", o->master_timeout, "Wait this long [s] for the ROS master (default 10)")
          ->check(CLI::PositiveNumber);
      sub.allow_extras();
      sub.footer(
          "Waits for the topics (~topic_timeout, 10 s: then the status is waiting_for_topics), then runs\n"
          "vsrrt run's mission over them: perception on the PointCloud2 (/camera/depth_registered/points, its\n"
          "pose on tf), obstacles and the planned path as MarkerArray (/vsrrt/mission/markers), the trajectory\n"
          "streamed as baxter_core_msgs/JointCommand at 100 Hz (/robot/limb/left/joint_command), the servo on\n"
          "/cameras/left_hand_camera/image (one command per image, in the order they came; images older than\n"
          "~max_image_age are not used; none for ~camera_timeout: camera_lost), the status on /vsrrt/mission/status.\n"
          "Writes run.json and report.html into --out as vsrrt run does (plus run.json's \"ros\" record).\n"
          "The goal: the scene's (--scene/--seed, against vsrrt ros-sim) or, with --real-robot, a PoseStamped.\n"
          "ROS arguments after the options: name:=value remappings and _param:=value (docs/ROS.md).\n"
          "Exit 0 on success, 1 when a stage failed or a topic stayed silent, 2 on bad input.\n"
          "Example: vsrrt ros-mission --seed 3 --out out/ros3 _camera_timeout:=0.5");
      CLI::App* app = &sub;
      return [o, app] { return RunRosMission(*o, app->remaining()); };
    },
});

}  // namespace
}  // namespace vsrrt::app
