#pragma once
// A visual-servo run on the simulated Baxter, scored against ground truth:
//   calibration: the TRUE robot at the goal (IK of the true model) takes the reference wrist image;
//   open loop:   the NOMINAL model's IK of the goal, run on the true robot, lands off target;
//   closed loop: render the wrist image -> IbvsController (nominal model) -> command the joints ->
//                step the physics for one control period -> repeat, until the controller stops;
//   scoring:     the true hand-camera pose against the goal, before and after.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/servo/ibvs_controller.h"
#include "vsrrt/servo/servo_params.h"
#include "vsrrt/pipeline/robot_interface.h"
#include "vsrrt/servo/servo_reference.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// Parameters of a servo run in simulation; plain data with documented defaults.
struct ServoSimulationParams {
  ServoParams servo;  ///< The controller's (its control_period is rounded to whole physics steps).
  bool mask_robot = true;     ///< Hide the robot's own body (the gripper fingers) from the detector.
  int robot_mask_margin_px = 12;  ///< Grow the hidden region by this [px] (descriptors reach past it); @pre >= 0.
  int robot_mask_stride = 2;  ///< One ray per stride x stride pixels when finding the robot's pixels; @pre >= 1.
  double start_settle_time = 3.0;  ///< Budget [s] for the arm to come to rest at the open-loop landing; @pre > 0.
  double final_settle_time = 1.0;  ///< After the run the arm rests this long [s] before it is scored; @pre >= 0.
  int max_frames_kept = 16;   ///< Live images kept for figures (evenly spread; first and last always); @pre >= 3.

  /// @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads `servo: {...}` (ServoParams::FromYaml) and the fields above by name.
  /// @throws vsrrt::Error naming `context` and the field on a bad value or an unknown field.
  static ServoSimulationParams FromYaml(const YAML::Node& node, const std::string& context);
  /// All fields, for run records.
  nlohmann::json ToJson() const;
};

/// One image of the closed loop.
struct ServoIterationRecord {
  int iteration = 0;      ///< 1-based.
  double time = 0;        ///< Simulated time since the loop started [s].
  ServoStatus status = ServoStatus::kRunning;
  int live_keypoints = 0;
  int matches = 0;        ///< Kept by the matcher.
  int inliers = 0;        ///< Used by the law.
  double mean_error_px = 0;     ///< Mean image error of the inliers [px].
  double normalized_error = 0;  ///< The paper's: sum of squared errors / inliers [px^2].
  double max_error_px = 0;      ///< [px]
  double position_error_mm = 0;     ///< True hand camera vs goal when the image was taken [mm].
  double orientation_error_deg = 0; ///< [deg]
  Vector6 camera_twist = Vector6::Zero();  ///< v_c commanded [m/s; rad/s], camera frame.
  double velocity_scale = 1;    ///< Joint-velocity-limit scaling applied.
  bool joint_limited = false;   ///< A joint limit clipped the command.
  double controller_ms = 0;     ///< Wall-clock time of IbvsController::Step [ms] (not deterministic).
  VectorX q_measured;           ///< Arm joints [rad] (chain order) the image was taken at: the controller's input.
  VectorX q_dot;                ///< Its joint velocities [rad/s] (chain order; zero when it held still; riding: the
                                ///< servo's correction only, the trajectory's motion not included).
  bool riding = false;          ///< Taken while riding a trajectory (ServoFeedforward): the target still moved.
};

/// A live image kept for figures, with its matches.
struct ServoFrame {
  int iteration = 0;
  ImageU8 image;
  std::vector<Eigen::Vector2f> current_px, desired_px;  ///< Matches [px], inliers first.
  int inliers = 0;
  double mean_error_px = 0;
};

/// Everything a run did, with ground truth.
struct ServoSimulationResult {
  ServoStatus status = ServoStatus::kRunning;  ///< The controller's final status.
  int iterations = 0;                          ///< Images processed.
  double control_period = 0;                   ///< Effective dt [s] (whole physics steps).
  int physics_steps_per_period = 0;
  Pose X_goal = Pose::Identity();       ///< scene.goal_X_WC: the wrist camera goal in world.
  Pose X_reference = Pose::Identity();  ///< True camera pose when the reference was taken.
  Pose X_start = Pose::Identity();      ///< True camera pose at the open-loop landing.
  Pose X_final = Pose::Identity();      ///< True camera pose after the run and final_settle_time.
  double reference_position_error_mm = 0;  ///< X_reference vs goal [mm] (the calibration's own error).
  double initial_position_error_mm = 0;    ///< X_start vs goal [mm].
  double initial_orientation_error_deg = 0;
  double final_position_error_mm = 0;      ///< X_final vs goal [mm].
  double final_orientation_error_deg = 0;
  VectorX q_reference, q_start, q_final;  ///< Arm joints [rad] (chain order): calibration, landing, end.
  VectorX q_command_start;                ///< The arm's command [rad] (chain order) the controller started from.
  std::vector<std::string> arm_joints;    ///< Their names.
  bool within_joint_limits = true;        ///< Every command and every measured q inside the limits (1e-6 rad).
  double min_joint_limit_distance = 0;    ///< Smallest distance of a measured arm joint to a limit [rad].
  int robot_contacts = 0;                 ///< Robot-environment contact records during the closed loop.
  std::string contact_summary;            ///< CollisionMonitor::Summary() of the closed loop.
  int robot_mask_pixels = 0;              ///< Pixels hidden from the detector.
  /// Why a commanded step was refused by the step guard (see ServoClosedLoop); empty when none was.
  /// The run stops there, the arm holding its last accepted command.
  std::string refused_step;
  /// Why the wrist camera was lost (no fresh image in time, see RobotInterface::NextWristImage); empty
  /// when it was not. The run stops there, the arm holding its last command.
  std::string camera_lost;
  /// The largest commanded arm joint step over velocity limit x control period (StepVelocityRatio):
  /// above 1 the command jumped.
  double max_step_velocity_ratio = 0;
  std::vector<ServoIterationRecord> history;  ///< One per image.
  std::vector<ServoFrame> frames;             ///< Kept live images, by iteration (first and last included).
  ServoReference reference;                   ///< The reference (image, mask, depth, features).
  /// Converged, nothing refused, the camera never lost.
  bool converged() const { return status == ServoStatus::kConverged && refused_step.empty() && camera_lost.empty(); }
  /// to_string(status), "step_refused" when the step guard refused a step, "camera_lost" when the
  /// camera stopped.
  std::string status_name() const;
  /// Images in the history with too few matches: the arm held still (an occlusion, or the target lost); not
  /// those of a ride, where the arm followed the trajectory.
  int held_images() const;
  /// {status, iterations, the errors, per-iteration arrays error_px / normalized_error / matches / inliers /
  /// position_error_mm / orientation_error_deg / q_measured / q_dot, joints, contacts, ...} (no images).
  nlohmann::json ToJson() const;
};

