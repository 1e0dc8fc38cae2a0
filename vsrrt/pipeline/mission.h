#pragma once
// The paper's whole mission on the simulated robot, scored against ground truth:
//   calibration: the TRUE robot at the goal takes the reference wrist image, then goes back to its start;
//   perception:  the pedestal depth camera's view (its pose corrected by ICP of the robot's own points
//                when perception.self_calibrate_camera) -> Segmenter (nominal self-filter) -> obstacle
//                boxes (or hulls, or an OctoMap's surface: perception.obstacles);
//   planning:    the boxes replace all obstacles of the planning scene; the wrist-camera goal pose ->
//                IK (nominal model) -> OMPL (RRTConnect by default) -> simplified, collision-checked
//                path -> timed trajectory;
//   execution:   the trajectory commanded open-loop to the TRUE robot at the controller rate: it lands
//                off target because the model is wrong (servo_during_execution: the servo rides the
//                trajectory's last part, correcting the model's error while the arm still moves);
//   servo:       image-based visual servoing onto the reference, every step checked against the
//                planning scene before it is taken (a step into an obstacle is refused, not taken);
//   scoring:     the true wrist camera against the goal; the simulator's collision monitor counts every
//                robot contact with the world during execution and servo.
// Every stage's failure becomes the result's status ("<stage>: <reason>"); the stages before it keep
// their results so a partial report can say what happened.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/image.h"
#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/pipeline/faults.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/robot_interface.h"
#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/planning/planning_scene.h"
#include "vsrrt/planning/trajectory.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// Everything a mission run uses; plain data with documented defaults, loadable from YAML.
struct MissionParams {
  SegmentationParams segmentation;        ///< Perception (YAML section `perception`).
  PerceptionSimulationOptions scoring;    ///< How perception is scored against truth (`perception_scoring`).
  CollisionModelParams collision = DefaultCollision();  ///< The robot's collision model for planning (`collision`).
  PlannerParams planner;                  ///< OMPL planner, time limit, seed (`planner`).
  TimingParams timing = DefaultTiming();  ///< Time parameterization (`timing`).
  ServoSimulationParams servo;            ///< The servo run (`servo`, as `vsrrt servo --config`).
  FaultParams faults;                     ///< Injected faults (`faults`, vsrrt/pipeline/faults.h); none by default.
  /// After the trajectory's end the arm rests this long [s] before the open loop is scored; @pre > 0.
  double execution_settle_time = 2.0;
  /// Check each servo step against the planning scene before taking it (`execution` section).
  bool guard_servo_steps = true;
  /// A servo step is checked along its straight motion, no robot point moving more than this between
  /// checked states [m]; @pre > 0.
  double servo_step_resolution_m = 0.005;
  /// The step check's robot padding [m], against obstacles and itself (planning's paddings cover the
  /// tracking error of a fast trajectory and keep clearance at the goal; the servo moves millimetres at a
  /// time, so its check uses the links as they are, the obstacles still padded by perception); @pre >= 0.
  double servo_guard_link_padding = 0.0;
  /// The servo's depths Z* from perception: the reference view's depth estimated by casting its rays from
  /// the goal pose against the obstacle boxes (DepthFromBoxes), used as servo.depth_source =
  /// reference_depth. False (the paper's): servo.servo.depth_source as given (constant Z* by default).
  bool servo_depth_from_perception = false;
  /// Servoing during execution (issue 15 (a)): from the first command whose nominal wrist camera is
  /// within servo_handover_distance_m of the goal, the servo rides the rest of the trajectory: each command
  /// is the trajectory's next point plus the servo's integrated correction, the servo steering the true
  /// camera onto the nominal camera of the trajectory where the arm is (ServoFeedforward), so the model's
  /// error is corrected while the arm still moves; at the trajectory's end the servo goes on alone, with no
  /// settling. False (the paper's): the whole trajectory, settle_time_s of rest, then the servo.
  bool servo_during_execution = false;
  /// Where the ride starts [m]: the goal's features are first matched 13-15 cm from the goal on seeds 0-19
  /// (before that the ride only follows the trajectory: too few matches hold the correction at zero), so
  /// 15 cm starts correcting as soon as anything is seen (paired time to converge on seeds 0-19: 14 %
  /// shorter at 5 cm, 16.5 % at 10 and 15 cm); @pre > 0.
  double servo_handover_distance_m = 0.15;
  /// Perception takes up to this many pedestal frames until one has depth (a lost frame has none:
  /// every pixel NaN); after that many lost ones the stage fails by name; @pre >= 1.
  int pedestal_frame_attempts = 3;
  /// Perception averages this many pedestal frames with depth per pixel (AverageDepthFrames; the camera and
  /// the robot stand still): a depth sensor's noise falls as 1 / sqrt(n), which the camera's
  /// self-calibration needs under noise (docs/EXPERIMENTS.md, issue 15 (b)); 1: one frame;
  /// @pre in [1, kMaxPedestalFramesAveraged] (the frames are held at once).
  int pedestal_frames_averaged = 1;
  static constexpr int kMaxPedestalFramesAveraged = 64;
  double success_position_mm = 2.0;     ///< Success: final position error at most this [mm]; @pre > 0.
  double success_orientation_deg = 0.5; ///< ...and final orientation error at most this [deg]; @pre > 0.

