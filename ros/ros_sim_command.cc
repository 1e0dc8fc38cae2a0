// vsrrt ros-sim: the MuJoCo Baxter served as a ROS 1 robot on the Baxter SDK's topics (ros/sim_server.h).
#include <memory>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/mission_run.h"
#include "apps/vsrrt/scene_options.h"
#include "ros/ros_nodes.h"
#include "vsrrt/pipeline/mission.h"

namespace vsrrt::app {
namespace {

struct RosSimOptions {
  SceneOptions scene;
  std::string config;         // mission parameters: how the reference is taken (servo section)
  double master_timeout = 10; // [s]
  bool quiet = false;
};

int RunRosSim(const RosSimOptions& o, const std::vector<std::string>& ros_args) {
  // Everything checked before ROS starts.
  const RobotConfig robot = ResolveRobotConfig(o.scene);
  const MissionParams params = RobotMissionParams(robot, o.config);
  ros1::ServeSimulator(ResolveScene(o.scene, robot), params.servo, {ros_args, o.master_timeout}, o.quiet);
  return kExitOk;
}

const int kRosSimRegistered = RegisterCommand({
    "ros-sim",
    "The simulated Baxter served as a ROS 1 robot on the Baxter SDK's topics (until Ctrl-C)",
    60,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<RosSimOptions>();
      AddSceneOptions(sub, &o->scene, /*out_required=*/false);
      sub.remove_option(sub.get_option("--out"));  // it writes nothing
      sub.add_option("--config", o->config,
                     "Mission parameters (as vsrrt run --config): the servo section says how the reference is taken")
          ->check(CLI::ExistingFile);
      sub.add_option("--master-timeout", o->master_timeout, "Wait this long [s] for the ROS master (default 10)")
          ->check(CLI::PositiveNumber);
      sub.add_flag("--quiet", o->quiet, "No messages on stderr");
      sub.allow_extras();
      sub.footer(
          "Serves the TRUE robot (the model plus the scene's kinematic error) at the Baxter SDK's rates:\n"
          "  /robot/joint_states (100 Hz), /robot/limb/{left,right}/joint_command (JointCommand, POSITION_MODE;\n"
          "  a command with unknown names, a wrong length, NaN or a value outside the limits is rejected with a\n"
          "  ROS error), /cameras/left_hand_camera/{image,camera_info} (30 Hz), the pedestal RGB-D camera as\n"
          "  openni: /camera/depth_registered/points (organized 640x480), /camera/rgb/{image_raw,camera_info}\n"
          "  (30 Hz), its calibrated pose on /tf_static, /clock (simulated time; /use_sim_time is set), the\n"
          "  servo's reference on /vsrrt/reference (latched), ground truth under /vsrrt_sim/ground_truth/.\n"
          "Cameras render only while subscribed. ROS arguments after the options: name:=value remappings,\n"
          "_param:=value (e.g. _real_time_factor:=2, _hand_camera_rate:=15); see docs/ROS.md.\n"
          "Example: roscore & vsrrt ros-sim --seed 3 & vsrrt ros-mission --seed 3 --out out/ros3");
      CLI::App* app = &sub;
      return [o, app] { return RunRosSim(*o, app->remaining()); };
    },
});

}  // namespace
}  // namespace vsrrt::app
