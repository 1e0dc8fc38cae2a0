#pragma once
// The MuJoCo simulation served as a ROS 1 robot (`vsrrt ros-sim`): the TRUE robot (with its kinematic
// error) on the Baxter SDK's topics, the pedestal RGB-D camera as openni publishes it, /clock with the
// simulated time, tf, and the ground truth on its own namespace for scoring only. One thread steps the
// physics, applies the joint commands between steps and publishes each sensor at its rate in simulated
// time, pacing the simulation to `real_time_factor` x the wall clock (slower when rendering cannot keep
// up). Cameras are rendered only while somebody subscribes.
//
// Before it serves, it takes the servo's reference as the in-process mission's calibration does (the
// true robot placed at the goal, then back) and publishes it latched: the operator's part in simulation.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ros/node_handle.h>

#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt::ros1 {

/// Topics, frames and rates of the served robot; ROS private parameters of the node (docs/ROS.md).
struct SimServerOptions {
  std::string joint_states = "/robot/joint_states";  ///< sensor_msgs/JointState of every movable joint.
  /// The limbs: limb L takes baxter_core_msgs/JointCommand on /robot/limb/L/joint_command for the joints
  /// named "L_*" (a limb without such joints is left out; with none at all, one limb "arm" has them all).
  std::vector<std::string> limbs = {"left", "right"};
  std::string hand_camera = "/cameras/left_hand_camera";  ///< image, camera_info (the wrist camera).
  std::string cloud = "/camera/depth_registered/points";  ///< The pedestal camera's organized cloud.
  std::string rgb_camera = "/camera/rgb";                 ///< image_raw, camera_info (the pedestal's colour).
  std::string depth_camera_info = "/camera/depth_registered/camera_info";
  std::string reference = "/vsrrt/reference";             ///< vsrrt_msgs/ServoReference, latched.
  std::string truth_ns = "/vsrrt_sim/ground_truth";       ///< Ground truth, for scoring only.
  std::string overview = "/vsrrt_sim/overview/image";     ///< A picture of the scene.
  std::string world_frame = "base";                       ///< The robot's root link.
  std::string pedestal_frame = "camera_rgb_optical_frame";  ///< The pedestal camera's optical frame (tf).
  double joint_state_rate = 100;   ///< [Hz] (a real Baxter's); the truth pose and contacts too.
  double hand_camera_rate = 30;    ///< [Hz]
  double pedestal_rate = 30;       ///< [Hz] (openni's)
  double overview_rate = 0.5;      ///< [Hz]
  /// [Hz of simulated time] /clock, as `rosbag play --clock` publishes it (its --hz, 100 by default):
  /// every physics step would be 500 Hz, a message per step to every node, which at a high
  /// real_time_factor costs the nodes more than the physics.
  double clock_rate = 100;
  double real_time_factor = 1;     ///< Simulated seconds per wall second at most; @pre > 0.

  /// The defaults overridden by the node's private parameters (`limbs` a list of strings).
  /// @throws vsrrt::Error naming the parameter on a bad value.
  static SimServerOptions FromParams(const ros::NodeHandle& private_node);
  /// @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Every field.
  nlohmann::json ToJson() const;
};

/// Serves `sim` until ROS shuts down (SIGINT, rosnode kill). `reference_params` say how the reference
/// is taken (the mission parameters' servo section: the robot mask). Not copyable.
class SimServer {
 public:
  /// Takes the reference (TakeServoReference of SimulatedRobot), advertises everything and publishes the
  /// latched topics (ServeSimulator sets /use_sim_time first).
  /// @throws vsrrt::Error when the goal is out of reach or the options are invalid.
  SimServer(Simulator& sim, const ServoSimulationParams& reference_params, const SimServerOptions& options);
  ~SimServer();
  SimServer(const SimServer&) = delete;
  SimServer& operator=(const SimServer&) = delete;

  /// Steps, commands and publishes until ros::ok() is false.
  void Run();

  /// Joint commands applied and rejected so far.
  int commands_applied() const;
  int commands_rejected() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt::ros1
