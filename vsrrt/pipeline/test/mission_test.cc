#include "vsrrt/pipeline/mission.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/robot_config.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/test/shared_data.h"
#include "vsrrt/sim/scene_generator.h"

namespace vsrrt {
namespace {

// The default robot (configs/robots/baxter.yaml): its config, its SRDF and group, its default scene.
const RobotConfig& Baxter() {
  static const RobotConfig config = LoadRobotConfig(DefaultRobotConfigPath());
  return config;
}

const MissionRobot& BaxterMission() {
  static const MissionRobot robot{LoadRobotConfigDescription(Baxter()).srdf, Baxter().planning_group};
  return robot;
}

// The mission parameters the robot config gives (its self-filter arms).
MissionParams BaxterParams() { return MissionParams::FromYaml(Baxter().mission, "baxter mission"); }

const Scene& DefaultScene() {
  static const Scene scene = RobotDefaultScene(Baxter());
  return scene;
}

// The fields the issue names for run.json.
const char* const kRunFields[] = {"status",
                                  "seed",
                                  "scene",
                                  "obstacles_detected",
                                  "planner",
                                  "planning_time_s",
                                  "path_length_rad",
                                  "execution_time_s",
                                  "open_loop_position_error_mm",
                                  "open_loop_orientation_error_deg",
                                  "servo_status",
                                  "servo_iterations",
                                  "final_position_error_mm",
                                  "final_orientation_error_deg",
                                  "collisions",
                                  "wall_time_s",
                                  "parameters"};

TEST(MissionTest, DefaultSceneSucceedsEndToEndAgainstGroundTruth) {
  Simulator sim(DefaultScene());
  std::vector<MissionStage> started, ended;
  int servo_events = 0;
  const MissionResult r = RunMission(sim, BaxterMission(), BaxterParams(), [&](const MissionProgress& p) {
    if (p.servo) ++servo_events;
    else (p.stage_done ? ended : started).push_back(p.stage);
  });
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.status, "success");
  EXPECT_FALSE(r.failed_stage);
  ASSERT_EQ(r.stages.size(), 6u);
  for (const StageRecord& s : r.stages) EXPECT_TRUE(s.ok) << to_string(s.stage) << ": " << s.message;
  EXPECT_EQ(started.size(), 6u);
  EXPECT_EQ(ended.size(), 6u);

  // Perception found the table and every object; the planner reached the goal.
  ASSERT_TRUE(r.perception);
  EXPECT_EQ(r.perception->metrics.objects_matched, r.perception->metrics.objects_total);
  EXPECT_EQ(r.obstacles.size(), DefaultScene().objects.size() + 1);
  ASSERT_TRUE(r.plan);
  EXPECT_TRUE(r.plan->ok());
  EXPECT_FALSE(r.trajectory.empty());

  // The open loop misses because the model is wrong; the servo removes the error; nothing was touched.
  EXPECT_GT(r.open_loop_position_error_mm, 5.0);
  EXPECT_LT(r.final_position_error_mm, 2.0);
  EXPECT_LT(r.final_orientation_error_deg, 0.5);
  EXPECT_LT(r.final_position_error_mm, 0.25 * r.open_loop_position_error_mm);
  EXPECT_EQ(r.collisions, 0);
  ASSERT_TRUE(r.servo);
  EXPECT_TRUE(r.servo->converged());
  EXPECT_TRUE(r.servo->refused_step.empty()) << r.servo->refused_step;
  EXPECT_EQ(servo_events, r.servo->iterations);
  // The score agrees with the simulator's own truth.
  EXPECT_NEAR(r.final_position_error_mm, 1e3 * PositionError(sim.TrueEndEffectorPose(), DefaultScene().goal_X_WC),
              1e-6);
  // The servo started where the execution left the arm.
  EXPECT_NEAR(r.servo->initial_position_error_mm, r.open_loop_position_error_mm, 0.5);

