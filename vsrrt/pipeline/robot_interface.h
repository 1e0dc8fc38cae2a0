#pragma once
// What the mission needs of its robot and sensors, and nothing more: joint state in, joint commands
// out, the pedestal RGB-D camera's frame (cloud or depth, intrinsics, its calibrated pose), the wrist
// camera's images, the servo's reference, and -- where somebody knows it -- the ground truth to score
// against. The MuJoCo simulation implements it in process (SimulatedRobot, simulated_robot.h); the ROS
// layer implements it over topics (ros/topic_robot.h) for a real Baxter or the simulator served as one.
// Perception, planning and servo never see which: they get plain data.
//
// Joint vectors are the nominal model's full q (RobotModel::movable_joints() order) [rad].

#include <optional>
#include <string>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

struct ServoSimulationParams;
struct ServoSimulationResult;
struct GoalSolutions;

/// The arm the mission moves and where it must bring the wrist camera.
struct ArmTask {
  std::string base_link;             ///< The servo's and the goal IK's chain: from this link...
  std::string camera_link;           ///< ...to the wrist camera's optical frame.
  Pose goal_X_WC = Pose::Identity(); ///< The wrist camera's goal in world.
};

/// What the simulator knows of a pedestal frame (scoring only).
struct PedestalTruth {
  Pose X_WC = Pose::Identity();  ///< The camera's true optical frame in world.
  SyntheticScene scene;          ///< Table, objects and the TRUE robot's shapes at the frame's q.
};

/// One view of the pedestal RGB-D camera with what the robot knew when it was taken.
struct PedestalFrame {
  /// The metric depth [m] of a render, when the camera gives a depth image (simulation); empty otherwise
  /// (a depth sensor's cloud: `cloud_C`).
  ImageF depth;
  ImageU8 rgb;                           ///< The colour view (RGB), when there is one.
  /// An organized cloud in the camera's optical frame [m] (NaN = no return), rgb optional; used when
  /// `depth` is empty.
  PointCloud cloud_C;
  CameraIntrinsics intrinsics;           ///< Of the depth (registered) camera.
  Pose X_WC_reported = Pose::Identity(); ///< The calibrated camera pose the robot believes.
  VectorX q;                             ///< Encoder joint positions when it was taken [rad].
  std::optional<PedestalTruth> truth;    ///< Set when the ground truth is known.
  double capture_ms = 0;                 ///< Wall-clock time to get it [ms] (reports only).
};

/// One wrist-camera image with the robot's state when it was taken.
struct WristImage {
  ImageU8 image;                         ///< RGB, the camera's intrinsics' size.
  VectorX q;                             ///< Encoder joint positions at the image [rad].
  std::optional<Pose> X_true;            ///< The TRUE camera pose at the image (ground truth), if known.
  double time = 0;                       ///< Robot time of the image [s].
};

/// The wrist camera's stream as the robot delivers it.
struct WristStream {
  double period = 0;            ///< Time between the images the servo gets [s].
  int physics_steps = 0;        ///< Physics steps per image in simulation (0 elsewhere).
};

/// Robot contacts with the world since ResetContacts (ground truth).
struct ContactTally {
  int records = 0;         ///< Contact records (points summed over physics steps).
  std::string summary;     ///< One line for people.
};

/// A robot, its sensors and (optionally) its ground truth. Not thread-safe. Every method may throw
/// vsrrt::Error when the robot cannot do what is asked (a lost topic, a rejected command); the mission
/// turns that into its stage's status.
class RobotInterface {
 public:
  virtual ~RobotInterface() = default;

  /// The model the controllers use (the nominal kinematics).
  virtual const RobotModel& nominal_robot() const = 0;
  /// The chain the mission moves and the goal.
  virtual const ArmTask& task() const = 0;

  // ---- joint state in, joint commands out ----------------------------------------------------
  /// Robot time [s] (simulated or ROS time).
  virtual double time() = 0;
  /// What the encoders read [rad].
  virtual VectorX JointPositions() = 0;
  /// The last command [rad] (the encoders before any command).
  virtual VectorX CommandedJointPositions() = 0;
  /// Commands joint positions [rad]; joints the robot does not command (other arms) keep theirs.
  virtual void CommandJointPositions(const VectorX& q) = 0;
  /// max_i |q_i - q_cmd_i| over the commanded joints [rad].
  virtual double TrackingError() = 0;
  /// The period [s] at which the robot takes streamed commands, for a stream asked at `requested` [s]
  /// (simulation: whole physics steps; a ROS robot: its command rate).
  virtual double CommandPeriod(double requested) = 0;
  /// Lets one command period `period` (from CommandPeriod) of robot time pass.
  virtual void WaitCommandPeriod(double period) = 0;
  /// Commands q and waits until the arm is at rest there, or `max_time` [s] of robot time passed.
  /// Returns whether it settled and how long it took [s].
  virtual bool SettleAt(const VectorX& q, double max_time, double* elapsed = nullptr) = 0;

  // ---- sensors -------------------------------------------------------------------------------
  /// The pedestal camera's next view. @throws vsrrt::Error when none comes.
  virtual PedestalFrame CapturePedestalFrame() = 0;
  /// Starts (or restarts) the wrist images at `period` [s] (the servo's control period).
  virtual WristStream StartWristImages(double period) = 0;
  /// The stream's next image: the first one after StartWristImages is the current view; then one
  /// `period` later (simulation: the physics advances by it first; a camera: the next image newer than
  /// the last one used and not older than the robot's age limit). nullopt when the camera is lost.
  virtual std::optional<WristImage> NextWristImage() = 0;
  /// The wrist camera's intrinsics.
  virtual CameraIntrinsics WristIntrinsics() = 0;
  /// A picture of the whole scene for reports; empty when there is none.
  virtual ImageU8 Overview() = 0;

  // ---- the servo's reference -----------------------------------------------------------------
  /// The reference wrist view at the goal (servo->reference, X_goal, arm_joints, q_reference and, when
  /// known, X_reference and reference_position_error_mm) and the goal's IK (goal->q_nominal; q_true
  /// when the truth is known). Simulation: the TRUE robot is placed at the goal, takes the image and
  /// goes back. A real robot: the reference its operator taught.
  /// @throws vsrrt::Error when the goal is out of reach or no reference can be had.
  virtual void TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                                  GoalSolutions* goal) = 0;

  // ---- ground truth (scoring only) -----------------------------------------------------------
  /// The TRUE wrist camera pose now; nullopt when unknown (a real robot).
  virtual std::optional<Pose> TrueCameraPose() = 0;
  /// Starts counting robot-world contacts.
  virtual void ResetContacts() = 0;
  /// Contacts since ResetContacts; nullopt when unknown.
  virtual std::optional<ContactTally> Contacts() = 0;
};

}  // namespace vsrrt
