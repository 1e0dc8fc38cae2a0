#include "vsrrt/pipeline/perception_simulation.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/frame_average.h"
#include "vsrrt/pipeline/robot_config.h"
#include "vsrrt/sim/scene_generator.h"

namespace vsrrt {
namespace {

// The default robot's perception parameters (configs/robots/baxter.yaml: its arms for the self-filter).
SegmentationParams BaxterSegmentation() {
  static const RobotConfig robot = LoadRobotConfig(DefaultRobotConfigPath());
  return SegmentationParams::FromYaml(robot.mission["perception"], robot.file);
}

const Scene& DefaultScene() {
  static const Scene scene = LoadScene(DefaultScenePath());
  return scene;
}

// Issue 3's accuracy targets in simulation.
void ExpectTargetsMet(const PerceptionSimulationResult& r) {
  const SegmentationMetrics& m = r.metrics;
  ASSERT_TRUE(r.segmentation.ok()) << to_string(r.segmentation.status) << ": " << r.segmentation.message;
  EXPECT_GE(m.objects_total, 3);
  EXPECT_EQ(m.objects_hidden, 0) << "the pedestal camera sees every object";
  EXPECT_EQ(m.objects_matched, m.objects_total) << r.MetricsJson().dump(1);
  EXPECT_GE(m.mean_iou, 0.8);
  EXPECT_GE(m.object_points_covered, 0.999);
  EXPECT_LE(m.arm_points_left, 0.005);
  EXPECT_EQ(m.robot_clusters, 0);
  EXPECT_EQ(r.obstacles_on_robot, 0);
  EXPECT_LT(m.table_normal_error_deg, 1.0);
  EXPECT_LT(m.table_height_error_mm, 5.0);
  EXPECT_GT(m.table_recall, 0.95);
}

// Robot points in the crop box above the table (what the self-filter has to remove), counted here.
int RobotPointsInReach(const PerceptionSimulationResult& r) {
  int n = 0;
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    const PointLabel l = r.segmentation.labels[i];
    n += r.truth.point_truth[i] == SegmentationGroundTruth::kRobot && l != PointLabel::kInvalid &&
         l != PointLabel::kCropped && l != PointLabel::kBelowTable;
  }
  return n;
}

TEST(PerceptionSimulationTest, TruthSceneMirrorsTheSimulator) {
  Simulator sim(DefaultScene());
  const SyntheticScene truth = SimulationTruthScene(sim);
  const auto objects = sim.Objects();
  ASSERT_EQ(truth.objects.size(), objects.size());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    EXPECT_EQ(truth.objects[k].name, objects[k].name);
    ASSERT_TRUE(truth.objects[k].box);
    EXPECT_LT((truth.objects[k].box->X_FB.translation() - objects[k].X_WO.translation()).norm(), 1e-9);
    EXPECT_EQ(truth.objects[k].yaw_free, objects[k].shape == ObjectShape::kCylinder);
  }
  EXPECT_NEAR(truth.table_top_point.z(), DefaultScene().table.top_z(), 1e-9);
  EXPECT_LT((truth.table_normal - Vector3::UnitZ()).norm(), 1e-9);
  int robot_shapes = 0;
  for (const auto& s : truth.shapes) robot_shapes += s.truth == SegmentationGroundTruth::kRobot;
  EXPECT_GT(robot_shapes, 20);
}

TEST(PerceptionSimulationTest, DefaultSceneMeetsTheTargetsWithAndWithoutTheArmInView) {
  Simulator sim(DefaultScene());
  Segmenter segmenter(BaxterSegmentation());
  const PerceptionSimulationResult neutral = SegmentInSimulation(sim, segmenter);
  ExpectTargetsMet(neutral);
  EXPECT_EQ(neutral.metrics.objects_total, 5);
  EXPECT_EQ(neutral.segmentation.objects.size(), 5u);

  const std::optional<VectorX> q = ArmOverTablePositions(sim);
  ASSERT_TRUE(q);
  sim.SetJointPositions(*q);
  const PerceptionSimulationResult over = SegmentInSimulation(sim, segmenter);
  ExpectTargetsMet(over);
  EXPECT_EQ(over.metrics.objects_total, 5);
  // The arm is in view and over the table: the self-filter has real work.
  EXPECT_GT(over.arm_points_reached, 5000);
  EXPECT_EQ(over.arm_points_reached, RobotPointsInReach(over));
  EXPECT_GT(over.segmentation.num_robot, 5000);
  EXPECT_LT((over.q - *q).norm(), 1e-9);
}

