#include "vsrrt/servo/ibvs_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_error.h"
#include "vsrrt/servo/test/plane_scene.h"

namespace vsrrt {
namespace {

constexpr double kDeg = M_PI / 180;

const RobotModel& Nominal() {
  static const RobotModel model = RobotModel::FromUrdfFile(VSRRT_BAXTER_URDF);
  return model;
}

// The "true" robot of the tests: the nominal one with the default kinematic error.
const RobotModel& Truth() {
  static const RobotModel model = ApplyKinematicError(Nominal(), DefaultKinematicError());
  return model;
}

// Straight down at (x, y) from `height` above the plane (image top towards +x of the world).
Pose LookingDown(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  X.translation() = Vector3(x, y, z);
  return X;
}

VectorX ReadyPose() {
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  return q;
}

// A kinematic world: the true arm tracks every command exactly; the camera sees a textured plane.
struct PlaneWorld {
  KinematicChain nominal{Nominal(), "base", "left_hand_camera"};
  KinematicChain truth{Truth(), "base", "left_hand_camera"};
  test::TexturedPlane plane = test::MakeTexturedPlane(7);
  CameraIntrinsics K = test::WristIntrinsics();
  Pose X_goal = LookingDown(0.65, 0.2, -0.19 + 0.3);
  VectorX q_goal_true, q_start;