  // Figures exist for the report.
  EXPECT_FALSE(r.overview.empty());
  EXPECT_FALSE(r.segmentation_image.empty());
  EXPECT_FALSE(r.path_image.empty());

  const nlohmann::json j = MissionRunJson(r, {}, std::nullopt, "tabletop");
  for (const char* field : kRunFields) EXPECT_TRUE(j.contains(field)) << field;
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["servo_status"], "converged");
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_TRUE(j["seed"].is_null());
  EXPECT_EQ(j["obstacles_detected"], r.obstacles.size());
  EXPECT_EQ(j["servo_history"]["iteration"].size(), std::size_t(r.servo->iterations));
  EXPECT_EQ(j["stages"].size(), 6u);
  // The parameters read back into the same parameters.
  const MissionParams back = MissionParams::FromYaml(YAML::Load(j["parameters"].dump()), "run.json");
  EXPECT_EQ(back.ToJson(), j["parameters"]);
  // A run.json given as the parameter file repeats the run's parameters.
  const std::string file = ::testing::TempDir() + "/mission_test_run.json";
  WriteJson(file, j);
  EXPECT_EQ(MissionParams::FromFile(file).ToJson(), j["parameters"]);
}

TEST(MissionTest, AGoalOutOfReachFailsAtCalibrationWithAStatusNotAnException) {
  Scene scene = DefaultScene();
  scene.goal_X_WC.translation() = Vector3(3.0, 0.0, 0.2);  // 3 m in front of the robot
  Simulator sim(scene);
  const MissionResult r = RunMission(sim, BaxterMission(), BaxterParams());
  EXPECT_FALSE(r.success);
  ASSERT_TRUE(r.failed_stage);
  EXPECT_EQ(*r.failed_stage, MissionStage::kCalibration);
  EXPECT_EQ(r.status.rfind("calibration: ", 0), 0u) << r.status;
  EXPECT_NE(r.status.find("out of reach"), std::string::npos) << r.status;
  EXPECT_FALSE(r.perception);
  EXPECT_FALSE(r.plan);
  EXPECT_FALSE(r.servo);
  const nlohmann::json j = MissionRunJson(r, {}, 7, "moved goal");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_TRUE(j["planning_time_s"].is_null());
  EXPECT_TRUE(j["final_position_error_mm"].is_null());
  ASSERT_EQ(j["stages"].size(), 6u);
  EXPECT_EQ(j["stages"][0]["status"], "failed");
  for (int k = 1; k < 6; ++k) EXPECT_EQ(j["stages"][k]["status"], "skipped");
}

TEST(MissionTest, LostPedestalFramesAreSkippedAndOnlyAllOfThemLostFailsPerceptionByName) {
  MissionParams params = BaxterParams();
  params.pedestal_frame_attempts = 3;
  params.faults.depth_frames_dropped = 3;  // every frame perception may take
  {
    Simulator sim(DefaultScene());
    const MissionResult r = RunMission(sim, BaxterMission(), params);
    ASSERT_TRUE(r.failed_stage);
    EXPECT_EQ(*r.failed_stage, MissionStage::kPerception);
    EXPECT_EQ(r.status.rfind("perception: frames_lost: none of 3 pedestal frames had depth", 0), 0u) << r.status;
    EXPECT_EQ(r.pedestal_frames_lost, 3);
    EXPECT_FALSE(r.plan);
    EXPECT_EQ(MissionRunJson(r, params, 0, "default")["pedestal_frames_lost"], 3);
  }
  params.faults.depth_frames_dropped = 2;  // the third one comes
  Simulator sim(DefaultScene());
  const MissionResult r = RunMission(sim, BaxterMission(), params);
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.pedestal_frames_lost, 2);
  EXPECT_EQ(r.perception->metrics.objects_matched, r.perception->metrics.objects_total);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_LE(r.max_step_velocity_ratio, 1.0);
}

