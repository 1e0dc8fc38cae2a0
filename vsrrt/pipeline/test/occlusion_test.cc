// Issue 15 (d), servoing through occlusion, and the fault matrix's wrist faults: the occluder is a body
// in the MuJoCo scene (rendered, not an image edit), the servo holds while it hides the target and
// resumes when it has gone; all scored against the simulator's ground truth.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/test/expect_error.h"
#include "vsrrt/pipeline/faults.h"
#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/pipeline/simulated_robot.h"
#include "vsrrt/sim/scene_generator.h"

namespace vsrrt {
namespace {

const Scene& DefaultScene() {
  static const Scene scene = LoadScene(DefaultScenePath());
  return scene;
}

// A full occlusion: in from 0.5 s after the servo's first image, all of the view covered from 0.7 to
// 1.3 s, gone at 1.5 s.
FaultParams FullOcclusion() {
  FaultParams f;
  f.wrist_occluder.start_s = 0.5;
  f.wrist_occluder.duration_s = 1.0;
  f.wrist_occluder.transit_s = 0.2;
  f.wrist_occluder.coverage = 1.0;
  return f;
}

Scene WithSceneFaults(const Scene& scene, const FaultParams& faults) {
  Scene s = scene;
  ApplySceneFaults(faults, &s);
  return s;
}

// Calibration, the open loop (the nominal goal solution, settled) and the closed loop on a robot with
// `faults`, as RunServoInSimulation does without them.
ServoSimulationResult ServoWithFaults(Simulator& sim, const FaultParams& faults, const ServoSimulationParams& p) {
  const GoalSolutions goal = SolveGoalInBothModels(sim);
  ServoSimulationResult r;
  TakeReferenceAtGoal(sim, goal.q_true, p, &r);
  sim.SetJointPositions(goal.q_nominal);
  sim.SettleAt(goal.q_nominal, p.start_settle_time);
  SimulatedRobot robot(sim, faults);
  ServoClosedLoop(robot, p, &r);
  return r;
}

TEST(OcclusionTest, TheOccluderIsARenderedBodyThatPassesBetweenTheCameraAndTheTargetAndLeaves) {
  const FaultParams faults = FullOcclusion();
  Simulator sim(WithSceneFaults(DefaultScene(), faults));
  sim.SetJointPositions(SolveGoalInBothModels(sim).q_true);  // the true camera at the goal
  sim.Step(10);
  const int centre = sim.Intrinsics(SimCamera::kWrist).width / 2, middle = sim.Intrinsics(SimCamera::kWrist).height / 2;
  const float target_depth = sim.RenderDepth(SimCamera::kWrist, false).at(centre, middle);
  EXPECT_GT(target_depth, 0.2f) << "the goal looks down on the target from 25-35 cm";

  SimulatedRobot robot(sim, faults);
  robot.StartWristImages(1.0 / 30);
  const ImageU8 clear = robot.NextWristImage()->image;
  std::vector<ImageU8> images;  // image i at (i + 1) / 30 s after the clear one
  for (int i = 0; i < 60; ++i) {  // 2 s
    images.push_back(robot.NextWristImage()->image);
    if (i == 29) {
      // Fully in: the camera's centre ray ends on the occluder at its distance, the target behind it.
      // Its near face: distance_m (0.1) less half its 5 mm thickness.
      EXPECT_NEAR(sim.RenderDepth(SimCamera::kWrist, false).at(centre, middle), 0.1 - 0.0025, 0.0005);
      const std::optional<RayHit> hit = sim.CastRay(sim.TrueCameraPose(SimCamera::kWrist).translation(),
                                                    sim.TrueCameraPose(SimCamera::kWrist).linear().col(2),
                                                    sim.scene().robot.arm_chain_tip);
      ASSERT_TRUE(hit);
      EXPECT_EQ(hit->geom, "occluder");
    }
  }
  // Before it comes and after it left the picture is the clear one (the arm holds still); in between
  // it is not; it touched nothing.
  const auto differs = [&](const ImageU8& a) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) n += std::abs(int(a.data[i]) - int(clear.data[i])) > 30;
    return double(n) / double(a.data.size());
  };
  EXPECT_LT(differs(images[5]), 0.001) << "0.2 s: not there yet";
  EXPECT_GT(differs(images[29]), 0.5) << "1.0 s: all of the view covered";
  EXPECT_GT(differs(images[19]), 0.05) << "0.67 s: sliding in";
  EXPECT_LT(differs(images[55]), 0.001) << "1.87 s: gone";
  EXPECT_NEAR(sim.RenderDepth(SimCamera::kWrist, false).at(centre, middle), target_depth, 1e-3);
  EXPECT_TRUE(sim.CurrentRobotContacts().empty());
  EXPECT_EQ(sim.collision_monitor().num_contacts(), 0);
}

