#pragma once
// The mission's robot over ROS 1 topics (vsrrt::RobotInterface): a real Baxter through the Baxter SDK's
// topics, or `vsrrt ros-sim` serving the simulator on the same ones. Joint states come from
// /robot/joint_states, commands go out as baxter_core_msgs/JointCommand in position mode, the pedestal
// RGB-D camera is an organized PointCloud2 with its pose on tf2, the wrist camera an Image stream, the
// servo's reference a latched vsrrt_msgs/ServoReference (or a folder). With `ground_truth` the
// simulator's truth topics are read for scoring; without (a real robot) the truth is unknown.
// Times: the robot's (ROS time, /clock under use_sim_time) for stamps and periods, the wall clock for
// every timeout, so that a silent topic or a stopped clock ends in an error, never a hang.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <ros/node_handle.h>

#include "vsrrt/pipeline/robot_interface.h"

namespace vsrrt::ros1 {

/// Topic names (the Baxter SDK's and openni's by default) and timing; ROS private parameters of the
/// mission node, see docs/ROS.md.
struct TopicRobotOptions {
  std::string joint_states = "/robot/joint_states";                 ///< sensor_msgs/JointState, all joints.
  std::string joint_command = "/robot/limb/left/joint_command";     ///< baxter_core_msgs/JointCommand of the arm.
  std::string hand_camera_image = "/cameras/left_hand_camera/image";         ///< sensor_msgs/Image.
  std::string hand_camera_info = "/cameras/left_hand_camera/camera_info";    ///< sensor_msgs/CameraInfo.
  std::string cloud = "/camera/depth_registered/points";            ///< sensor_msgs/PointCloud2, organized.
  std::string cloud_camera_info = "/camera/rgb/camera_info";        ///< The registered camera's info.
  std::string world_frame = "base";                                  ///< The planning frame (tf).
  std::string reference = "/vsrrt/reference";                        ///< vsrrt_msgs/ServoReference, latched.
  std::string reference_dir;   ///< A folder SaveServoReference wrote; when set it replaces the topic.
  std::string goal = "/vsrrt/goal";                                  ///< geometry_msgs/PoseStamped (goal_from_topic).
  std::string truth_ns = "/vsrrt_sim/ground_truth";                  ///< The simulator's truth topics.
  std::string overview = "/vsrrt_sim/overview/image";                ///< A picture of the scene (ground_truth only).
  bool ground_truth = true;      ///< Read the simulator's truth (scoring); false on a real robot.
  bool goal_from_topic = false;  ///< The goal from `goal` instead of the scene (a real robot).
  double command_rate_hz = 100;  ///< Trajectory streaming and settling rate [Hz]; @pre > 0.
  double max_image_age = 0.1;    ///< A wrist image older than this [s, robot time] is not used; @pre > 0.
  double camera_timeout = 1.0;   ///< No fresh wrist image for this long [s, wall] = camera lost; @pre > 0.
  double topic_timeout = 10.0;   ///< Waiting for a topic at most this long [s, wall]; @pre > 0.
  double settle_position_tolerance = 1e-4;  ///< At rest: |q - q_cmd| below this [rad] ...
  double settle_velocity_tolerance = 1e-3;  ///< ... and |v| below this [rad/s].

  /// The defaults overridden by the node's private parameters of the same names.
  /// @throws vsrrt::Error naming the parameter on a bad value.
  static TopicRobotOptions FromParams(const ros::NodeHandle& private_node);
  /// @throws vsrrt::Error naming the parameter and value.
  void Validate() const;
  /// Every field.
  nlohmann::json ToJson() const;
};

/// A robot behind topics. Callbacks run on the robot's own spinner threads; the RobotInterface methods
/// are called from one thread (the mission's). Construct after ros::init.
class TopicRobot : public RobotInterface {
 public:
  /// `nominal`: the model the controllers use (its movable joints are looked up in the joint states);
  /// `task`: the chain and, unless options.goal_from_topic, the goal.
  /// @throws vsrrt::Error on invalid options.
  TopicRobot(std::shared_ptr<const RobotModel> nominal, ArmTask task, const TopicRobotOptions& options);
  ~TopicRobot() override;
  TopicRobot(const TopicRobot&) = delete;
  TopicRobot& operator=(const TopicRobot&) = delete;

  /// Waits for a message on every topic the mission needs (joint states with every joint of the model,
  /// both cameras and their infos, the cloud's pose on tf, the reference, the goal when from a topic,
  /// the truth topics with ground truth, /clock under use_sim_time), each for at most topic_timeout.
  /// Returns "" when all came, else what is missing ("no message on /cameras/... within 10 s").
  std::string WaitForTopics();

  /// Counts for the run record: messages received and used, stale and skipped images, commands sent,
  /// the servo's image rate [Hz, wall] and the option values.
  nlohmann::json StatsJson() const;

  const RobotModel& nominal_robot() const override;
  const ArmTask& task() const override;
  double time() override;
  VectorX JointPositions() override;
  VectorX CommandedJointPositions() override;
  /// Publishes one JointCommand (POSITION_MODE) with the chain's joints.
  void CommandJointPositions(const VectorX& q) override;
  double TrackingError() override;
  /// 1 / command_rate_hz whatever is asked: the robot takes commands at its own rate.
  double CommandPeriod(double rate_hz) override;
  /// Until the next tick of the command schedule (robot time). @throws vsrrt::Error when the robot's
  /// clock stops for camera_timeout.
  void WaitCommandPeriod(double period) override;
  /// Republishes q at the command rate until at rest (the tolerances, joint states newer than the
  /// command) or max_time of robot time. Subscribes the wrist camera (the servo comes next).
  bool SettleAt(const VectorX& q, double max_time, double* elapsed = nullptr) override;
  /// The newest cloud taken since the last command (the one from WaitForTopics when the arm has not
  /// moved since) and newer than the one the last capture returned, else the next one (so a retry after
  /// a lost frame, and each frame perception averages, is a new cloud); its pose from tf at its stamp,
  /// q from the joint state at it.
  /// @throws vsrrt::Error when none comes within topic_timeout or its pose is unknown.
  PedestalFrame CapturePedestalFrame() override;
  /// Subscribes the wrist camera; the first image is the first one stamped after this call.
  WristStream StartWristImages(double period) override;
  /// The oldest image not yet used, newer than the last one used and at most max_image_age old (images
  /// are used in the order they came, none twice; a stale one is counted and passed over); nullopt
  /// after camera_timeout without one (camera lost).
  std::optional<WristImage> NextWristImage() override;
  CameraIntrinsics WristIntrinsics() override;
  /// The newest overview picture (ground_truth only), else empty.
  ImageU8 Overview() override;
  /// The reference from the folder or the topic, its features extracted with params; the goal's
  /// nominal IK from the current joints; the truth's reference pose when known.
  /// @throws vsrrt::Error when the reference is missing or invalid or the goal out of the IK's reach.
  void TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                          GoalSolutions* goal) override;
  /// The truth's wrist camera pose stamped at or after now (ground_truth), else nullopt.
  std::optional<Pose> TrueCameraPose() override;
  void ResetContacts() override;
  std::optional<ContactTally> Contacts() override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace vsrrt::ros1