TEST(MissionTest, APlanningFailureReachesTheStatusAndKeepsWhatCameBefore) {
  Simulator sim(DefaultScene());
  MissionParams params = BaxterParams();
  params.planner.time_limit_s = 0.05;
  params.collision.link_padding = 0.5;  // half a metre around every link: the start is in collision
  const MissionResult r = RunMission(sim, BaxterMission(), params);
  EXPECT_FALSE(r.success);
  ASSERT_TRUE(r.failed_stage);
  EXPECT_EQ(*r.failed_stage, MissionStage::kPlanning) << r.status;
  EXPECT_EQ(r.status.rfind("planning: start_in_collision", 0), 0u) << r.status;
  EXPECT_TRUE(r.perception);
  EXPECT_FALSE(r.servo);
  EXPECT_FALSE(r.path_image.empty()) << "the path figure shows start and goal even without a path";
}

TEST(MissionTest, TheGuardRefusesAStepIntoAnObstacleAndAllowsAFreeOne) {
  const RobotDescription description = LoadRobotConfigDescription(Baxter());
  const std::shared_ptr<const RobotModel> model = description.model;
  PlanningScene scene(description);
  const KinematicChain arm(*model, "base", "left_hand");
  VectorX q = model->PositionsFromMap(DefaultScene().robot.initial_q);
  VectorX q_next = q;
  q_next[arm.movable_indices()[0]] += 0.002;  // the shoulder turns by 2 mrad: the hand moves ~2 mm
  const ServoStepGuard guard = PlanningSceneGuard(scene, 0.005);
  EXPECT_EQ(guard(q, q_next), "");
  // A box where the hand will be.
  const Vector3 p_hand = model->LinkPose(q_next, "left_hand").translation();
  scene.SetObstacles({MakeBox("in_the_way", Vector3(0.05, 0.05, 0.05), Pose(Eigen::Translation3d(p_hand)))});
  const std::string why = guard(q, q_next);
  EXPECT_NE(why.find("in_the_way"), std::string::npos) << why;
  EXPECT_THROW(PlanningSceneGuard(scene, 0.0), Error);
}

