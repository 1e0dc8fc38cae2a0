#include "vsrrt/pipeline/mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/segmentation_drawing.h"
#include "vsrrt/pipeline/frame_average.h"
#include "vsrrt/pipeline/obstacle_depth.h"
#include "vsrrt/pipeline/path_drawing.h"
#include "vsrrt/pipeline/simulated_robot.h"
#include "vsrrt/planning/collision_object.h"
#include "vsrrt/planning/planning_scene.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json OrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// Runs the stages in order, recording each; the first failure ends the mission.
class StageRunner {
 public:
  StageRunner(MissionResult* result, const MissionProgressCallback& progress)
      : result_(result), progress_(progress), t0_(Clock::now()) {}

  // Runs `body` as `stage`: it returns the stage's message on success, or throws StageFailure / Error.
  bool Run(MissionStage stage, const std::function<std::string()>& body) {
    Emit(stage, false, true, "");
    const auto start = Clock::now();
    StageRecord record;
    record.stage = stage;
    try {
      record.message = body();
      record.ok = true;
    } catch (const Error& e) {
      record.message = e.what();
      record.ok = false;
    }
    record.wall_time_s = SecondsSince(start);
    result_->stages.push_back(record);
    Emit(stage, true, record.ok, record.message);
    if (!record.ok && !result_->failed_stage) {
      result_->failed_stage = stage;
      result_->status = to_string(stage) + ": " + record.message;
    }
    return record.ok;
  }

  void Emit(MissionStage stage, bool done, bool ok, const std::string& message,
            const ServoIterationRecord* servo = nullptr) const {
    if (!progress_) return;
    MissionProgress p;
    p.stage = stage;
    p.stage_done = done;
    p.ok = ok;
    p.elapsed_s = SecondsSince(t0_);
    p.message = message;
    p.servo = servo;
    p.result = result_;
    progress_(p);
  }
  double elapsed() const { return SecondsSince(t0_); }

 private:
  MissionResult* result_;
  const MissionProgressCallback& progress_;
  Clock::time_point t0_;
};

const std::set<std::string>& KnownSections() {
  static const std::set<std::string> kSections = {"perception", "perception_scoring", "collision", "planner",
                                                  "timing",     "servo",              "execution", "success",
                                                  "faults"};
  return kSections;
}

// The movable joints' velocity limits [rad/s] in the model's q order.
VectorX MovableVelocityLimits(const RobotModel& model) {
  VectorX v(model.num_movable());
  for (int k = 0; k < v.size(); ++k) v[k] = model.joints()[model.movable_joints()[k]].velocity;
  return v;
}

// Whether a pedestal frame has any depth: a lost frame has none.
bool HasDepth(const PedestalFrame& frame) {
  if (!frame.depth.empty())
    return std::any_of(frame.depth.data.begin(), frame.depth.data.end(), [](float z) { return std::isfinite(z); });
  return CountFinite(frame.cloud_C) > 0;
}

// The first of up to `attempts` pedestal frames that has depth; the lost ones before it are counted.
// @throws vsrrt::Error when every one was lost.
PedestalFrame CaptureFrameWithDepth(RobotInterface& robot, int attempts, int* lost) {
  for (int i = 0; i < attempts; ++i) {
    PedestalFrame frame = robot.CapturePedestalFrame();
    if (HasDepth(frame)) return frame;
    ++*lost;
  }
  Throw("frames_lost: none of {} pedestal frames had depth (execution.pedestal_frame_attempts)", attempts);
}

}  // namespace

std::string to_string(MissionStage stage) {
  switch (stage) {
    case MissionStage::kCalibration: return "calibration";
    case MissionStage::kPerception: return "perception";
    case MissionStage::kPlanning: return "planning";
    case MissionStage::kExecution: return "execution";
    case MissionStage::kServo: return "servo";
    case MissionStage::kScoring: return "scoring";
  }
  return "unknown";
}

TimingParams MissionParams::DefaultTiming() {
  TimingParams t;
  t.velocity_scale = 0.5;
  t.acceleration_scale = 0.5;
  t.control_rate_hz = 30;
  return t;
}