TEST(PerceptionSimulationTest, SeededScenesMeetTheTargets) {
  // Seeds whose true hand is furthest from the nominal model (5, 38: 4.7-5.6 cm at a finger tip)
  // and whose objects crowd each other (3, 15).
  for (std::uint64_t seed : {3u, 5u, 15u, 38u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Simulator sim(GenerateScene(seed, DefaultScene()));
    Segmenter segmenter(BaxterSegmentation());
    ExpectTargetsMet(SegmentInSimulation(sim, segmenter));
    const std::optional<VectorX> q = ArmOverTablePositions(sim);
    ASSERT_TRUE(q);
    sim.SetJointPositions(*q);
    const PerceptionSimulationResult over = SegmentInSimulation(sim, segmenter);
    ExpectTargetsMet(over);
    EXPECT_GT(over.arm_points_reached, 2000);
  }
}

TEST(PerceptionSimulationTest, WithoutTheSelfFilterTheArmBecomesAnObstacle) {
  // The scores are not vacuous: the arm over the table, unfiltered, leaves its points and a box on it.
  Simulator sim(DefaultScene());
  sim.SetJointPositions(*ArmOverTablePositions(sim));
  SegmentationParams params = BaxterSegmentation();
  params.self_filter.enabled = false;
  Segmenter segmenter(params);
  const PerceptionSimulationResult r = SegmentInSimulation(sim, segmenter);
  ASSERT_TRUE(r.segmentation.ok());
  EXPECT_GT(r.metrics.arm_points_left, 0.9);
  EXPECT_GE(r.metrics.robot_clusters, 1);
  EXPECT_GE(r.obstacles_on_robot, 1);
}

TEST(PerceptionSimulationTest, ACalibrationErrorMovesTheCloudNotTheTruth) {
  Scene scene = DefaultScene();
  scene.depth_camera.calibration_error = MakePose(Vector3(0, 0, 0.02));  // 2 cm along the optical axis
  Simulator sim(scene);
  Segmenter segmenter(BaxterSegmentation());
  const PerceptionSimulationResult r = SegmentInSimulation(sim, segmenter);
  ASSERT_TRUE(r.segmentation.ok());
  EXPECT_NEAR(PositionError(r.X_WC_reported, r.X_WC_true), 0.02, 1e-9);
  // Labels come from the true geometry: as many object points as without the error.
  Simulator exact(DefaultScene());
  const PerceptionSimulationResult e = SegmentInSimulation(exact, segmenter);
  int n = 0, n_exact = 0;
  for (int t : r.truth.point_truth) n += t >= 0;
  for (int t : e.truth.point_truth) n_exact += t >= 0;
  EXPECT_EQ(n, n_exact);
  // The reported table is off by the error's vertical part (the camera looks down at ~50 deg).
  const double vertical_mm = 1e3 * std::abs((r.X_WC_reported.translation() - r.X_WC_true.translation()).z());
  EXPECT_NEAR(r.metrics.table_height_error_mm, vertical_mm, 2.0);
  EXPECT_GT(r.metrics.table_height_error_mm, 5.0) << "a 2 cm calibration error is seen in the scores";
}

// Issue 15 (b) on MuJoCo's render: the error (30 mm, 3.0 deg) with the arms out of view, Baxter's
// robot config registering the torso, the column and the floor: the pose recovered within 3 mm / 0.3 deg
// of the simulator's true camera, and perception's targets met as without the error. Two seeded scenes too,
// with errors of 3 cm / 3 deg in other directions.
TEST(PerceptionSimulationTest, SelfCalibrationRecoversThePedestalCameraFromTheFixedLinksAndTheFloor) {
  SegmentationParams params = BaxterSegmentation();
  params.self_calibrate_camera = true;
  Segmenter segmenter(params);
  const auto check = [&](Scene scene, const Pose& error, const std::string& what) {
    scene.depth_camera.calibration_error = error;
    Simulator sim(scene);
    const PerceptionSimulationResult r = SegmentInSimulation(sim, segmenter);
    ASSERT_TRUE(r.calibration) << what;
    ASSERT_TRUE(r.calibration->ok()) << what << ": " << r.calibration->message;
    EXPECT_LT(1e3 * PositionError(r.X_WC_used, r.X_WC_true), 3.0) << what;
    EXPECT_LT(OrientationError(r.X_WC_used, r.X_WC_true) * 180 / M_PI, 0.3) << what;
    EXPECT_NEAR(1e3 * PositionError(r.X_WC_reported, r.X_WC_true), 1e3 * error.translation().norm(), 1e-6) << what;
    const nlohmann::json j = r.CalibrationJson();
    EXPECT_EQ(j["status"], "ok");
    EXPECT_LT(j["error_after_mm"].get<double>(), 3.0);
    EXPECT_GT(j["error_before_mm"].get<double>(), 29.0);
    ExpectTargetsMet(r);
  };
  check(DefaultScene(), MakePose(Vector3(0.02, -0.02, 0.01), Vector3(2, -2, 1) * M_PI / 180), "the issue's error");
  check(GenerateScene(3, DefaultScene()), MakePose(Vector3(-0.03, 0, 0), Vector3(0, 0, -3) * M_PI / 180), "seed 3");
  check(GenerateScene(8, DefaultScene()), MakePose(Vector3(0, 0.03, 0), Vector3(3, 0, 0) * M_PI / 180), "seed 8");
}

// With the depth camera's noise on (the fault depth_noise_scale: 1) one frame leaves the camera a few mm off
// about the column's axis (docs/EXPERIMENTS.md, issue 15 (b)); four frames of the still scene averaged
// (execution.pedestal_frames_averaged: 4) bring it within 3 mm / 0.3 deg, nearer than the single frame.
TEST(PerceptionSimulationTest, WithDepthNoiseFourAveragedFramesRecoverThePedestalCamera) {
  SegmentationParams params = BaxterSegmentation();
  params.self_calibrate_camera = true;
  Segmenter segmenter(params);
  Scene scene = DefaultScene();
  scene.depth_camera.calibration_error = MakePose(Vector3(0.02, -0.02, 0.01), Vector3(2, -2, 1) * M_PI / 180);
  scene.depth_camera.noise.enabled = true;
  Simulator sim(scene);
  std::vector<PedestalFrame> frames;
  for (int i = 0; i < 4; ++i) frames.push_back(CapturePedestalFrame(sim));
  const PerceptionSimulationResult one = SegmentPedestalFrame(frames.front(), segmenter, sim.nominal_robot());
  const PerceptionSimulationResult four = SegmentPedestalFrame(AverageDepthFrames(frames), segmenter, sim.nominal_robot());
  ASSERT_TRUE(one.calibration && one.calibration->ok());
  ASSERT_TRUE(four.calibration && four.calibration->ok()) << four.calibration->message;
  const double one_mm = 1e3 * PositionError(one.X_WC_used, one.X_WC_true);
  const double four_mm = 1e3 * PositionError(four.X_WC_used, four.X_WC_true);
  EXPECT_LT(four_mm, 3.0);
  EXPECT_LT(OrientationError(four.X_WC_used, four.X_WC_true) * 180 / M_PI, 0.3);
  EXPECT_LT(four_mm, one_mm) << "one frame: " << one_mm << " mm";
  ExpectTargetsMet(four);
}

TEST(PerceptionSimulationTest, ObstaclesOnTheRobotAreCounted) {
  Simulator sim(DefaultScene());
  const SyntheticScene truth = SimulationTruthScene(sim);
  const Pose X_WH = sim.true_robot().LinkPoses(sim.JointPositions())[*sim.true_robot().FindLink("left_hand")];
  Obstacle on_hand, far_away;
  on_hand.X_FB = X_WH;
  on_hand.size = Vector3::Constant(0.05);
  far_away.X_FB = MakePose(Vector3(0.8, 0.0, 0.2));
  far_away.size = Vector3::Constant(0.1);
  EXPECT_EQ(CountObstaclesOnRobot({on_hand, far_away}, truth, 0.01), 1);
  EXPECT_EQ(CountObstaclesOnRobot({far_away}, truth, 0.01), 0);
  EXPECT_THROW(CountObstaclesOnRobot({far_away}, truth, 0.0), Error);
}

TEST(PerceptionSimulationTest, BadOptionsThrow) {
  Simulator sim(DefaultScene());
  Segmenter segmenter(BaxterSegmentation());
  PerceptionSimulationOptions bad;
  bad.truth_margin = 0;
  try {
    SegmentInSimulation(sim, segmenter, bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("truth_margin"), std::string::npos) << e.what();
  }
  bad = {};
  bad.score.iou_threshold = 1.5;
  EXPECT_THROW(SegmentInSimulation(sim, segmenter, bad), Error);
}

}  // namespace
}  // namespace vsrrt
