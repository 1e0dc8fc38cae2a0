#include "vsrrt/pipeline/servo_simulation.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/sim/scene_generator.h"

namespace vsrrt {
namespace {

const Scene& DefaultScene() {
  static const Scene scene = LoadScene(DefaultScenePath());
  return scene;
}

// What every run must satisfy, whatever its status.
void ExpectSane(const ServoSimulationResult& r) {
  EXPECT_TRUE(r.within_joint_limits);
  EXPECT_GT(r.min_joint_limit_distance, -1e-6);
  EXPECT_EQ(int(r.history.size()), r.iterations);
  ASSERT_FALSE(r.frames.empty());
  EXPECT_EQ(r.frames.front().iteration, 1);
  EXPECT_EQ(r.frames.back().iteration, r.iterations);
  EXPECT_LT(r.reference_position_error_mm, 1e-3) << "the calibration must put the true camera at the goal";
  EXPECT_GT(r.robot_mask_pixels, 1000) << "the gripper fingers are in view and hidden";
  EXPECT_EQ(r.robot_contacts, 0) << r.contact_summary;
}

void ExpectConverged(const ServoSimulationResult& r) {
  EXPECT_EQ(r.status, ServoStatus::kConverged) << to_string(r.status);
  EXPECT_LE(r.iterations, 150);
  EXPECT_GT(r.initial_position_error_mm, 4.0) << "the open loop should leave an error to remove";
  EXPECT_LT(r.final_position_error_mm, 2.0);
  EXPECT_LT(r.final_orientation_error_deg, 0.5);
  EXPECT_LT(r.history.back().mean_error_px, 0.5);
}

TEST(ServoSimulationTest, DefaultSceneConvergesOntoTheGoal) {
  Simulator sim(DefaultScene());
  const ServoSimulationResult r = RunServoInSimulation(sim, {});
  ExpectSane(r);
  ExpectConverged(r);
  EXPECT_NEAR(r.control_period, 1.0 / 30, 0.002);
  // The true error shrinks along the way, not only at the end.
  const std::size_t mid = r.history.size() / 2;
  EXPECT_LT(r.history[mid].position_error_mm, 0.5 * r.history.front().position_error_mm);
}

TEST(ServoSimulationTest, SeededScenesConverge) {
  for (std::uint64_t seed : {3u, 15u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Simulator sim(GenerateScene(seed, DefaultScene()));
    const ServoSimulationResult r = RunServoInSimulation(sim, {});
    ExpectSane(r);
    ExpectConverged(r);
  }
}

TEST(ServoSimulationTest, TooFewMatchesIsAStatusAndTheArmHoldsStill) {
  Simulator sim(DefaultScene());
  ServoSimulationParams p;
  p.servo.matching.min_matches = 100000;  // more than any image can give
  p.servo.too_few_matches_patience = 3;
  const ServoSimulationResult r = RunServoInSimulation(sim, p);
  ExpectSane(r);
  EXPECT_EQ(r.status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(r.iterations, 3);
  for (const ServoIterationRecord& h : r.history) {
    EXPECT_EQ(h.status, ServoStatus::kTooFewMatches);
    EXPECT_EQ(h.camera_twist.norm(), 0.0);
  }
  // No motion: the arm is where the open loop left it.
  EXPECT_LT((r.q_final - r.q_start).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(r.final_position_error_mm, r.initial_position_error_mm, 0.05);
}

TEST(ServoSimulationTest, RatioOneConvergesOrStopsDivergingInsideTheLimits) {
  Simulator sim(DefaultScene());
  ServoSimulationParams p;
  p.servo.matching.ratio = 1.0;
  const ServoSimulationResult r = RunServoInSimulation(sim, p);
  ExpectSane(r);
  EXPECT_TRUE(r.status == ServoStatus::kConverged || r.status == ServoStatus::kDiverging) << to_string(r.status);
  if (r.status == ServoStatus::kConverged) {
    EXPECT_LT(r.final_position_error_mm, 2.0);
    EXPECT_LT(r.final_orientation_error_deg, 0.5);
  }
}

TEST(ServoSimulationTest, ParametersLoadFromYamlAndBadOnesAreNamed) {
  const ServoSimulationParams p = ServoSimulationParams::FromYaml(
      YAML::Load("servo: {gain: 1.5, matching: {ratio: 0.6}}\nrobot_mask_margin_px: 4\nmask_robot: false"), "run.yaml");
  EXPECT_EQ(p.servo.gain, 1.5);
  EXPECT_EQ(p.servo.matching.ratio, 0.6);
  EXPECT_EQ(p.robot_mask_margin_px, 4);
  EXPECT_FALSE(p.mask_robot);
  EXPECT_EQ(ServoSimulationParams::FromYaml(YAML::Load(p.ToJson().dump()), "round trip").ToJson(), p.ToJson());
  try {
    ServoSimulationParams::FromYaml(YAML::Load("servo: {gain: 0}"), "run.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("run.yaml: servo"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gain = 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ServoSimulationParams::FromYaml(YAML::Load("max_frames_kept: 2"), "run.yaml"), Error);
  EXPECT_THROW(ServoSimulationParams::FromYaml(YAML::Load("frames: 2"), "run.yaml"), Error);
}

}  // namespace
}  // namespace vsrrt