CollisionModelParams MissionParams::DefaultCollision() {
  CollisionModelParams c;
  c.self_padding = 0.01;
  // The plan is made on the nominal model and run open loop on the true one, whose gripper fingers are
  // 22 mm (median over the path; p95 40 mm) from where the model puts them at the same joints (tuning
  // seeds 0-99, docs/RELIABILITY.md "Soak"): 2 cm of link padding keeps the typical error clear of the
  // obstacles (1 cm let a finger touch the table or the target in 2 of 1,000 soak runs) at no cost in
  // success on seeds 0-99; 3 cm refused a goal there.
  c.link_padding = 0.02;
  return c;
}

void MissionParams::Validate() const {
  segmentation.Validate();
  scoring.Validate();
  servo.Validate();
  faults.Validate();
  const auto positive = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0) Throw("{} = {} must be > 0", name, v);
  };
  positive(execution_settle_time, "execution.settle_time_s");
  positive(servo_step_resolution_m, "execution.servo_step_resolution_m");
  positive(servo_handover_distance_m, "execution.servo_handover_distance_m");
  if (pedestal_frame_attempts < 1)
    Throw("execution.pedestal_frame_attempts = {} must be >= 1", pedestal_frame_attempts);
  if (pedestal_frames_averaged < 1 || pedestal_frames_averaged > kMaxPedestalFramesAveraged)
    Throw("execution.pedestal_frames_averaged = {} must be in [1, {}]", pedestal_frames_averaged,
          kMaxPedestalFramesAveraged);
  if (!std::isfinite(servo_guard_link_padding) || servo_guard_link_padding < 0)
    Throw("execution.servo_guard_link_padding = {} m must be >= 0", servo_guard_link_padding);
  positive(success_position_mm, "success.max_position_error_mm");
  positive(success_orientation_deg, "success.max_orientation_error_deg");
  positive(timing.control_rate_hz, "timing.control_rate_hz");
  positive(planner.time_limit_s, "planner.time_limit_s");
}