  /// The execution's timing: the model's limits at half speed (the simulated position servos track the
  /// trajectory within a few mrad at this speed), 30 Hz like the servo's images.
  static TimingParams DefaultTiming();
  /// Planning's collision model: the defaults plus 1 cm of self-collision padding, so the goal state
  /// keeps clearance between the arm and the body for the servo's corrections, and 2 cm of link padding
  /// against obstacles, for the true robot's kinematic error (see DefaultCollision in mission.cc).
  static CollisionModelParams DefaultCollision();
  /// @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads the sections `perception`, `perception_scoring`, `collision`, `planner`, `timing`, `servo`,
  /// `execution` {settle_time_s, guard_servo_steps, servo_step_resolution_m, servo_guard_link_padding,
  /// servo_depth_from_perception, servo_during_execution, servo_handover_distance_m,
  /// pedestal_frame_attempts, pedestal_frames_averaged} and `success`
  /// {max_position_error_mm, max_orientation_error_deg}; absent ones keep their defaults. `base` (a
  /// robot config's mission section) is read first: `node`'s fields are merged over it (MergeYaml).
  /// @throws vsrrt::Error naming `context`, the section and the field on an unknown or bad value.
  static MissionParams FromYaml(const YAML::Node& node, const std::string& context, const YAML::Node& base = {});
  /// Loads a parameter file over `base` (as FromYaml): a YAML (or JSON) file of sections, or a run.json,
  /// whose `parameters` are read (repeats that run's parameters).
  /// @throws vsrrt::Error naming the file, section and field.
  static MissionParams FromFile(const std::string& path, const YAML::Node& base = {});
  /// Every parameter, by section (FromYaml reads it back).
  nlohmann::json ToJson() const;
};

/// The stages, in order.
enum class MissionStage { kCalibration, kPerception, kPlanning, kExecution, kServo, kScoring };

/// "calibration", "perception", "planning", "execution", "servo", "scoring".
std::string to_string(MissionStage stage);

/// What one stage did.
struct StageRecord {
  MissionStage stage = MissionStage::kCalibration;
  bool ok = false;
  double wall_time_s = 0;  ///< Wall-clock time of the stage [s] (reports only).
  std::string message;     ///< What it found, or why it failed.
};

struct MissionResult;

/// A progress event: a stage starts or ends, or a servo image was processed.
struct MissionProgress {
  MissionStage stage = MissionStage::kCalibration;
  bool stage_done = false;       ///< The stage just ended (`ok` says how).
  bool ok = true;
  double elapsed_s = 0;          ///< Wall-clock time since the mission started [s].
  std::string message;           ///< The stage's message when it ends.
  const ServoIterationRecord* servo = nullptr;  ///< Set for servo images.
  /// The mission's result so far (e.g. the obstacles once perception ended, the trajectory once
  /// planning did); valid during the callback only.
  const MissionResult* result = nullptr;
};

/// Everything a mission did, with ground truth.
struct MissionResult {
  bool success = false;
  /// "success", or "<stage>: <reason>" of the first stage that failed (scoring: the errors are too large;
  /// collisions: the robot touched the world).
  std::string status;
  std::optional<MissionStage> failed_stage;  ///< The stage that failed (none on success).
  std::vector<StageRecord> stages;           ///< The stages that ran, in order.

  GoalSolutions goal;                        ///< Nominal and true IK of the goal (calibration).
  VectorX q_start;                           ///< The arm's start configuration (full model q) [rad].
  std::optional<PerceptionSimulationResult> perception;  ///< Set once perception ran.
  std::vector<CollisionObject> obstacles;    ///< What replaced the planning scene's obstacles.
  std::optional<PlanResult> plan;            ///< Set once planning ran.
  Trajectory trajectory;                     ///< The timed path (empty unless planning succeeded).
  std::vector<int> trajectory_stops;         ///< Waypoints where the trajectory had to stop (blends collided).
  /// The planning stage's computation: the planning scene built (collision model, obstacles), IK, planning,
  /// simplification and time parameterization; not the path picture [s].
  double planning_stage_time_s = NAN;

