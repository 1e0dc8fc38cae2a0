#include "vsrrt/pipeline/servo_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/faults.h"
#include "vsrrt/pipeline/robot_pixels.h"
#include "vsrrt/pipeline/simulated_robot.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/servo/masked_feature_extractor.h"

namespace vsrrt {
namespace {

constexpr double kLimitTolerance = 1e-6;  // [rad] measured joints may overshoot a limit by this much

// The arm entries of a full q replaced by the chain's.
VectorX WithArm(const KinematicChain& chain, VectorX q_full, const VectorX& q_arm) {
  for (int i = 0; i < chain.num_joints(); ++i) q_full[chain.movable_indices()[i]] = q_arm[i];
  return q_full;
}

double LimitDistance(const KinematicChain& chain, const VectorX& q) {
  double d = INFINITY;
  for (int i = 0; i < q.size(); ++i) d = std::min({d, q[i] - chain.lower()[i], chain.upper()[i] - q[i]});
  return d;
}

// Keeps at most `cap` frames spread over the run: every stride-th image, the stride doubling when full.
class FrameKeeper {
 public:
  explicit FrameKeeper(int cap) : cap_(cap) {}
  void Offer(int iteration, const ImageU8& image, const ServoStep& step) {
    last_ = MakeFrame(iteration, image, step);
    if ((iteration - 1) % stride_ != 0) return;
    frames_.push_back(last_);
    if (int(frames_.size()) > cap_ - 1) {  // leave room for the last frame
      std::vector<ServoFrame> thinned;
      for (std::size_t i = 0; i < frames_.size(); i += 2) thinned.push_back(std::move(frames_[i]));
      frames_ = std::move(thinned);
      stride_ *= 2;
    }
  }
  std::vector<ServoFrame> Take() {
    if (last_.iteration > 0 && (frames_.empty() || frames_.back().iteration != last_.iteration))
      frames_.push_back(std::move(last_));
    return std::move(frames_);
  }

