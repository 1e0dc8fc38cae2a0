#include "vsrrt/robot/inverse_kinematics.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

using test::Baxter;

// Checks a result independently of the solver: FK of q against the target, and the limits.
void ExpectReaches(const KinematicChain& chain, const IkResult& r, const Pose& X_target, double tolerance = 1e-6) {
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  const Pose X = chain.ForwardKinematics(r.q);
  EXPECT_LT(PositionError(X, X_target), tolerance);
  EXPECT_LT(OrientationError(X, X_target), tolerance);
  EXPECT_TRUE(chain.WithinLimits(r.q));
  EXPECT_LE(r.position_error, IkOptions{}.position_tolerance);
  EXPECT_LE(r.orientation_error, IkOptions{}.orientation_tolerance);
}

int RoundTrips(const KinematicChain& chain, int samples, std::uint64_t seed, bool random_seed) {
  std::mt19937_64 rng(seed);
  int successes = 0;
  for (int s = 0; s < samples; ++s) {
    const Pose X_target = chain.ForwardKinematics(chain.RandomPosition(rng));
    const VectorX q_seed = random_seed ? chain.RandomPosition(rng) : test::LeftReady();
    const IkResult r = SolveIk(chain, X_target, q_seed);
    if (!r.ok()) continue;
    ++successes;
    ExpectReaches(chain, r, X_target);
  }
  return successes;
}

TEST(InverseKinematicsTest, RoundTripsFromTheReadyPose) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  const int n = 300;
  const int successes = RoundTrips(chain, n, 21, false);
  EXPECT_GE(successes, n * 99 / 100) << successes << " of " << n;
}

TEST(InverseKinematicsTest, RoundTripsFromRandomSeeds) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  const int n = 200;
  const int successes = RoundTrips(chain, n, 22, true);
  EXPECT_GE(successes, n * 99 / 100) << successes << " of " << n;
}

TEST(InverseKinematicsTest, RightArmAndGripperChainsRoundTrip) {
  for (const char* tip : {"right_hand_camera", "left_gripper"}) {
    const KinematicChain chain(Baxter(), "base", tip);
    const int n = 100;
    EXPECT_GE(RoundTrips(chain, n, 23, true), n * 99 / 100) << tip;
  }
}

TEST(InverseKinematicsTest, ReachesTableTopViewsFromTheReadyPose) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  for (double x : {0.6, 0.7, 0.8})
    for (double y : {0.0, 0.2, 0.4})
      for (double z : {-0.1, 0.05, 0.2}) {
        const Pose X_target = test::LookingDown(x, y, z);
        ExpectReaches(chain, SolveIk(chain, X_target, test::LeftReady()), X_target);
      }
}

TEST(InverseKinematicsTest, IsDeterministic) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  std::mt19937_64 rng(5);
  const Pose X_target = chain.ForwardKinematics(chain.RandomPosition(rng));
  const VectorX seed = chain.RandomPosition(rng);
  const IkResult a = SolveIk(chain, X_target, seed);
  const IkResult b = SolveIk(chain, X_target, seed);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(InverseKinematicsTest, ManyGivesDistinctSolutionsThatAllReach) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  const Pose X_target = test::LookingDown(0.7, 0.2, 0.05);
  IkOptions options;
  const IkManyResult many = SolveIkMany(chain, X_target, 6, options);
  ASSERT_EQ(many.status, IkStatus::kSuccess);
  ASSERT_EQ(many.solutions.size(), 6u);
  for (size_t a = 0; a < many.solutions.size(); ++a) {
    ExpectReaches(chain, many.solutions[a], X_target);
    for (size_t b = 0; b < a; ++b)
      EXPECT_GT((many.solutions[a].q - many.solutions[b].q).norm(), options.distinct_distance);
  }
  EXPECT_TRUE(SolveIkMany(chain, X_target, 0).solutions.empty());
}