TEST(OcclusionTest, TheServoHoldsThroughAFullOcclusionResumesAndConvergesOnSeed0) {
  const FaultParams faults = FullOcclusion();
  Simulator sim(WithSceneFaults(GenerateScene(0, DefaultScene()), faults));
  ServoSimulationParams p;
  p.servo.occlusion_hold_s = 3.0;
  const ServoSimulationResult r = ServoWithFaults(sim, faults, p);

  // Hold: the images with too few matches come while the occluder covers the view, and the true
  // camera does not move while they do (a zero-velocity command).
  int first_held = -1, last_held = -1;
  for (std::size_t i = 0; i < r.history.size(); ++i)
    if (r.history[i].status == ServoStatus::kTooFewMatches) {
      if (first_held < 0) first_held = int(i);
      last_held = int(i);
      EXPECT_EQ(r.history[i].camera_twist.norm(), 0.0);
    }
  ASSERT_GE(first_held, 0) << "the occluder must have hidden the target";
  // history[].time is the image's simulated time since the servo's first image (deterministic, not the
  // wall clock): the held images lie inside the occluder's window of the fault, 0.5-1.5 s.
  EXPECT_GE(r.history[first_held].time, 0.5);
  EXPECT_LE(r.history[last_held].time, 1.5 + 1e-6);
  EXPECT_GE(last_held - first_held + 1, 10) << "covered 0.6 s: about 18 images";
  // The command stays where it was: the true arm settles onto it (its tracking lag, a few tenths of a
  // mm) within a few images and then stays still.
  for (int i = first_held + 1; i <= last_held; ++i) {
    EXPECT_EQ(r.history[i].status, ServoStatus::kTooFewMatches) << "one hold, image " << i;
    EXPECT_NEAR(r.history[i].position_error_mm, r.history[first_held].position_error_mm, 0.5) << "image " << i;
    if (i >= first_held + 8) {
      EXPECT_NEAR(r.history[i].position_error_mm, r.history[i - 1].position_error_mm, 0.01) << "image " << i;
    }
  }
  // Resume and converge: the servo moves again after the view cleared and ends on the goal.
  ASSERT_LT(last_held + 1, int(r.history.size()));
  EXPECT_EQ(r.history[last_held + 1].status, ServoStatus::kRunning);
  EXPECT_GT(r.history[last_held + 1].camera_twist.norm(), 0.0);
  EXPECT_EQ(r.status, ServoStatus::kConverged) << to_string(r.status);
  EXPECT_LT(r.final_position_error_mm, 2.0);
  EXPECT_LT(r.final_orientation_error_deg, 0.5);
  EXPECT_GT(r.history[first_held].position_error_mm, 2.0) << "the occlusion came before convergence";

  // Never diverged: the image error never grew past the first image's, the true error never past the
  // open loop's; no command jumped; nothing touched.
  const double first_error = r.history.front().mean_error_px;
  for (const ServoIterationRecord& h : r.history) {
    EXPECT_LE(h.mean_error_px, 1.05 * first_error) << "image " << h.iteration;
    EXPECT_LE(h.position_error_mm, 1.05 * r.initial_position_error_mm + 0.5) << "image " << h.iteration;
  }
  EXPECT_GT(r.max_step_velocity_ratio, 0.0);
  EXPECT_LE(r.max_step_velocity_ratio, 1.0);
  EXPECT_EQ(r.robot_contacts, 0) << r.contact_summary;
}

TEST(OcclusionTest, WithoutTheHoldAFullOcclusionEndsTheServoByNameAndTheArmStill) {
  const FaultParams faults = FullOcclusion();
  Simulator sim(WithSceneFaults(GenerateScene(0, DefaultScene()), faults));
  const ServoSimulationResult r = ServoWithFaults(sim, faults, {});  // occlusion_hold_s = 0: 3 images
  EXPECT_EQ(r.status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(r.history.back().status, ServoStatus::kTooFewMatches);
  EXPECT_GE(r.history.back().time, 0.5);
  EXPECT_LE(r.max_step_velocity_ratio, 1.0);
  EXPECT_EQ(r.robot_contacts, 0) << r.contact_summary;
}

TEST(OcclusionTest, AFlatTargetGivesNoFeaturesOfItsOwn) {
  FaultParams faults;
  faults.texture_less_target = true;
  const Scene textured = GenerateScene(0, DefaultScene());
  Simulator flat(WithSceneFaults(textured, faults)), normal(textured);
  ServoSimulationParams p;
  // The reference at the goal: the flat target's top gives (almost) no keypoints where the textured one gave many.
  const auto keypoints_on_target = [&](Simulator& sim) {
    ServoSimulationResult r;
    TakeReferenceAtGoal(sim, SolveGoalInBothModels(sim).q_true, p, &r);
    const ImageF& depth = r.reference.depth;
    const float target_top = depth.at(depth.width / 2, depth.height / 2);  // the goal looks at its top's centre
    int n = 0;
    for (const Keypoint& k : r.reference.features.keypoints)
      n += std::abs(depth.at(int(k.x), int(k.y)) - target_top) < 0.005f;
    return n;
  };
  const int on_flat = keypoints_on_target(flat), on_textured = keypoints_on_target(normal);
  EXPECT_GT(on_textured, 30);
  EXPECT_LT(on_flat, on_textured / 5) << on_flat << " vs " << on_textured;
}

TEST(OcclusionTest, LostPedestalFramesHaveNoDepthAndTheNextOneHas) {
  FaultParams faults;
  faults.depth_frames_dropped = 2;
  Simulator sim(DefaultScene());
  SimulatedRobot robot(sim, faults);
  for (int i = 0; i < 3; ++i) {
    const PedestalFrame frame = robot.CapturePedestalFrame();
    const auto finite = std::count_if(frame.depth.data.begin(), frame.depth.data.end(), [](float z) { return std::isfinite(z); });
    if (i < 2) EXPECT_EQ(finite, 0) << "frame " << i;
    else EXPECT_GT(std::size_t(finite), frame.depth.data.size() / 2) << "frame " << i;
  }
  // The occluder fault needs its body in the scene (ApplySceneFaults): a robot without it is refused.
  EXPECT_THROW_WITH(SimulatedRobot(sim, FullOcclusion()), "faults.wrist_occluder: the scene has no occluder");
}

}  // namespace
}  // namespace vsrrt