 private:
  static ServoFrame MakeFrame(int iteration, const ImageU8& image, const ServoStep& step) {
    ServoFrame f;
    f.iteration = iteration;
    f.image = image;
    f.current_px = step.current_px;
    f.desired_px = step.desired_px;
    f.inliers = step.inliers;
    f.mean_error_px = step.mean_error_px;
    return f;
  }
  int cap_;
  int stride_ = 1;
  std::vector<ServoFrame> frames_;
  ServoFrame last_;
};

const std::set<std::string>& KnownFields() {
  static const std::set<std::string> kFields = {"servo", "mask_robot", "robot_mask_margin_px", "robot_mask_stride",
                                                "start_settle_time", "final_settle_time", "max_frames_kept"};
  return kFields;
}

}  // namespace

void ServoSimulationParams::Validate() const {
  servo.Validate();
  if (robot_mask_margin_px < 0) Throw("robot_mask_margin_px = {} must be >= 0", robot_mask_margin_px);
  if (robot_mask_stride < 1) Throw("robot_mask_stride = {} must be >= 1", robot_mask_stride);
  if (!std::isfinite(start_settle_time) || start_settle_time <= 0)
    Throw("start_settle_time = {} s must be > 0", start_settle_time);
  if (!std::isfinite(final_settle_time) || final_settle_time < 0)
    Throw("final_settle_time = {} s must be >= 0", final_settle_time);
  if (max_frames_kept < 3) Throw("max_frames_kept = {} must be >= 3", max_frames_kept);
}

ServoSimulationParams ServoSimulationParams::FromYaml(const YAML::Node& node, const std::string& context) {
  ServoSimulationParams p;
  if (!node || node.IsNull()) return p;
  CheckFields(node, KnownFields(), context);
  p.servo = ServoParams::FromYaml(node["servo"], context + ": servo");
  p.mask_robot = ReadFieldOr(node, "mask_robot", context, p.mask_robot);
  p.robot_mask_margin_px = ReadFieldOr(node, "robot_mask_margin_px", context, p.robot_mask_margin_px);
  p.robot_mask_stride = ReadFieldOr(node, "robot_mask_stride", context, p.robot_mask_stride);
  p.start_settle_time = ReadFieldOr(node, "start_settle_time", context, p.start_settle_time);
  p.final_settle_time = ReadFieldOr(node, "final_settle_time", context, p.final_settle_time);
  p.max_frames_kept = ReadFieldOr(node, "max_frames_kept", context, p.max_frames_kept);
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

nlohmann::json ServoSimulationParams::ToJson() const {
  return {{"servo", servo.ToJson()},
          {"mask_robot", mask_robot},
          {"robot_mask_margin_px", robot_mask_margin_px},
          {"robot_mask_stride", robot_mask_stride},
          {"start_settle_time", start_settle_time},
          {"final_settle_time", final_settle_time},
          {"max_frames_kept", max_frames_kept}};
}

nlohmann::json ServoSimulationResult::ToJson() const {
  nlohmann::json error_px = nlohmann::json::array(), normalized = nlohmann::json::array(),
                 matches = nlohmann::json::array(), inliers = nlohmann::json::array(),
                 position = nlohmann::json::array(), orientation = nlohmann::json::array(),
                 statuses = nlohmann::json::array(), controller_ms = nlohmann::json::array(),
                 q_measured = nlohmann::json::array(), q_dot = nlohmann::json::array();
  auto vec = [](const VectorX& q) { return std::vector<double>(q.data(), q.data() + q.size()); };
  int limited = 0, scaled = 0;
  for (const ServoIterationRecord& r : history) {
    error_px.push_back(r.mean_error_px);
    normalized.push_back(r.normalized_error);
    matches.push_back(r.matches);
    inliers.push_back(r.inliers);
    position.push_back(r.position_error_mm);
    orientation.push_back(r.orientation_error_deg);
    statuses.push_back(to_string(r.status));
    controller_ms.push_back(r.controller_ms);
    q_measured.push_back(vec(r.q_measured));
    q_dot.push_back(vec(r.q_dot));
    limited += r.joint_limited;
    scaled += r.velocity_scale < 1;
  }
  return {{"status", status_name()},
          {"controller_status", to_string(status)},
          {"refused_step", refused_step},
          {"camera_lost", camera_lost},
          {"converged", converged()},
          {"iterations", iterations},
          {"control_period_s", control_period},
          {"physics_steps_per_period", physics_steps_per_period},
          {"reference_position_error_mm", reference_position_error_mm},
          {"initial_position_error_mm", initial_position_error_mm},
          {"initial_orientation_error_deg", initial_orientation_error_deg},
          {"final_position_error_mm", final_position_error_mm},
          {"final_orientation_error_deg", final_orientation_error_deg},
          {"goal_camera_pose", vsrrt::ToJson(X_goal)},
          {"start_camera_pose", vsrrt::ToJson(X_start)},
          {"final_camera_pose", vsrrt::ToJson(X_final)},
          {"max_step_velocity_ratio", max_step_velocity_ratio},
          {"arm_joints", arm_joints},
          {"q_reference", vec(q_reference)},
          {"q_start", vec(q_start)},
          {"q_final", vec(q_final)},
          {"q_command_start", vec(q_command_start)},
          {"within_joint_limits", within_joint_limits},
          {"min_joint_limit_distance_rad", min_joint_limit_distance},
          {"iterations_joint_limited", limited},
          {"iterations_velocity_scaled", scaled},
          {"robot_contacts", robot_contacts},
          {"contact_summary", contact_summary},
          {"robot_mask_pixels", robot_mask_pixels},
          {"reference_keypoints", reference.features.keypoints.size()},
          {"error_px", error_px},
          {"normalized_error", normalized},
          {"matches", matches},
          {"inliers", inliers},
          {"position_error_mm", position},
          {"orientation_error_deg", orientation},
          {"step_status", statuses},
          {"controller_ms", controller_ms},
          {"q_measured", q_measured},
          {"q_dot", q_dot}};
}

std::optional<VectorX> SolveGoal(const RobotModel& robot, const std::string& base, const std::string& tip,
                                 const Pose& X_target, const VectorX& q_full) {
  const KinematicChain chain(robot, base, tip);
  const IkResult ik = SolveIk(chain, X_target, chain.FromModelPositions(q_full));
  if (!ik.ok()) return std::nullopt;
  return WithArm(chain, q_full, ik.q);
}

std::string ServoSimulationResult::status_name() const {
  if (!refused_step.empty()) return "step_refused";
  if (!camera_lost.empty()) return "camera_lost";
  return to_string(status);
}

int ServoSimulationResult::held_images() const {
  return int(std::count_if(history.begin(), history.end(),
                           [](const ServoIterationRecord& h) { return h.status == ServoStatus::kTooFewMatches && !h.riding; }));
}

GoalSolutions SolveGoalInBothModels(const Simulator& sim) {
  const Scene& scene = sim.scene();
  const std::string& base = scene.robot.arm_chain_base;
  const std::string& tip = scene.robot.arm_chain_tip;
  const auto q_nominal = SolveGoal(sim.nominal_robot(), base, tip, scene.goal_X_WC, sim.JointPositions());
  if (!q_nominal) Throw("the goal {} is out of reach of the nominal model's IK", ToString(scene.goal_X_WC));
  const auto q_true = SolveGoal(sim.true_robot(), base, tip, scene.goal_X_WC, *q_nominal);
  if (!q_true) Throw("the goal {} is out of reach of the true model's IK", ToString(scene.goal_X_WC));
  return {*q_nominal, *q_true};
}

void TakeReferenceAtGoal(Simulator& sim, const VectorX& q_true_goal, const ServoSimulationParams& params,
                         ServoSimulationResult* result) {
  params.Validate();
  const Scene& scene = sim.scene();
  const KinematicChain nominal(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
  result->X_goal = scene.goal_X_WC;
  result->arm_joints = nominal.joint_names();
  sim.SetJointPositions(q_true_goal);
  sim.Step(10);
  result->X_reference = sim.TrueEndEffectorPose();
  result->q_reference = nominal.FromModelPositions(sim.JointPositions());
  ImageU8 mask;
  result->robot_mask_pixels = 0;
  if (params.mask_robot) {
    mask = MaskExcluding(RobotPixels(sim, SimCamera::kWrist, params.robot_mask_stride), params.robot_mask_margin_px);
    for (std::uint8_t v : mask.data) result->robot_mask_pixels += v == 0;
  }
  result->reference = MakeServoReference(sim.RenderRgb(SimCamera::kWrist), sim.Intrinsics(SimCamera::kWrist),
                                         params.servo.features, std::move(mask),
                                         sim.RenderDepth(SimCamera::kWrist, /*with_noise=*/false));
  result->reference_position_error_mm = 1e3 * PositionError(result->X_reference, scene.goal_X_WC);
}

void ServoClosedLoop(RobotInterface& robot, const ServoSimulationParams& params, ServoSimulationResult* result_ptr,
                     const ServoStepGuard& guard, const ServoProgress& progress, const ServoFeedforward& feedforward) {
  params.Validate();
  ServoSimulationResult& result = *result_ptr;
  if (result.reference.image.empty()) Throw("servo: the closed loop needs a reference (TakeReferenceAtGoal)");
  const ArmTask& task = robot.task();
  const KinematicChain nominal(robot.nominal_robot(), task.base_link, task.camera_link);
  // Errors of a true camera pose against the goal; NaN when the truth is unknown.
  const auto position_mm = [&](const std::optional<Pose>& X) {
    return X ? 1e3 * PositionError(*X, task.goal_X_WC) : NAN;
  };
  const auto orientation_deg = [&](const std::optional<Pose>& X) {
    return X ? kRadToDeg * OrientationError(*X, task.goal_X_WC) : NAN;
  };
  result.X_goal = task.goal_X_WC;
  result.arm_joints = nominal.joint_names();
  const std::optional<Pose> X_start = robot.TrueCameraPose();
  result.X_start = X_start.value_or(Pose::Identity());
  result.q_start = nominal.FromModelPositions(robot.JointPositions());
  result.initial_position_error_mm = position_mm(X_start);
  result.initial_orientation_error_deg = orientation_deg(X_start);

  // The controller runs at the period of the robot's images (whole physics steps in simulation).
  ServoParams servo = params.servo;
  const WristStream stream = robot.StartWristImages(servo.control_period);
  result.physics_steps_per_period = stream.physics_steps;
  servo.control_period = stream.period;
  result.control_period = servo.control_period;
  IbvsController controller(result.reference, nominal, servo);
  result.q_command_start = nominal.FromModelPositions(robot.CommandedJointPositions());
  controller.Reset(result.q_command_start);
  VectorX q_feedforward = result.q_command_start;  // the trajectory's point of the last command

  // Closed loop: one command per image.
  robot.ResetContacts();
  const double t0 = robot.time();
  FrameKeeper keeper(params.max_frames_kept);
  result.within_joint_limits = true;
  result.refused_step.clear();
  result.camera_lost.clear();
  result.history.clear();
  result.max_step_velocity_ratio = 0;
  result.min_joint_limit_distance = LimitDistance(nominal, result.q_start);
  for (;;) {
    const std::optional<WristImage> frame = robot.NextWristImage();
    if (!frame) {
      result.camera_lost = fmt::format("no wrist image within the camera's timeout after {} images",
                                       controller.iterations());
      break;
    }
    const VectorX q = nominal.FromModelPositions(frame->q);
    // Riding a trajectory: the target is the nominal camera where the arm is along the trajectory (the
    // measured joints without the servo's correction: the tracking lag is not an error to correct).
    const double t_image = frame->time - t0;
    const bool riding = feedforward.q && t_image < feedforward.duration;
    if (riding) {
      const VectorX correction = controller.q_command() - q_feedforward;
      controller.SetMovingTarget(nominal.ForwardKinematics(q - correction).inverse() * task.goal_X_WC);
    } else {
      controller.ClearMovingTarget();
    }
    const auto clock = std::chrono::steady_clock::now();
    ServoStep step = controller.Step(frame->image, q);
    if (riding && !step.finished) {
      const VectorX q_next = feedforward.q(std::min(t_image + servo.control_period, feedforward.duration));
      controller.AdvanceCommand(q_next - q_feedforward);
      q_feedforward = q_next;
      step.q_command = controller.q_command();
    }
    const double ms = MsSince(clock);

    ServoIterationRecord r;
    r.iteration = step.iteration;
    r.time = frame->time - t0;
    r.status = step.status;
    r.live_keypoints = step.live_keypoints;
    r.matches = step.matches;
    r.inliers = step.inliers;
    r.mean_error_px = step.mean_error_px;
    r.normalized_error = step.normalized_error;
    r.max_error_px = step.max_error_px;
    r.position_error_mm = position_mm(frame->X_true);
    r.orientation_error_deg = orientation_deg(frame->X_true);
    r.camera_twist = step.camera_twist;
    r.velocity_scale = step.motion.velocity_scale;
    r.joint_limited = step.motion.joint_limited;
    r.controller_ms = ms;
    r.q_measured = q;
    r.q_dot = step.motion.q_dot;
    r.riding = riding;
    result.history.push_back(r);
    if (progress) progress(r);
    keeper.Offer(step.iteration, frame->image, step);
    result.min_joint_limit_distance = std::min(result.min_joint_limit_distance, LimitDistance(nominal, q));
    if (!nominal.WithinLimits(q, kLimitTolerance) || !nominal.WithinLimits(step.q_command)) result.within_joint_limits = false;
    if (step.finished) break;

    // The step is checked before it is taken; a refused one ends the run with the arm holding still.
    const VectorX q_from = robot.CommandedJointPositions();
    const VectorX q_to = WithArm(nominal, q_from, step.q_command);
    result.max_step_velocity_ratio =
        std::max(result.max_step_velocity_ratio, StepVelocityRatio(step.q_command - nominal.FromModelPositions(q_from),
                                                                   nominal.velocity(), servo.control_period));
    if (guard) {
      result.refused_step = guard(q_from, q_to);
      if (!result.refused_step.empty()) break;
    }
    robot.CommandJointPositions(q_to);
  }
  result.status = controller.status();
  result.iterations = controller.iterations();
  result.frames = keeper.Take();

  // Score at rest.
  if (params.final_settle_time > 0) robot.SettleAt(robot.CommandedJointPositions(), params.final_settle_time);
  const std::optional<Pose> X_final = robot.TrueCameraPose();
  result.X_final = X_final.value_or(Pose::Identity());
  result.q_final = nominal.FromModelPositions(robot.JointPositions());
  if (!nominal.WithinLimits(result.q_final, kLimitTolerance)) result.within_joint_limits = false;
  result.final_position_error_mm = position_mm(X_final);
  result.final_orientation_error_deg = orientation_deg(X_final);
  const std::optional<ContactTally> contacts = robot.Contacts();
  result.robot_contacts = contacts ? contacts->records : 0;
  result.contact_summary = contacts ? contacts->summary : "";
}

void ServoClosedLoop(Simulator& sim, const ServoSimulationParams& params, ServoSimulationResult* result,
                     const ServoStepGuard& guard, const ServoProgress& progress) {
  SimulatedRobot robot(sim);
  ServoClosedLoop(robot, params, result, guard, progress, {});
}

ServoSimulationResult RunServoInSimulation(Simulator& sim, const ServoSimulationParams& params) {
  params.Validate();
  const GoalSolutions goal = WithErrorContext("servo", [&] { return SolveGoalInBothModels(sim); });
  ServoSimulationResult result;
  TakeReferenceAtGoal(sim, goal.q_true, params, &result);
  // Open loop: the nominal solution on the true robot (placed there: no path planning in this run).
  sim.SetJointPositions(goal.q_nominal);
  sim.SettleAt(goal.q_nominal, params.start_settle_time);
  ServoClosedLoop(sim, params, &result);
  return result;
}

}  // namespace vsrrt