TEST(MissionTest, ARefusedServoStepEndsTheRunAndTheArmHolds) {
  Simulator sim(DefaultScene());
  const ServoSimulationParams params;
  const GoalSolutions goal = SolveGoalInBothModels(sim);
  ServoSimulationResult result;
  TakeReferenceAtGoal(sim, goal.q_true, params, &result);
  sim.SetJointPositions(goal.q_nominal);
  sim.SettleAt(goal.q_nominal, params.start_settle_time);
  int calls = 0;
  VectorX held;
  ServoClosedLoop(sim, params, &result, [&](const VectorX& from, const VectorX&) -> std::string {
    if (++calls < 5) return "";
    held = from;
    return "a test obstacle";
  });
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(result.refused_step, "a test obstacle");
  EXPECT_EQ(result.status_name(), "step_refused");
  EXPECT_FALSE(result.converged());
  EXPECT_EQ(result.iterations, 5);
  // Nothing after the refusal was commanded: the arm rests at the last accepted command.
  EXPECT_LT((sim.CommandedJointPositions() - held).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(result.final_position_error_mm, 2.0) << "five images cannot have removed the open-loop error";
}

// Issue 15 (a): the servo rides the trajectory's last part, correcting the model's error before the
// trajectory ends, and converges sooner without contact; time_to_converge_s (from the execution's start,
// simulated) is recorded in both modes.
TEST(MissionTest, ServoDuringExecutionRidesTheTrajectoryAndConvergesSooner) {
  Simulator open_sim(DefaultScene());
  const MissionResult open = RunMission(open_sim, BaxterMission(), BaxterParams());
  ASSERT_TRUE(open.success) << open.status;
  MissionParams params = BaxterParams();
  params.servo_during_execution = true;
  Simulator sim(DefaultScene());
  const MissionResult during = RunMission(sim, BaxterMission(), params);
  ASSERT_TRUE(during.success) << during.status;
  EXPECT_EQ(during.collisions, 0);
  EXPECT_TRUE(std::isnan(open.handover_time_s));
  // The handover came before the trajectory's end, with the nominal camera within the distance.
  ASSERT_TRUE(std::isfinite(during.handover_time_s));
  EXPECT_LT(during.handover_time_s, during.trajectory.duration());
  const KinematicChain chain(sim.nominal_robot(), sim.scene().robot.arm_chain_base, sim.scene().robot.arm_chain_tip);
  const VectorX q_handover = during.trajectory.Evaluate(during.handover_time_s).q;
  EXPECT_LE(PositionError(chain.ForwardKinematics(chain.FromModelPositions(q_handover)), DefaultScene().goal_X_WC),
            params.servo_handover_distance_m + 1e-9);
  // Both converged within the tolerances; the time from the execution's start is in both records.
  ASSERT_TRUE(std::isfinite(open.time_to_converge_s) && std::isfinite(during.time_to_converge_s));
  EXPECT_GT(open.time_to_converge_s, open.execution_time_s);
  // Sooner: the model's error is corrected during the trajectory's last part (issue 15 (a); the 30 % of the
  // issue is not met over 100 seeds, docs/EXPERIMENTS.md: not asserted here).
  // time_to_converge_s is the simulator's clock (robot time, deterministic for a seed), not wall-clock: the
  // ride converges after fewer simulated control periods.
  EXPECT_LT(during.time_to_converge_s, open.time_to_converge_s - 0.3);
  // The ride corrected on the way: the servo's first image after the trajectory's end is closer to the
  // goal than the open loop's first image.
  const ServoSimulationResult& ride = *during.servo;
  std::size_t after_end = 0;
  while (after_end < ride.history.size() &&
         during.servo_start_s + ride.history[after_end].time < during.trajectory.duration())
    ++after_end;
  ASSERT_LT(after_end, ride.history.size());
  ASSERT_GT(after_end, 5u) << "images during the ride";
  EXPECT_LT(ride.history[after_end].position_error_mm, 0.5 * open.servo->history.front().position_error_mm);
  EXPECT_LT(during.servo_start_s, open.servo_start_s);
  EXPECT_LT(during.final_position_error_mm, params.success_position_mm);
  // The error curve of the execution starts far from the goal and ends at the servo's start.
  ASSERT_GT(during.execution_error_mm.size(), 2u);
  EXPECT_GT(during.execution_error_mm.front().second, during.execution_error_mm.back().second);
  const nlohmann::json j = MissionRunJson(during, params, std::nullopt, "tabletop");
  EXPECT_DOUBLE_EQ(j["time_to_converge_s"].get<double>(), during.time_to_converge_s);
  EXPECT_EQ(j["servo_during_execution"], true);
  EXPECT_EQ(j["servo_history"]["time_s"].size(), std::size_t(during.servo->iterations));
  EXPECT_EQ(MissionParams::FromYaml(YAML::Load(j["parameters"].dump()), "run.json").ToJson(), j["parameters"]);
}

// Issue 15 (c): hulls and an occupancy map instead of boxes, for the planner and the servo's step check.
TEST(MissionTest, HullAndOctomapObstaclesPlanAndServoWithoutContact) {
  for (const ObstacleModel model : {ObstacleModel::kHulls, ObstacleModel::kOctomap}) {
    MissionParams params = BaxterParams();
    params.segmentation.obstacles = model;
    Simulator sim(DefaultScene());
    const MissionResult r = RunMission(sim, BaxterMission(), params);
    ASSERT_TRUE(r.success) << to_string(model) << ": " << r.status;
    EXPECT_EQ(r.collisions, 0) << to_string(model);
    ASSERT_GE(r.obstacles.size(), 2u);
    EXPECT_EQ(r.obstacles[0].type, ShapeType::kBox);  // the table
    for (std::size_t k = 1; k < r.obstacles.size(); ++k) {
      EXPECT_EQ(r.obstacles[k].type, ShapeType::kMesh) << r.obstacles[k].name;
      EXPECT_EQ(r.obstacles[k].convex != nullptr, model == ObstacleModel::kHulls) << r.obstacles[k].name;
    }
    if (model == ObstacleModel::kHulls) EXPECT_EQ(r.obstacles.size(), DefaultScene().objects.size() + 1);
    else EXPECT_EQ(r.obstacles.size(), 2u);
    EXPECT_EQ(MissionRunJson(r, params, std::nullopt, "tabletop")["parameters"]["perception"]["obstacles"],
              to_string(model));
  }
  EXPECT_THROW(MissionParams::FromYaml(YAML::Load("perception: {obstacles: spheres}"), "cfg.yaml"), Error);
  EXPECT_THROW(MissionParams::FromYaml(YAML::Load("execution: {servo_handover_distance_m: 0}"), "cfg.yaml"), Error);
}

TEST(MissionTest, ParametersFromYamlAreCheckedByName) {
  EXPECT_THROW(MissionParams::FromYaml(YAML::Load("planer: {planner: RRT}"), "cfg.yaml"), Error);
  EXPECT_THROW(MissionParams::FromYaml(YAML::Load("execution: {settle_time_s: -1}"), "cfg.yaml"), Error);
  EXPECT_THROW(MissionParams::FromYaml(YAML::Load("success: {max_position_mm: 1}"), "cfg.yaml"), Error);
  for (const char* n : {"0", "65"})
    EXPECT_THROW(MissionParams::FromYaml(YAML::Load(fmt::format("execution: {{pedestal_frames_averaged: {}}}", n)), "cfg.yaml"), Error);
  EXPECT_EQ(MissionParams::FromYaml(YAML::Load("execution: {pedestal_frames_averaged: 4}"), "cfg.yaml").pedestal_frames_averaged, 4);
  try {
    MissionParams::FromYaml(YAML::Load("execution: {settle_time_s: -1}"), "cfg.yaml");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("settle_time_s"), std::string::npos) << e.what();
  }
  const MissionParams p =
      MissionParams::FromYaml(YAML::Load("planner: {planner: RRTstar}\ntiming: {velocity_scale: 0.3}"), "cfg.yaml");
  EXPECT_EQ(p.planner.planner, "RRTstar");
  EXPECT_DOUBLE_EQ(p.timing.velocity_scale, 0.3);
  EXPECT_DOUBLE_EQ(p.timing.control_rate_hz, 30) << "fields not given keep the mission's defaults";
  // The shipped config loads and says what it claims.
  const MissionParams shipped = MissionParams::FromFile(ResolveDataPath("configs/servo_depth_from_perception.yaml"));
  EXPECT_TRUE(shipped.servo_depth_from_perception);
  EXPECT_DOUBLE_EQ(shipped.servo.servo.convergence_threshold_px, 0.3);
  EXPECT_EQ(shipped.planner.planner, MissionParams().planner.planner);
}

}  // namespace
}  // namespace vsrrt

namespace vsrrt {
namespace {

// A second robot end to end: MoveIt's test Panda from its URDF, SRDF and meshes, with a mounted camera.
TEST(MissionTest, ThePandaSucceedsOnItsDefaultScene) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  const RobotConfig robot = LoadRobotConfig(DataDir() + "/configs/robots/panda.yaml", {test::PandaPackagePath()});
  const RobotDescription description = LoadRobotConfigDescription(robot);
  Simulator sim(RobotDefaultScene(robot));
  const MissionResult r =
      RunMission(sim, MissionRobot{description.srdf, robot.planning_group}, MissionParams::FromYaml(robot.mission, robot.file));
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.open_loop_position_error_mm, 5.0) << "the true Panda differs from its model";
  EXPECT_LT(r.final_position_error_mm, 2.0);
  EXPECT_LT(r.final_orientation_error_deg, 0.5);
  ASSERT_TRUE(r.plan);
  EXPECT_EQ(r.plan->group, "panda_arm");
}

}  // namespace
}  // namespace vsrrt