  bool executed = false;                     ///< The trajectory ran to its end and the arm settled.
  /// The robot's ground truth was known (the simulator); false on a real robot: the open-loop and final
  /// errors are NaN, the collisions unknown, and scoring checks nothing.
  bool ground_truth = true;
  double execution_time_s = 0;               ///< Robot time of execution: trajectory + settling [s].
  double max_tracking_error_rad = 0;         ///< Largest |q - q_cmd| while following the trajectory [rad].
  /// Largest commanded joint step over velocity limit x control period, in execution and servo
  /// (StepVelocityRatio): above 1 a command jumped.
  double max_step_velocity_ratio = 0;
  Pose X_open_loop = Pose::Identity();       ///< True wrist camera after the open loop.
  double open_loop_position_error_mm = NAN;  ///< X_open_loop vs the goal [mm].
  double open_loop_orientation_error_deg = NAN;
  int execution_contacts = 0;                ///< Robot-world contact records during execution.
  int pedestal_frames_lost = 0;              ///< Pedestal frames without depth perception skipped.
  std::string execution_contact_summary;

  /// servo_during_execution: the servo's ride began at trajectory time handover_time_s [s] (NaN: it did not);
  /// the open-loop errors above are then those of the true camera at that moment.
  double handover_time_s = NAN;
  /// The true wrist camera's error at each command of the execution [robot time since its start s, mm].
  std::vector<std::pair<double, double>> execution_error_mm;
  std::optional<ServoSimulationResult> servo;  ///< Set once the servo ran (its reference from calibration).
  /// Robot time from the execution's start to the servo's converged image [s] (NaN unless it converged),
  /// the same in both modes.
  double time_to_converge_s = NAN;
  double servo_start_s = NAN;                ///< Robot time from the execution's start to the servo's start [s].
  int collisions = 0;                        ///< Robot-world contact records in execution and servo.
  double final_position_error_mm = NAN;      ///< The true wrist camera at the end vs the goal [mm].
  double final_orientation_error_deg = NAN;
  double wall_time_s = 0;                    ///< The whole mission [s].

  ImageU8 overview;       ///< The scene from the overview camera at the start.
  ImageU8 overview_final; ///< ...and at the end.
  ImageU8 segmentation_image;  ///< The pedestal view, points coloured by label, obstacle boxes drawn.
  ImageU8 path_image;          ///< The planned wrist-camera path over the pedestal camera's view.
};

/// Called with progress events; may be empty.
using MissionProgressCallback = std::function<void(const MissionProgress&)>;

/// What the mission knows of its robot beyond the simulator's nominal model: the SRDF (groups and the
/// disabled collision pairs, read against that model) and the group it plans (it must move the wrist
/// camera's link, scene.robot.arm_chain_tip).
struct MissionRobot {
  Srdf srdf;
  std::string planning_group;
};

/// Runs the mission on `robot` (the simulator in process, or a robot over ROS) from its current joint
/// positions. Stage failures are statuses in the result, never exceptions (an Error the robot throws
/// fails the stage it happened in). Without ground truth (a real robot) the scoring stage only records
/// that the servo converged.
/// @throws vsrrt::Error only on invalid parameters.
MissionResult RunMission(RobotInterface& robot, const MissionRobot& mission_robot, const MissionParams& params,
                         const MissionProgressCallback& progress = {});

/// RunMission on the simulator (SimulatedRobot with params.faults' robot faults; `sim`'s state is changed).
MissionResult RunMission(Simulator& sim, const MissionRobot& robot, const MissionParams& params,
                         const MissionProgressCallback& progress = {});

/// run.json: the fields (status, seed, scene, obstacles_detected, planner, planning_time_s,
/// path_length_rad, execution_time_s, open_loop_*_error, servo_status, servo_iterations, final_*_error,
/// collisions, wall_time_s, parameters) plus stages, servo_history (per-image arrays, with each image's
/// servo status), servo_held_images (images with too few matches: the arm held), pedestal_frames_lost,
/// and the details of each stage (perception metrics, plan, servo). Fields of stages not reached are null.
/// `seed`: the scene's seed (nullopt: the scene file as it is); `scene`: its name or file.
nlohmann::json MissionRunJson(const MissionResult& result, const MissionParams& params,
                              std::optional<std::uint64_t> seed, const std::string& scene);

/// The servo's step check against a planning scene: a step is allowed when the straight joint motion
/// q_from -> q_to is collision-free at `resolution_m` (PlanningScene::IsMotionFree); otherwise the
/// reason names the colliding links and obstacles. `scene` must outlive the guard.
ServoStepGuard PlanningSceneGuard(const PlanningScene& scene, double resolution_m);

/// The perception obstacles as planning collision objects (names kept): boxes, convex meshes (hulls) or
/// meshes (an occupancy map's surface), each mesh with its padding.
std::vector<CollisionObject> ToCollisionObjects(const std::vector<Obstacle>& obstacles);

}  // namespace vsrrt