  PlaneWorld() {
    const IkResult nominal_ik = SolveIk(nominal, X_goal, ReadyPose());
    EXPECT_TRUE(nominal_ik.ok());
    q_start = nominal_ik.q;  // open loop: the nominal solution run on the true arm
    const IkResult true_ik = SolveIk(truth, X_goal, q_start);
    EXPECT_TRUE(true_ik.ok());
    q_goal_true = true_ik.q;
  }
  ImageU8 See(const VectorX& q) const { return test::RenderPlane(plane, truth.ForwardKinematics(q), K); }
  ServoReference Reference(const ServoParams& p) const {
    return MakeServoReference(See(q_goal_true), K, p.features);
  }
};

struct LoopOutcome {
  ServoStep last;
  int steps = 0;
  double position_error = 0, orientation_error = 0;
  bool always_within_limits = true;
  double largest_joint_step = 0;
};

LoopOutcome RunLoop(const PlaneWorld& world, IbvsController& controller, VectorX q, int max_steps = 400) {
  LoopOutcome out;
  for (int k = 0; k < max_steps; ++k) {
    out.last = controller.Step(world.See(q), q);
    ++out.steps;
    out.largest_joint_step = std::max(out.largest_joint_step, (out.last.q_command - q).cwiseAbs().maxCoeff());
    q = out.last.q_command;
    if (!world.nominal.WithinLimits(q)) out.always_within_limits = false;
    if (out.last.finished) break;
  }
  const Pose X = world.truth.ForwardKinematics(q);
  out.position_error = PositionError(X, world.X_goal);
  out.orientation_error = OrientationError(X, world.X_goal);
  return out;
}

TEST(IbvsControllerTest, StatusNames) {
  EXPECT_EQ(to_string(ServoStatus::kRunning), "running");
  EXPECT_EQ(to_string(ServoStatus::kConverged), "converged");
  EXPECT_EQ(to_string(ServoStatus::kTooFewMatches), "too_few_matches");
  EXPECT_EQ(to_string(ServoStatus::kDiverging), "diverging");
  EXPECT_EQ(to_string(ServoStatus::kIterationLimit), "iteration_limit");
}

TEST(IbvsControllerTest, ConvergesOnThePlaneAgainstGroundTruth) {
  const PlaneWorld world;
  const Pose X_start = world.truth.ForwardKinematics(world.q_start);
  ASSERT_GT(PositionError(X_start, world.X_goal), 0.005);  // the open loop leaves a real error
  const ServoParams params;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const LoopOutcome out = RunLoop(world, controller, world.q_start);
  EXPECT_EQ(out.last.status, ServoStatus::kConverged) << to_string(out.last.status);
  EXPECT_TRUE(out.last.finished);
  EXPECT_LE(out.steps, 150);
  EXPECT_LT(out.position_error, 0.002);
  EXPECT_LT(out.orientation_error, 0.5 * kDeg);
  EXPECT_TRUE(out.always_within_limits);
  EXPECT_LT(out.last.mean_error_px, params.convergence_threshold_px);
}

TEST(IbvsControllerTest, EveryInteractionMatrixAndTheAdaptiveGainConverge) {
  const PlaneWorld world;
  for (InteractionMatrixType type :
       {InteractionMatrixType::kDesired, InteractionMatrixType::kCurrent, InteractionMatrixType::kMean}) {
    for (bool adaptive : {false, true}) {
      SCOPED_TRACE(to_string(type) + (adaptive ? " adaptive" : " constant"));
      ServoParams params;
      params.interaction = type;
      params.adaptive_gain = adaptive;
      IbvsController controller(world.Reference(params), world.nominal, params);
      const LoopOutcome out = RunLoop(world, controller, world.q_start);
      EXPECT_EQ(out.last.status, ServoStatus::kConverged) << to_string(out.last.status);
      EXPECT_LT(out.position_error, 0.002);
      EXPECT_LT(out.orientation_error, 0.5 * kDeg);
    }
  }
}

TEST(IbvsControllerTest, TheErrorDecreasesAndTheFirstMotionIsTowardsTheGoal) {
  const PlaneWorld world;
  const ServoParams params;
  IbvsController controller(world.Reference(params), world.nominal, params);
  VectorX q = world.q_start;
  const ServoStep first = controller.Step(world.See(q), q);
  ASSERT_EQ(first.status, ServoStatus::kRunning);
  EXPECT_GT(first.matches, 50);
  const double d0 = PositionError(world.truth.ForwardKinematics(q), world.X_goal);
  q = first.q_command;
  for (int k = 0; k < 10; ++k) q = controller.Step(world.See(q), q).q_command;
  const ServoStep later = controller.Step(world.See(q), q);
  EXPECT_LT(later.mean_error_px, 0.8 * first.mean_error_px);
  EXPECT_LT(PositionError(world.truth.ForwardKinematics(q), world.X_goal), d0);
}

TEST(IbvsControllerTest, TooFewMatchesHoldsStillThenStops) {
  const PlaneWorld world;
  ServoParams params;
  params.too_few_matches_patience = 3;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const ImageU8 blank(640, 400, 3, 90);  // nothing to match
  const VectorX q = world.q_start;
  controller.Reset(q);
  for (int k = 1; k <= 3; ++k) {
    const ServoStep step = controller.Step(blank, q);
    EXPECT_EQ(step.status, ServoStatus::kTooFewMatches);
    EXPECT_EQ(step.finished, k == 3);
    EXPECT_EQ(step.matches, 0);
    EXPECT_EQ(step.q_command, q) << "the arm must hold still";
    EXPECT_EQ(step.motion.q_dot.norm(), 0.0);
  }
  EXPECT_TRUE(controller.finished());
  // Finished: later images change nothing until Reset.
  const ServoStep after = controller.Step(world.See(q), q);
  EXPECT_EQ(after.status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(after.q_command, q);
  controller.Reset(q);
  EXPECT_EQ(controller.Step(world.See(q), q).status, ServoStatus::kRunning);
}

TEST(IbvsControllerTest, ATransientLossOfMatchesResumes) {
  const PlaneWorld world;
  ServoParams params;
  params.too_few_matches_patience = 3;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const VectorX q = world.q_start;
  EXPECT_EQ(controller.Step(ImageU8(640, 400, 3, 90), q).status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(controller.Step(world.See(q), q).status, ServoStatus::kRunning);
  EXPECT_FALSE(controller.finished());
}

// The image with its columns [0, x_end) painted grey: an object between the camera and the plane.
ImageU8 Covered(ImageU8 image, int x_end) {
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < x_end; ++u)
      for (int c = 0; c < image.channels; ++c) image.at(u, v, c) = 90;
  return image;
}

TEST(IbvsControllerTest, ThroughAnOcclusionItServoesOnWhatIsSeenHoldsWhileNothingIsAndResumes) {
  const PlaneWorld world;
  ServoParams params;
  params.occlusion_hold_s = 1.0;  // 30 images at 30 Hz
  ASSERT_EQ(TooFewMatchesPatience(params), 30);
  // Without the occlusion it converges in n images; the limit leaves 10 more, fewer than the hold.
  int n = 0;
  {
    IbvsController clear(world.Reference(params), world.nominal, params);
    const LoopOutcome out = RunLoop(world, clear, world.q_start);
    ASSERT_EQ(out.last.status, ServoStatus::kConverged);
    n = out.steps;
  }
  params.max_iterations = n + 10;
  IbvsController controller(world.Reference(params), world.nominal, params);
  VectorX q = world.q_start;
  const ServoStep full = controller.Step(world.See(q), q);
  ASSERT_EQ(full.status, ServoStatus::kRunning);
  q = full.q_command;

  // Half the view covered: it goes on with the features still seen, towards the goal.
  const double before = PositionError(world.truth.ForwardKinematics(q), world.X_goal);
  for (int k = 0; k < 5; ++k) {
    const ServoStep half = controller.Step(Covered(world.See(q), 320), q);
    ASSERT_EQ(half.status, ServoStatus::kRunning) << "image " << k;
    EXPECT_LT(half.inliers, 0.7 * full.inliers);
    EXPECT_GE(half.inliers, params.matching.min_matches);
    q = half.q_command;
  }
  EXPECT_LT(PositionError(world.truth.ForwardKinematics(q), world.X_goal), before);

  // All of it covered for 29 images (one fewer than the hold): the arm holds, the run goes on.
  for (int k = 0; k < 29; ++k) {
    const ServoStep held = controller.Step(Covered(world.See(q), 640), q);
    ASSERT_EQ(held.status, ServoStatus::kTooFewMatches) << "image " << k;
    ASSERT_FALSE(held.finished) << "image " << k;
    EXPECT_EQ(held.q_command, q);
    EXPECT_EQ(held.motion.q_dot.norm(), 0.0);
    EXPECT_EQ(held.camera_twist.norm(), 0.0);
  }
  // Cleared: it resumes and converges; the held images did not count towards max_iterations.
  const LoopOutcome out = RunLoop(world, controller, q);
  EXPECT_EQ(out.last.status, ServoStatus::kConverged) << to_string(out.last.status);
  EXPECT_GT(controller.iterations(), params.max_iterations);
  EXPECT_LT(out.position_error, 0.002);
  EXPECT_LT(out.orientation_error, 0.5 * kDeg);

  // The 30th image in a row without the target ends the run by name, holding still.
  IbvsController again(world.Reference(params), world.nominal, params);
  again.Reset(world.q_start);
  ServoStep step;
  for (int k = 0; k < 30; ++k) {
    step = again.Step(Covered(world.See(world.q_start), 640), world.q_start);
    ASSERT_EQ(step.finished, k == 29) << "image " << k;
  }
  EXPECT_EQ(step.status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(step.q_command, world.q_start);
}

TEST(IbvsControllerTest, WithoutAnOcclusionHoldHeldImagesCountTowardsTheLimit) {
  const PlaneWorld world;
  ServoParams params;
  params.too_few_matches_patience = 5;
  params.max_iterations = 6;
  ASSERT_EQ(TooFewMatchesPatience(params), 5);
  IbvsController controller(world.Reference(params), world.nominal, params);
  VectorX q = world.q_start;
  for (int k = 0; k < 4; ++k) EXPECT_EQ(controller.Step(Covered(world.See(q), 640), q).status, ServoStatus::kTooFewMatches);
  EXPECT_EQ(controller.Step(world.See(q), q).status, ServoStatus::kRunning);
  EXPECT_EQ(controller.Step(world.See(q), q).status, ServoStatus::kIterationLimit);
}

TEST(IbvsControllerTest, AnErrorThatKeepsGrowingStopsWithDiverging) {
  // The world ignores the commands and drifts the arm away from the goal: the error grows image after
  // image, and after divergence_patience images above divergence_growth x the best, the servo stops.
  const PlaneWorld world;
  ServoParams params;
  params.divergence_patience = 5;
  IbvsController controller(world.Reference(params), world.nominal, params);
  VectorX q = world.q_start;
  const VectorX drift = 0.004 * (world.q_start - world.q_goal_true).normalized();
  ServoStep step;
  int k = 0;
  for (; k < 100; ++k) {
    step = controller.Step(world.See(q), q);
    if (step.finished) break;
    q += drift;  // not the command
  }
  EXPECT_EQ(step.status, ServoStatus::kDiverging) << to_string(step.status) << " after " << k << " images";
  EXPECT_TRUE(step.finished);
  EXPECT_EQ(step.q_command, controller.q_command()) << "diverging holds the last command";
  EXPECT_EQ(step.motion.q_dot.norm(), 0.0);
}

TEST(IbvsControllerTest, AnErrorThatBlowsUpStopsAtOnce) {
  const PlaneWorld world;
  ServoParams params;
  params.divergence_blowup = 2.0;
  IbvsController controller(world.Reference(params), world.nominal, params);
  VectorX q = world.q_start;
  ASSERT_EQ(controller.Step(world.See(q), q).status, ServoStatus::kRunning);
  // Jump three times as far from the goal.
  q = world.q_goal_true + 3.0 * (world.q_start - world.q_goal_true);
  const ServoStep step = controller.Step(world.See(q), q);
  EXPECT_EQ(step.status, ServoStatus::kDiverging) << to_string(step.status) << " at " << step.mean_error_px << " px";
  EXPECT_EQ(step.iteration, 2);
}

TEST(IbvsControllerTest, TheIterationLimitIsAStatus) {
  const PlaneWorld world;
  ServoParams params;
  params.max_iterations = 5;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const LoopOutcome out = RunLoop(world, controller, world.q_start);
  EXPECT_EQ(out.last.status, ServoStatus::kIterationLimit) << to_string(out.last.status);
  EXPECT_EQ(out.steps, 5);
  EXPECT_EQ(controller.iterations(), 5);
}

TEST(IbvsControllerTest, RatioOneDoesNotFlail) {
  // Every nearest neighbour kept (no ratio test): converge, or stop with kDiverging; never leave the limits.
  const PlaneWorld world;
  ServoParams params;
  params.matching.ratio = 1.0;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const LoopOutcome out = RunLoop(world, controller, world.q_start);
  EXPECT_TRUE(out.last.status == ServoStatus::kConverged || out.last.status == ServoStatus::kDiverging)
      << to_string(out.last.status);
  EXPECT_TRUE(out.always_within_limits);
  // A step is bounded by the joint velocity limits over one period.
  EXPECT_LE(out.largest_joint_step, params.joint_velocity_fraction * 4.0 * params.control_period + 1e-9);
}

TEST(IbvsControllerTest, JointLimitsAreNeverCrossed) {
  // The reference is taken with w2 exactly at its upper limit; the start is 0.05 rad below it. The
  // servo drives w2 up but must stop joint_limit_margin short of the limit.
  const PlaneWorld world;
  const ServoParams params;
  const int j = 6;  // left_w2
  const double upper = world.nominal.upper()[j];
  VectorX q_ref = world.q_goal_true;
  q_ref[j] = upper;
  VectorX q = q_ref;
  q[j] = upper - 0.05;
  IbvsController controller(MakeServoReference(world.See(q_ref), world.K, params.features), world.nominal, params);
  double highest = q[j];
  for (int k = 0; k < 150; ++k) {
    const ServoStep step = controller.Step(world.See(q), q);
    ASSERT_TRUE(world.nominal.WithinLimits(step.q_command)) << "iteration " << k;
    q = step.q_command;
    highest = std::max(highest, q[j]);
    if (step.finished) break;
  }
  EXPECT_LE(highest, upper - params.joint_limit_margin + 1e-12);
  EXPECT_GT(highest, upper - 0.02) << "w2 should have moved towards its limit";
}

TEST(IbvsControllerTest, BadInputIsAClearError) {
  const PlaneWorld world;
  const ServoParams params;
  IbvsController controller(world.Reference(params), world.nominal, params);
  const VectorX q = world.q_start;
  // Wrong size, wrong channels.
  try {
    controller.Step(ImageU8(320, 200, 3), q);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("320x200"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x400"), std::string::npos) << e.what();
  }
  EXPECT_THROW(controller.Step(ImageU8(640, 400, 2), q), Error);
  EXPECT_THROW(controller.Step(ImageU8(), q), Error);
  // NaN joint values name the joint.
  VectorX bad = q;
  bad[3] = NAN;
  try {
    controller.Step(world.See(q), bad);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_e1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(controller.Step(world.See(q), VectorX::Zero(6)), Error);
  EXPECT_THROW(controller.Reset(bad), Error);
  // A reference that does not fit its intrinsics, intrinsics that make no sense, no reference image.
  ServoReference r = world.Reference(params);
  r.intrinsics.width = 320;
  EXPECT_THROW(IbvsController(r, world.nominal, params), Error);
  r = world.Reference(params);
  r.intrinsics.fx = 0;
  EXPECT_THROW(IbvsController(r, world.nominal, params), Error);
  r = world.Reference(params);
  r.image = ImageU8();
  EXPECT_THROW(IbvsController(r, world.nominal, params), Error);
  ServoParams bad_params;
  bad_params.gain = -1;
  EXPECT_THROW(IbvsController(world.Reference(params), world.nominal, bad_params), Error);
}

TEST(IbvsControllerTest, TheReferenceIsRedescribedWithTheControllersParameters) {
  const PlaneWorld world;
  ServoParams orb;
  orb.features.detector = "orb";
  // Reference described with SURF, controller with ORB: descriptors must agree with the live ones.
  IbvsController controller(world.Reference(ServoParams()), world.nominal, orb);
  EXPECT_EQ(controller.reference().features.detector, "orb");
  EXPECT_TRUE(controller.reference().features.binary());
  const ServoStep step = controller.Step(world.See(world.q_start), world.q_start);
  EXPECT_EQ(step.status, ServoStatus::kRunning);
}

TEST(IbvsControllerTest, PerPointDepthFromTheReferenceConverges) {
  const PlaneWorld world;
  ServoParams params;
  params.depth_source = DepthSource::kReferenceDepth;
  params.desired_depth = 1.0;  // a bad constant: the depth image must be what is used
  ImageF depth(640, 400, 1, 0.3f);
  ServoReference reference = MakeServoReference(world.See(world.q_goal_true), world.K, params.features, {}, depth);
  IbvsController controller(std::move(reference), world.nominal, params);
  const LoopOutcome out = RunLoop(world, controller, world.q_start);
  EXPECT_EQ(out.last.status, ServoStatus::kConverged) << to_string(out.last.status);
  EXPECT_LT(out.position_error, 0.002);
}


// Issue 15 (a): a moving target is the reference seen from the desired camera. Live camera 2 cm / 1 cm / 3 cm
// and 2 deg away from the goal: with the target at the live camera itself there is nothing to correct.
TEST(IbvsControllerTest, AMovingTargetIsTheReferenceSeenFromTheDesiredCamera) {
  const PlaneWorld world;
  const ServoParams params;  // desired_depth 0.3 m: the plane's true depth at the goal
  IbvsController controller(world.Reference(params), world.nominal, params);
  Pose X_live = world.X_goal;
  X_live.translation() += Vector3(0.02, -0.01, 0.03);
  X_live.linear() = X_live.linear() * Eigen::AngleAxisd(2 * kDeg, Vector3::UnitY()).toRotationMatrix();
  const ImageU8 live = test::RenderPlane(world.plane, X_live, world.K);
  controller.Reset(world.q_goal_true);
  const ServoStep still = controller.Step(live, world.q_goal_true);
  ASSERT_EQ(still.status, ServoStatus::kRunning);
  EXPECT_GT(still.mean_error_px, 20);  // against the reference view: far
  controller.Reset(world.q_goal_true);
  controller.SetMovingTarget(X_live.inverse() * world.X_goal);
  EXPECT_TRUE(controller.moving_target());
  const ServoStep moving = controller.Step(live, world.q_goal_true);
  ASSERT_EQ(moving.status, ServoStatus::kRunning) << "a moving target never converges";
  EXPECT_LT(moving.mean_error_px, 1.0);  // the desired view is the live one (keypoint jitter under a 10 % scale change)
  EXPECT_LT(moving.camera_twist.head<3>().norm(), 0.05 * still.camera_twist.head<3>().norm());
  ASSERT_EQ(moving.desired_px.size(), moving.current_px.size());
  controller.ClearMovingTarget();
  EXPECT_FALSE(controller.moving_target());
  EXPECT_NEAR(controller.Step(live, world.q_goal_true).mean_error_px, still.mean_error_px, 0.5);
  EXPECT_THROW(controller.SetMovingTarget(Pose(Eigen::Matrix4d::Constant(NAN))), Error);
  // Reset ends a ride.
  controller.SetMovingTarget(X_live.inverse() * world.X_goal);
  controller.Reset(world.q_goal_true);
  EXPECT_FALSE(controller.moving_target());
}

// A ride's images are the trajectory's time: they do not count towards max_iterations.
TEST(IbvsControllerTest, ARidesImagesDoNotCountTowardsTheIterationLimit) {
  const PlaneWorld world;
  ServoParams params;
  params.max_iterations = 3;
  IbvsController controller(world.Reference(params), world.nominal, params);
  controller.Reset(world.q_start);
  controller.SetMovingTarget(Pose::Identity());  // the target at the reference: a ride that stands still
  for (int k = 0; k < 6; ++k) {
    const ServoStep step = controller.Step(world.See(world.q_start), world.q_start);
    ASSERT_FALSE(step.finished) << "image " << k + 1 << ": " << to_string(step.status);
  }
  controller.ClearMovingTarget();
  ServoStep step;
  int after = 0;
  do {
    step = controller.Step(world.See(world.q_start), world.q_start);
    ++after;
  } while (!step.finished && after < 10);
  EXPECT_EQ(step.status, ServoStatus::kIterationLimit) << to_string(step.status);
  EXPECT_EQ(after, params.max_iterations);
}

// Riding a trajectory: the nominal path from 5 cm above the goal down to the nominal goal solution, the
// correction added to it. The target moves with the trajectory, so the kinematic error is corrected while
// the arm is still moving, and the run converges at the goal once the target stops.
TEST(IbvsControllerTest, RidingATrajectoryCorrectsTheKinematicErrorOnTheWay) {
  const PlaneWorld world;
  const ServoParams params;
  IbvsController controller(world.Reference(params), world.nominal, params);
  Pose X_above = world.X_goal;
  X_above.translation().z() += 0.05;
  const IkResult above = SolveIk(world.nominal, X_above, world.q_start);
  ASSERT_TRUE(above.ok());
  const int ride_steps = 30;  // 1 s at 30 Hz
  const auto q_ff = [&](int k) {
    const double s = std::min(1.0, double(k) / ride_steps);
    return VectorX(above.q + s * (world.q_start - above.q));
  };
  VectorX q = q_ff(0);
  controller.Reset(q);
  double error_at_the_end = -1;
  ServoStep step;
  for (int k = 0; k < 400; ++k) {
    if (k < ride_steps) {
      const VectorX correction = controller.q_command() - q_ff(k);
      controller.SetMovingTarget(world.nominal.ForwardKinematics(q - correction).inverse() * world.X_goal);
    } else {
      if (k == ride_steps) error_at_the_end = PositionError(world.truth.ForwardKinematics(q), world.X_goal);
      controller.ClearMovingTarget();
    }
    step = controller.Step(world.See(q), q);
    if (step.finished) break;
    if (k < ride_steps) {
      EXPECT_NE(step.status, ServoStatus::kConverged);
      controller.AdvanceCommand(q_ff(k + 1) - q_ff(k));
    }
    q = controller.q_command();  // the kinematic world tracks every command exactly
  }
  EXPECT_EQ(step.status, ServoStatus::kConverged) << to_string(step.status);
  const double open_loop_error = PositionError(world.truth.ForwardKinematics(world.q_start), world.X_goal);
  ASSERT_GT(open_loop_error, 0.005);
  EXPECT_LT(error_at_the_end, 0.5 * open_loop_error) << "corrected on the way, not only after";
  EXPECT_LT(PositionError(world.truth.ForwardKinematics(q), world.X_goal), 0.002);
  EXPECT_LT(OrientationError(world.truth.ForwardKinematics(q), world.X_goal), 0.5 * kDeg);
}

}  // namespace
}  // namespace vsrrt