/// Joint positions (the model's full q, others from `q_full`) putting the chain tip of `robot` at
/// X_target, IK seeded from `q_full`'s arm joints; nullopt when IK fails.
std::optional<VectorX> SolveGoal(const RobotModel& robot, const std::string& base, const std::string& tip,
                                 const Pose& X_target, const VectorX& q_full);

/// The goal scene.goal_X_WC solved in both models: the nominal solution seeded from the simulator's
/// current joints, the true one seeded from it (same branch). Full model joint vectors [rad].
struct GoalSolutions {
  VectorX q_nominal;  ///< What the controller's model believes reaches the goal.
  VectorX q_true;     ///< What really does (calibration only: a real robot does not know it).
};

/// @throws vsrrt::Error naming the goal and the model when either IK fails.
GoalSolutions SolveGoalInBothModels(const Simulator& sim);

/// Calibration: puts the TRUE robot at `q_true_goal` (teleported, a few physics steps), takes the
/// reference wrist image (with the robot mask and the depth) and fills result->reference, X_reference,
/// q_reference, robot_mask_pixels, reference_position_error_mm, X_goal and arm_joints.
/// @throws vsrrt::Error on invalid parameters.
void TakeReferenceAtGoal(Simulator& sim, const VectorX& q_true_goal, const ServoSimulationParams& params,
                         ServoSimulationResult* result);

/// Decides whether the arm may move from the commanded configuration `q_from` to `q_to` (full model
/// joint vectors [rad]): an empty string allows the step, otherwise the reason it is refused.
using ServoStepGuard = std::function<std::string(const VectorX& q_from, const VectorX& q_to)>;

/// Called after each image with its record (progress displays); may be empty.
using ServoProgress = std::function<void(const ServoIterationRecord&)>;

/// A trajectory the servo rides on (servoing during execution): the nominal joint positions to command
/// (chain order) at time t [s] since the loop's start, for t in [0, duration]; after `duration` the servo
/// goes on alone. Empty `q`: none.
struct ServoFeedforward {
  std::function<VectorX(double)> q;
  double duration = 0;
};

/// The closed loop from wherever the arm is now (result->reference must be set, see TakeReferenceAtGoal):
/// scores the start (X_start, q_start, initial errors; NaN without ground truth), resets the contact
/// count, then wrist image -> IbvsController -> command, one command per image, until the controller
/// stops, `guard` (when set) refuses a step (result->refused_step) or the camera is lost
/// (result->camera_lost; in both the arm holds), then rests final_settle_time and scores the end.
/// With a `feedforward`, each command is the trajectory's next point plus the servo's integrated correction,
/// the servo steering the camera towards the nominal camera of the trajectory at that time (a moving target,
/// IbvsController::SetMovingTarget) until the trajectory ends.
/// @throws vsrrt::Error on invalid parameters or a result without a reference.
void ServoClosedLoop(RobotInterface& robot, const ServoSimulationParams& params, ServoSimulationResult* result,
                     const ServoStepGuard& guard = {}, const ServoProgress& progress = {},
                     const ServoFeedforward& feedforward = {});

/// ServoClosedLoop on the simulator (SimulatedRobot): images rendered, the physics stepped by one
/// control period (whole physics steps) after each command.
void ServoClosedLoop(Simulator& sim, const ServoSimulationParams& params, ServoSimulationResult* result,
                     const ServoStepGuard& guard = {}, const ServoProgress& progress = {});

/// Runs calibration, open loop (the nominal goal solution teleported and settled: no path planning) and
/// closed loop on `sim` (its state is changed), see the file comment.
/// @throws vsrrt::Error on invalid parameters or when the goal is out of reach of either model's IK.
ServoSimulationResult RunServoInSimulation(Simulator& sim, const ServoSimulationParams& params);

}  // namespace vsrrt