MissionParams MissionParams::FromYaml(const YAML::Node& given, const std::string& context, const YAML::Node& base) {
  MissionParams p;
  const YAML::Node node = MergeYaml(base, given);
  if (!node || node.IsNull()) return p;
  CheckFields(node, KnownSections(), context);
  const auto section = [&](const char* name) { return node[name]; };
  const auto where = [&](const char* name) { return context + ": " + name; };
  if (section("perception"))
    p.segmentation = SegmentationParams::FromYaml(section("perception"), where("perception"));
  if (const YAML::Node s = section("perception_scoring")) {
    CheckFields(s, {"truth_margin", "robot_sample_spacing"}, where("perception_scoring"));
    p.scoring.truth_margin = ReadFieldOr(s, "truth_margin", where("perception_scoring"), p.scoring.truth_margin);
    p.scoring.robot_sample_spacing =
        ReadFieldOr(s, "robot_sample_spacing", where("perception_scoring"), p.scoring.robot_sample_spacing);
  }
  if (const YAML::Node s = section("collision"))
    p.collision = ParseCollisionModelParams(OverlayYaml(vsrrt::ToJson(DefaultCollision()), s, where("collision")), where("collision"));
  if (section("planner")) p.planner = ParsePlannerParams(section("planner"), where("planner"));
  // Fields not given keep the mission's defaults (half speed, 30 Hz), not TimingParams' own.
  if (const YAML::Node s = section("timing")) p.timing = ParseTimingParams(OverlayYaml(vsrrt::ToJson(DefaultTiming()), s, where("timing")), where("timing"));
  if (section("servo")) p.servo = ServoSimulationParams::FromYaml(section("servo"), where("servo"));
  if (const YAML::Node s = section("execution")) {
    const std::string c = where("execution");
    CheckFields(s,
                {"settle_time_s", "guard_servo_steps", "servo_step_resolution_m", "servo_guard_link_padding",
                 "servo_depth_from_perception", "servo_during_execution", "servo_handover_distance_m",
                 "pedestal_frame_attempts", "pedestal_frames_averaged"},
                c);
    p.execution_settle_time = ReadFieldOr(s, "settle_time_s", c, p.execution_settle_time);
    p.guard_servo_steps = ReadFieldOr(s, "guard_servo_steps", c, p.guard_servo_steps);
    p.servo_step_resolution_m = ReadFieldOr(s, "servo_step_resolution_m", c, p.servo_step_resolution_m);
    p.servo_guard_link_padding = ReadFieldOr(s, "servo_guard_link_padding", c, p.servo_guard_link_padding);
    p.servo_depth_from_perception = ReadFieldOr(s, "servo_depth_from_perception", c, p.servo_depth_from_perception);
    p.servo_during_execution = ReadFieldOr(s, "servo_during_execution", c, p.servo_during_execution);
    p.servo_handover_distance_m = ReadFieldOr(s, "servo_handover_distance_m", c, p.servo_handover_distance_m);
    p.pedestal_frame_attempts = ReadFieldOr(s, "pedestal_frame_attempts", c, p.pedestal_frame_attempts);
    p.pedestal_frames_averaged = ReadFieldOr(s, "pedestal_frames_averaged", c, p.pedestal_frames_averaged);
  }
  if (section("faults")) p.faults = FaultParams::FromYaml(section("faults"), where("faults"));
  if (const YAML::Node s = section("success")) {
    const std::string c = where("success");
    CheckFields(s, {"max_position_error_mm", "max_orientation_error_deg"}, c);
    p.success_position_mm = ReadFieldOr(s, "max_position_error_mm", c, p.success_position_mm);
    p.success_orientation_deg = ReadFieldOr(s, "max_orientation_error_deg", c, p.success_orientation_deg);
  }
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

MissionParams MissionParams::FromFile(const std::string& path, const YAML::Node& base) {
  return WithYamlErrors(path, [&] {
    const YAML::Node node = LoadYamlFile(path);
    if (node.IsMap() && node["parameters"] && node["status"])
      return FromYaml(node["parameters"], path + ": parameters", base);
    return FromYaml(node, path, base);
  });
}

nlohmann::json MissionParams::ToJson() const {
  return {{"perception", segmentation.ToJson()},
          {"perception_scoring", {{"truth_margin", scoring.truth_margin},
                                  {"robot_sample_spacing", scoring.robot_sample_spacing}}},
          {"collision", vsrrt::ToJson(collision)},
          {"planner", vsrrt::ToJson(planner)},
          {"timing", vsrrt::ToJson(timing)},
          {"servo", servo.ToJson()},
          {"execution", {{"settle_time_s", execution_settle_time},
                         {"guard_servo_steps", guard_servo_steps},
                         {"servo_step_resolution_m", servo_step_resolution_m},
                         {"servo_guard_link_padding", servo_guard_link_padding},
                         {"servo_depth_from_perception", servo_depth_from_perception},
                         {"servo_during_execution", servo_during_execution},
                         {"servo_handover_distance_m", servo_handover_distance_m},
                         {"pedestal_frame_attempts", pedestal_frame_attempts},
                         {"pedestal_frames_averaged", pedestal_frames_averaged}}},
          {"success", {{"max_position_error_mm", success_position_mm},
                       {"max_orientation_error_deg", success_orientation_deg}}},
          {"faults", faults.ToJson()}};
}

ServoStepGuard PlanningSceneGuard(const PlanningScene& scene, double resolution_m) {
  if (!(resolution_m > 0)) Throw("servo step guard: resolution {} m must be > 0", resolution_m);
  return [&scene, resolution_m](const VectorX& q_from, const VectorX& q_to) -> std::string {
    if (scene.IsMotionFree(q_from, q_to, resolution_m)) return "";
    const CollisionReport report = scene.CheckCollision(q_to);
    return report.in_collision ? report.Describe() : "the motion to the next command passes through a collision";
  };
}

std::vector<CollisionObject> ToCollisionObjects(const std::vector<Obstacle>& obstacles) {
  std::vector<CollisionObject> out;
  out.reserve(obstacles.size());
  for (const Obstacle& o : obstacles) {
    if (!o.mesh) out.push_back(MakeBox(o.name, o.size, o.X_FB));
    else if (o.convex) out.push_back(MakeConvexMesh(o.name, *o.mesh, Pose::Identity(), o.padding));
    else out.push_back(MakeMesh(o.name, o.mesh, Pose::Identity(), o.padding));
  }
  return out;
}

namespace {

// One mission's stages over the state they share; RunMission runs them in order, each through a StageRunner
// (a stage returns its message or throws).
class MissionStages {
 public:
  MissionStages(RobotInterface& robot, const MissionRobot& mission_robot, const MissionParams& params,
                MissionResult& result, StageRunner& stages)
      : robot_(robot), mission_robot_(mission_robot), params_(params), task_(robot.task()), result_(result),
        stages_(stages), description_(DescriptionOf(std::make_shared<const RobotModel>(robot.nominal_robot()))) {
    description_.srdf = mission_robot.srdf;
    description_.srdf_path = mission_robot.srdf.source.empty() ? "srdf" : mission_robot.srdf.source;
    model_ = description_.model;
  }

  const RobotDescription& description() const { return description_; }
  ServoSimulationResult TakeServo() { return std::move(servo_); }

  // Calibration: the reference image at the goal (in simulation the true robot is placed there; a real
  // robot's operator taught it); the arm is back at its start.
  std::string Calibrate() {
    robot_.TakeServoReference(params_.servo, &servo_, &result_.goal);
    const std::size_t keypoints = servo_.reference.features.keypoints.size();
    if (!std::isfinite(servo_.reference_position_error_mm)) return fmt::format("reference received, {} keypoints", keypoints);
    return fmt::format("reference taken {:.2f} mm from the goal, {} keypoints", servo_.reference_position_error_mm,
                       keypoints);
  }

  // Perception: the pedestal camera's view of the table with the arm at its start.
  std::string Perceive() {
    Segmenter segmenter(params_.segmentation);
    std::vector<PedestalFrame> frames;
    for (int i = 0; i < params_.pedestal_frames_averaged; ++i)
      frames.push_back(CaptureFrameWithDepth(robot_, params_.pedestal_frame_attempts, &result_.pedestal_frames_lost));
    result_.perception = SegmentPedestalFrame(AverageDepthFrames(std::move(frames)), segmenter, *model_, params_.scoring);
    const PerceptionSimulationResult& p = *result_.perception;
    result_.segmentation_image =
        DrawSegmentation(p.cloud, p.segmentation, DrawingCamera{p.intrinsics, p.X_WC_used});
    if (!p.segmentation.ok())
      Throw("{}: {}", to_string(p.segmentation.status), p.segmentation.message);
    result_.obstacles = ToCollisionObjects(p.segmentation.obstacles);
    if (p.calibration && !p.calibration->ok()) Throw("camera self-calibration: {}: {}", to_string(p.calibration->status), p.calibration->message);
    if (!p.scored)
      return fmt::format("{} obstacles (table + {} objects)", result_.obstacles.size(), p.segmentation.objects.size());
    return fmt::format("{} obstacles (table + {} objects), {}/{} true objects matched, mean IoU {:.3f}",
                       result_.obstacles.size(), p.segmentation.objects.size(), p.metrics.objects_matched,
                       p.metrics.objects_total, p.metrics.mean_iou);
  }

  // Planning: the detected boxes replace the scene's obstacles; the goal pose through the nominal IK.
  std::string PlanPath(PlanningScene& planning_scene, double scene_build_s) {
    const auto t_plan = Clock::now();
    planning_scene.SetObstacles(result_.obstacles);
    PlanRequest request;
    request.group = mission_robot_.planning_group;
    request.tip_link = task_.camera_link;
    request.start = robot_.JointPositions();
    request.goal_pose = task_.goal_X_WC;
    result_.plan = Plan(planning_scene, request, params_.planner);
    const PlanResult& plan = *result_.plan;
    const PerceptionSimulationResult& p = *result_.perception;
    if (plan.ok())
      result_.trajectory = TimeParameterizeCollisionFree(
          planning_scene.collision_model(), plan.path, params_.timing,
          [&](const VectorX& q) { return planning_scene.IsCollisionFree(q); }, &result_.trajectory_stops);
    result_.planning_stage_time_s = scene_build_s + SecondsSince(t_plan);
    result_.path_image = DrawPlannedPath(p.image.rgb, p.intrinsics, p.X_WC_true, *model_, request.tip_link,
                                        request.start, task_.goal_X_WC, result_.trajectory,
                                        params_.timing.control_rate_hz);
    if (!plan.ok()) Throw("{}: {}", to_string(plan.status), plan.message);
    return fmt::format("{} in {:.1f} ms, {} waypoints, {:.3f} rad, {:.2f} s trajectory", plan.planner,
                       1e3 * plan.planning_time_s, plan.path.size(), plan.path_length_rad,
                       result_.trajectory.duration());
  }

  // Execution: the trajectory streamed at the robot's command rate, then rest and score (or, servoing
  // during execution, up to the ride's start).
  std::string Execute() {
    robot_.ResetContacts();
    t_execution_start_ = robot_.time();
    const double dt = robot_.CommandPeriod(params_.timing.control_rate_hz);
    const VectorX velocity = MovableVelocityLimits(*model_);
    const KinematicChain camera_chain(*model_, task_.base_link, task_.camera_link);
    const auto record_error = [&] {
      if (const std::optional<Pose> X = robot_.TrueCameraPose())
        result_.execution_error_mm.emplace_back(robot_.time() - t_execution_start_,
                                               1e3 * PositionError(*X, task_.goal_X_WC));
    };
    record_error();
    for (double t = 0;; t += dt) {
      const VectorX q = result_.trajectory.Evaluate(t).q;
      result_.max_step_velocity_ratio =
          std::max(result_.max_step_velocity_ratio, StepVelocityRatio(q - robot_.CommandedJointPositions(), velocity, dt));
      robot_.CommandJointPositions(q);
      robot_.WaitCommandPeriod(dt);
      result_.max_tracking_error_rad = std::max(result_.max_tracking_error_rad, robot_.TrackingError());
      record_error();
      // Servoing during execution: hand over once the commanded camera is near the goal.
      if (params_.servo_during_execution &&
          PositionError(camera_chain.ForwardKinematics(camera_chain.FromModelPositions(q)), task_.goal_X_WC) <=
              params_.servo_handover_distance_m) {
        result_.handover_time_s = t;
        break;
      }
      if (t >= result_.trajectory.duration()) break;
    }
    if (params_.servo_during_execution && !std::isfinite(result_.handover_time_s))
      result_.handover_time_s = result_.trajectory.duration();  // never that near: hand over at the end
    if (!params_.servo_during_execution) {
      robot_.SettleAt(robot_.CommandedJointPositions(), params_.execution_settle_time);
      record_error();
    }
    result_.executed = true;
    result_.execution_time_s = robot_.time() - t_execution_start_;
    const std::optional<Pose> X_open_loop = robot_.TrueCameraPose();
    const std::optional<ContactTally> contacts = robot_.Contacts();
    result_.ground_truth = X_open_loop && contacts;
    if (!result_.ground_truth)
      return fmt::format("trajectory done after {:.2f} s (tracking error <= {:.1f} mrad); no ground truth",
                         result_.execution_time_s, 1e3 * result_.max_tracking_error_rad);
    result_.X_open_loop = *X_open_loop;
    result_.open_loop_position_error_mm = 1e3 * PositionError(result_.X_open_loop, task_.goal_X_WC);
    result_.open_loop_orientation_error_deg = kRadToDeg * OrientationError(result_.X_open_loop, task_.goal_X_WC);
    result_.execution_contacts = contacts->records;
    result_.execution_contact_summary = contacts->summary;
    result_.collisions = result_.execution_contacts;
    return fmt::format("landed {:.1f} mm, {:.2f} deg off the goal after {:.2f} s (tracking error <= {:.1f} mrad), {}",
                       result_.open_loop_position_error_mm, result_.open_loop_orientation_error_deg,
                       result_.execution_time_s, 1e3 * result_.max_tracking_error_rad,
                       result_.execution_contacts == 0 ? std::string("no contact") : result_.execution_contact_summary);
  }

  // Servo: from the open-loop landing (or riding the rest of the trajectory), every step checked by `guard`.
  std::string Servo(const ServoStepGuard& guard) {
    ServoSimulationParams servo_params = params_.servo;
    if (params_.servo_depth_from_perception) {
      // What a real robot knows: where the camera was when it took the reference, and the boxes.
      servo_.reference.depth =
          DepthFromBoxes(servo_.reference.intrinsics, task_.goal_X_WC, result_.perception->segmentation.obstacles);
      servo_params.servo.depth_source = DepthSource::kReferenceDepth;
    }
    result_.servo_start_s = robot_.time() - t_execution_start_;
    // Servoing during execution: the servo rides the rest of the trajectory, its correction added to it.
    ServoFeedforward rest_of_trajectory;
    if (params_.servo_during_execution) {
      const KinematicChain camera_chain(*model_, task_.base_link, task_.camera_link);
      const double t_handover = result_.handover_time_s;
      rest_of_trajectory.q = [&, camera_chain, t_handover](double t) {
        return camera_chain.FromModelPositions(result_.trajectory.Evaluate(t_handover + t).q);
      };
      rest_of_trajectory.duration = std::max(0.0, result_.trajectory.duration() - t_handover);
    }
    ServoClosedLoop(robot_, servo_params, &servo_, guard,
                    [&](const ServoIterationRecord& r) { stages_.Emit(MissionStage::kServo, false, true, "", &r); },
                    rest_of_trajectory);
    result_.max_step_velocity_ratio = std::max(result_.max_step_velocity_ratio, servo_.max_step_velocity_ratio);
    if (servo_.converged() && !servo_.history.empty())
      result_.time_to_converge_s = result_.servo_start_s + servo_.history.back().time;
    result_.collisions += servo_.robot_contacts;
    result_.final_position_error_mm = servo_.final_position_error_mm;
    result_.final_orientation_error_deg = servo_.final_orientation_error_deg;
    const int held = servo_.held_images();
    const std::string images =
        held > 0 ? fmt::format("{} images ({} held)", servo_.iterations, held) : fmt::format("{} images", servo_.iterations);
    const std::string summary =
        std::isfinite(servo_.final_position_error_mm)
            ? fmt::format("{} after {}: {:.2f} mm, {:.3f} deg from the goal", servo_.status_name(), images,
                          servo_.final_position_error_mm, servo_.final_orientation_error_deg)
            : fmt::format("{} after {}: image error {:.2f} px", servo_.status_name(), images,
                          servo_.history.empty() ? NAN : servo_.history.back().mean_error_px);
    if (!servo_.refused_step.empty()) Throw("step_refused after {} images: {}", servo_.iterations, servo_.refused_step);
    if (!servo_.camera_lost.empty()) Throw("camera_lost: {}", servo_.camera_lost);
    if (!servo_.converged()) Throw("{}", summary);
    return summary;
  }

  // Scoring: the goal reached within the tolerances, nothing touched (when the truth is known).
  std::string Score() {
    if (!result_.ground_truth) return std::string("no ground truth: the servo converged, the pose error is not known");
    if (result_.final_position_error_mm > params_.success_position_mm ||
        result_.final_orientation_error_deg > params_.success_orientation_deg)
      Throw("final error {:.2f} mm, {:.3f} deg exceeds {} mm, {} deg", result_.final_position_error_mm,
            result_.final_orientation_error_deg, params_.success_position_mm, params_.success_orientation_deg);
    if (result_.collisions > 0)
      Throw("{} robot contacts with the world (execution: {}; servo: {})", result_.collisions,
            result_.execution_contact_summary, result_.servo->contact_summary);
    return fmt::format("within {} mm and {} deg, no contact", params_.success_position_mm,
                       params_.success_orientation_deg);
  }

 private:
  RobotInterface& robot_;
  const MissionRobot& mission_robot_;
  const MissionParams& params_;
  const ArmTask& task_;
  MissionResult& result_;
  StageRunner& stages_;
  RobotDescription description_;
  std::shared_ptr<const RobotModel> model_;
  ServoSimulationResult servo_;
  double t_execution_start_ = 0;
};

}  // namespace

MissionResult RunMission(RobotInterface& robot, const MissionRobot& mission_robot, const MissionParams& params,
                         const MissionProgressCallback& progress) {
  params.Validate();
  const auto t0 = Clock::now();
  MissionResult result;
  StageRunner stages(&result, progress);
  MissionStages mission(robot, mission_robot, params, result, stages);
  result.q_start = robot.JointPositions();
  result.overview = robot.Overview();
  bool ok = stages.Run(MissionStage::kCalibration, [&] { return mission.Calibrate(); });
  if (ok) ok = stages.Run(MissionStage::kPerception, [&] { return mission.Perceive(); });
  const auto t_scene = Clock::now();
  PlanningScene planning_scene(mission.description(), params.collision);
  const double scene_build_s = SecondsSince(t_scene);
  if (ok) ok = stages.Run(MissionStage::kPlanning, [&] { return mission.PlanPath(planning_scene, scene_build_s); });
  if (ok) ok = stages.Run(MissionStage::kExecution, [&] { return mission.Execute(); });
  if (ok) {
    CollisionModelParams guard_collision = params.collision;
    guard_collision.link_padding = params.servo_guard_link_padding;
    guard_collision.self_padding = params.servo_guard_link_padding;
    PlanningScene guard_scene(mission.description(), guard_collision);
    guard_scene.SetObstacles(result.obstacles);
    const ServoStepGuard guard = PlanningSceneGuard(guard_scene, params.servo_step_resolution_m);
    ok = stages.Run(MissionStage::kServo,
                    [&] { return mission.Servo(params.guard_servo_steps ? guard : ServoStepGuard{}); });
    result.servo = mission.TakeServo();
  }
  if (ok) stages.Run(MissionStage::kScoring, [&] { return mission.Score(); });
  if (!result.failed_stage) {
    result.success = true;
    result.status = "success";
  }
  result.overview_final = robot.Overview();
  result.wall_time_s = SecondsSince(t0);
  return result;
}

MissionResult RunMission(Simulator& sim, const MissionRobot& robot, const MissionParams& params,
                         const MissionProgressCallback& progress) {
  SimulatedRobot simulated(sim, params.faults);
  return RunMission(simulated, robot, params, progress);
}

nlohmann::json MissionRunJson(const MissionResult& r, const MissionParams& params, std::optional<std::uint64_t> seed,
                              const std::string& scene) {
  nlohmann::json j;
  const PlanResult* plan = r.plan ? &*r.plan : nullptr;
  const ServoSimulationResult* servo = r.servo ? &*r.servo : nullptr;
  j["status"] = r.status;
  j["success"] = r.success;
  j["failed_stage"] = r.failed_stage ? nlohmann::json(to_string(*r.failed_stage)) : nlohmann::json(nullptr);
  j["seed"] = seed ? nlohmann::json(*seed) : nlohmann::json(nullptr);
  j["scene"] = scene;
  j["obstacles_detected"] = r.perception ? nlohmann::json(r.obstacles.size()) : nlohmann::json(nullptr);
  j["objects_detected"] =
      r.perception ? nlohmann::json(r.perception->segmentation.objects.size()) : nlohmann::json(nullptr);
  j["planner"] = params.planner.planner;
  j["planning_time_s"] = plan ? nlohmann::json(plan->planning_time_s) : nlohmann::json(nullptr);
  j["planning_stage_time_s"] = OrNull(r.planning_stage_time_s);
  j["path_length_rad"] = plan && plan->ok() ? nlohmann::json(plan->path_length_rad) : nlohmann::json(nullptr);
  j["trajectory_duration_s"] = r.trajectory.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.trajectory.duration());
  const bool executed = r.executed;
  j["execution_time_s"] = executed ? nlohmann::json(r.execution_time_s) : nlohmann::json(nullptr);
  j["open_loop_position_error_mm"] = OrNull(r.open_loop_position_error_mm);
  j["open_loop_orientation_error_deg"] = OrNull(r.open_loop_orientation_error_deg);
  j["servo_status"] = servo ? nlohmann::json(servo->status_name()) : nlohmann::json(nullptr);
  j["servo_iterations"] = servo ? nlohmann::json(servo->iterations) : nlohmann::json(nullptr);
  j["servo_time_s"] = servo ? nlohmann::json(servo->iterations * servo->control_period) : nlohmann::json(nullptr);
  j["servo_held_images"] = servo ? nlohmann::json(servo->held_images()) : nlohmann::json(nullptr);
  j["time_to_converge_s"] = OrNull(r.time_to_converge_s);
  j["servo_during_execution"] = params.servo_during_execution;
  j["handover_time_s"] = OrNull(r.handover_time_s);
  j["pedestal_frames_lost"] = r.pedestal_frames_lost;
  j["final_position_error_mm"] = OrNull(r.final_position_error_mm);
  j["final_orientation_error_deg"] = OrNull(r.final_orientation_error_deg);
  j["collisions"] = r.ground_truth ? nlohmann::json(r.collisions) : nlohmann::json(nullptr);
  j["max_step_velocity_ratio"] = r.max_step_velocity_ratio;
  j["wall_time_s"] = r.wall_time_s;
  j["parameters"] = params.ToJson();

  nlohmann::json stages = nlohmann::json::array();
  for (const StageRecord& s : r.stages)
    stages.push_back({{"name", to_string(s.stage)}, {"status", s.ok ? "ok" : "failed"}, {"time_s", s.wall_time_s},
                      {"message", s.message}});
  for (int k = int(r.stages.size()); k <= int(MissionStage::kScoring); ++k)
    stages.push_back({{"name", to_string(MissionStage(k))}, {"status", "skipped"}, {"time_s", nullptr},
                      {"message", "not reached"}});
  j["stages"] = stages;

  nlohmann::json history = nullptr;
  if (servo) {
    history = nlohmann::json::object();
    for (const char* key : {"iteration", "time_s", "mean_error_px", "normalized_error", "position_error_mm",
                            "orientation_error_deg", "matches", "inliers", "status", "riding"})
      history[key] = nlohmann::json::array();
    for (const ServoIterationRecord& h : servo->history) {
      const bool matched = h.inliers > 0;
      history["iteration"].push_back(h.iteration);
      history["time_s"].push_back(OrNull(r.servo_start_s + h.time));  // since the execution's start
      history["mean_error_px"].push_back(matched ? OrNull(h.mean_error_px) : nlohmann::json(nullptr));
      history["normalized_error"].push_back(matched ? OrNull(h.normalized_error) : nlohmann::json(nullptr));
      history["position_error_mm"].push_back(h.position_error_mm);
      history["orientation_error_deg"].push_back(h.orientation_error_deg);
      history["matches"].push_back(h.matches);
      history["inliers"].push_back(h.inliers);
      history["status"].push_back(to_string(h.status));
      history["riding"].push_back(h.riding);
    }
  }
  j["servo_history"] = history;

  // Details per stage.
  if (r.perception) {
    nlohmann::json p = r.perception->MetricsJson();
    p["segmentation"] = r.perception->segmentation.ToJson();
    j["perception"] = p;
    j["camera_calibration"] = r.perception->CalibrationJson();
  } else {
    j["perception"] = nullptr;
    j["camera_calibration"] = nullptr;
  }
  j["obstacles"] = CollisionObjectsToJson(r.obstacles);
  if (plan) {
    nlohmann::json p = {{"status", to_string(plan->status)},     {"message", plan->message},
                        {"planning_time_s", plan->planning_time_s}, {"simplify_time_s", plan->simplify_time_s},
                        {"raw_path_length_rad", plan->raw_path_length_rad},
                        {"path_length_rad", plan->path_length_rad}, {"ee_path_length_m", plan->ee_path_length_m},
                        {"waypoints", plan->path.size()},          {"goal_states", plan->goal_states.size()},
                        {"trajectory_stops", r.trajectory_stops}};
    j["plan"] = p;
  } else {
    j["plan"] = nullptr;
  }
  nlohmann::json execution_error = {{"time_s", nlohmann::json::array()}, {"position_error_mm", nlohmann::json::array()}};
  for (const auto& [t, e] : r.execution_error_mm) {
    execution_error["time_s"].push_back(t);
    execution_error["position_error_mm"].push_back(e);
  }
  j["execution"] = executed ? nlohmann::json{{"max_tracking_error_rad", r.max_tracking_error_rad},
                                             {"error_history", execution_error},
                                             {"contacts", r.execution_contacts},
                                             {"contact_summary", r.execution_contact_summary},
                                             {"open_loop_camera_pose", r.ground_truth ? ToJson(r.X_open_loop)
                                                                                      : nlohmann::json(nullptr)}}
                            : nlohmann::json(nullptr);
  if (servo) {
    nlohmann::json s = servo->ToJson();
    for (const char* key : {"error_px", "normalized_error", "matches", "inliers", "position_error_mm",
                            "orientation_error_deg", "step_status", "controller_ms"})
      s.erase(key);  // in servo_history
    j["servo"] = s;
  } else {
    j["servo"] = nullptr;
  }
  return j;
}

}  // namespace vsrrt