TEST(InverseKinematicsTest, FailsRatherThanAnsweringWrong) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  // Far away: rejected before iterating.
  const IkResult far = SolveIk(chain, test::LookingDown(3, 0, 0), test::LeftReady());
  EXPECT_EQ(far.status, IkStatus::kOutOfReach);
  EXPECT_GT(far.position_error, 1.0);
  EXPECT_EQ(SolveIkMany(chain, test::LookingDown(3, 0, 0), 3).status, IkStatus::kOutOfReach);
  // Within the crude reach bound but beyond the arm's real reach: the iterations must fail.
  const Vector3 shoulder = chain.first_joint_position();
  Pose beyond = test::LookingDown(0, 0, 0);
  beyond.translation() = shoulder + Vector3(0.7, 0.7, 0.3).normalized() * (chain.reach() - 0.05);
  const IkResult no = SolveIk(chain, beyond, test::LeftReady());
  EXPECT_EQ(no.status, IkStatus::kNoSolution);
  EXPECT_GT(no.position_error, 1e-3);
  EXPECT_TRUE(chain.WithinLimits(no.q));
  EXPECT_EQ(no.attempts, IkOptions{}.max_restarts + 1);
  // Hard targets (inside the torso, behind the robot, at the shoulder): whatever the status, a
  // success must be a true solution.
  for (const Vector3& p : {Vector3(0, 0, 0.2), Vector3(-0.5, 0.3, 0.1), Vector3(shoulder)}) {
    Pose X = test::LookingDown(0, 0, 0);
    X.translation() = p;
    const IkResult r = SolveIk(chain, X, test::LeftReady());
    if (r.ok()) ExpectReaches(chain, r, X);
  }
}

TEST(InverseKinematicsTest, BadInputIsReportedAndMisuseThrows) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  Pose nan_pose = test::LookingDown(0.7, 0.2, 0.0);
  nan_pose.translation().x() = std::nan("");
  EXPECT_EQ(SolveIk(chain, nan_pose, test::LeftReady()).status, IkStatus::kInvalidInput);
  EXPECT_EQ(SolveIkMany(chain, nan_pose, 2).status, IkStatus::kInvalidInput);
  Pose sheared = test::LookingDown(0.7, 0.2, 0.0);
  sheared.linear()(0, 1) = 0.5;
  EXPECT_EQ(SolveIk(chain, sheared, test::LeftReady()).status, IkStatus::kInvalidInput);
  VectorX nan_seed = test::LeftReady();
  nan_seed[2] = std::nan("");
  EXPECT_EQ(SolveIk(chain, test::LookingDown(0.7, 0.2, 0.0), nan_seed).status, IkStatus::kInvalidInput);

  EXPECT_THROW(SolveIk(chain, test::LookingDown(0.7, 0.2, 0.0), VectorX::Zero(6)), Error);
  IkOptions bad;
  bad.position_tolerance = 0;
  EXPECT_THROW(SolveIk(chain, test::LookingDown(0.7, 0.2, 0.0), test::LeftReady(), bad), Error);
  EXPECT_THROW(SolveIkMany(chain, test::LookingDown(0.7, 0.2, 0.0), -1), Error);

  // A seed outside the limits is clamped, not rejected.
  const Pose X_target = test::LookingDown(0.7, 0.2, 0.0);
  ExpectReaches(chain, SolveIk(chain, X_target, VectorX::Constant(7, 5.0)), X_target);
}

TEST(InverseKinematicsTest, StatusNames) {
  EXPECT_EQ(to_string(IkStatus::kSuccess), "success");
  EXPECT_EQ(to_string(IkStatus::kNoSolution), "no solution");
  EXPECT_EQ(to_string(IkStatus::kOutOfReach), "out of reach");
  EXPECT_EQ(to_string(IkStatus::kInvalidInput), "invalid input");
}

}  // namespace
}  // namespace vsrrt
