#include "vsrrt/servo/joint_motion.h"

#include <cmath>
#include <random>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

const RobotModel& Baxter() {
  static const RobotModel model = RobotModel::FromUrdfFile(VSRRT_BAXTER_URDF);
  return model;
}

VectorX Ready() {
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  return q;
}

// Pose after moving with a constant twist [v; w] (v of the frame's origin, both in the outer frame) for dt.
Pose Integrate(const Pose& X, const Vector6& twist, double dt) {
  Pose out = X;
  out.translation() += twist.head<3>() * dt;
  const double angle = twist.tail<3>().norm() * dt;
  if (angle > 0) out.linear() = AxisAngle(twist.tail<3>().normalized(), angle) * X.linear();
  return out;
}

TEST(JointMotionTest, CameraTwistToTipTwistMovesTheCameraAsAsked) {
  // Move the tip with the converted twist; the camera (rigidly at X_TC) must move with v_c.
  const Pose X_BT = MakePose({0.6, 0.2, 0.1}, {0.3, -0.4, 1.2});
  const Pose X_TC = MakePose({0.04, 0.012, 0.015}, {0, 0, -M_PI / 2});
  Vector6 v_c;
  v_c << 0.01, -0.02, 0.03, 0.1, -0.05, 0.2;
  const Vector6 tip = CameraTwistToTipTwist(X_BT, X_TC, v_c);
  const double dt = 1e-6;
  const Pose X_BC0 = X_BT * X_TC, X_BC1 = Integrate(X_BT, tip, dt) * X_TC;
  const Vector3 v_C = X_BC0.linear().transpose() * (X_BC1.translation() - X_BC0.translation()) / dt;
  const Eigen::AngleAxisd dR(X_BC0.linear().transpose() * X_BC1.linear());
  const Vector3 w_C = dR.axis() * dR.angle() / dt;
  EXPECT_LT((v_C - v_c.head<3>()).norm(), 1e-6);
  EXPECT_LT((w_C - v_c.tail<3>()).norm(), 1e-6);
}

TEST(JointMotionTest, DampedPseudoInverseIsExactAwayFromSingularitiesAndBoundedNearThem) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  const Matrix6X J = chain.Jacobian(Ready());
  double mu = -1, sigma = -1;
  const Eigen::MatrixXd P = DampedPseudoInverse(J, 0.01, 0.05, &mu, &sigma);
  const Eigen::MatrixXd exact = Eigen::MatrixXd(J).completeOrthogonalDecomposition().pseudoInverse();
  EXPECT_GT(sigma, 0.01);
  EXPECT_EQ(mu, 0);
  EXPECT_LT((P - exact).norm(), 1e-9);
  // A rank-deficient matrix: the damped inverse stays bounded (|P| <= 1 / (2 mu)).
  Eigen::MatrixXd S = Eigen::MatrixXd(J);
  S.col(1) = S.col(0);
  S.col(2) = 2 * S.col(0);
  Eigen::MatrixXd S6 = S.leftCols(3);
  const Eigen::MatrixXd Q = DampedPseudoInverse(S6, 0.05, 0.05, &mu, &sigma);
  EXPECT_LT(sigma, 1e-12);
  EXPECT_NEAR(mu, 0.05, 1e-9);
  EXPECT_TRUE(Q.allFinite());
  EXPECT_LT(Q.norm(), 1e3);
}

TEST(JointMotionTest, JointVelocitiesRealiseTheTipTwist) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  ServoParams params;
  Vector6 v_c;
  v_c << 0.01, 0.005, -0.01, 0.02, -0.03, 0.05;
  const VectorX q = Ready();
  const JointMotion m = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), v_c, 0.04, params);
  EXPECT_DOUBLE_EQ(m.velocity_scale, 1.0);
  EXPECT_FALSE(m.joint_limited);
  EXPECT_LT((chain.Jacobian(q) * m.q_dot - m.tip_twist).norm(), 1e-9);
  EXPECT_LT((m.q_next - (q + 0.04 * m.q_dot)).norm(), 1e-12);
  // The tip is the camera here: the tip twist is the camera twist rotated into the base.
  const Pose X = chain.ForwardKinematics(q);
  EXPECT_LT((m.tip_twist.head<3>() - X.linear() * v_c.head<3>()).norm(), 1e-12);
}

TEST(JointMotionTest, VelocityLimitsScaleUniformly) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  ServoParams params;
  params.joint_velocity_fraction = 0.1;
  Vector6 v_c;
  v_c << 0.5, 0.3, -0.4, 1.0, -1.5, 2.0;  // far too fast
  const VectorX q = Ready();
  const JointMotion fast = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), v_c, 0.04, params);
  params.joint_velocity_fraction = 1.0;
  const JointMotion ref = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), v_c * 1e-3, 0.04, params);
  EXPECT_LT(fast.velocity_scale, 1.0);
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(fast.q_dot[i]), 0.1 * chain.velocity()[i] + 1e-12) << i;
  // Same direction as the unscaled solution.
  EXPECT_NEAR(fast.q_dot.normalized().dot(ref.q_dot.normalized()), 1.0, 1e-9);
}

TEST(JointMotionTest, JointLimitsAreNeverCrossed) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  ServoParams params;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    VectorX q = chain.RandomPosition(rng);
    // Put a few joints at, or within the margin of, a limit.
    for (int i = 0; i < 7; i += 2) q[i] = (trial % 2 ? chain.upper()[i] : chain.lower()[i]) - (trial % 3) * 1e-4 * (trial % 2 ? 1 : -1);
    Vector6 v_c;
    for (int k = 0; k < 6; ++k) v_c[k] = 0.2 * n(rng);
    const JointMotion m = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), v_c, 0.04, params);
    ASSERT_TRUE(chain.WithinLimits(m.q_next)) << trial;
    for (int i = 0; i < 7; ++i) {
      // Within the margin band a joint may stay, or move inwards, never outwards.
      if (q[i] > chain.upper()[i] - params.joint_limit_margin) {
        ASSERT_LE(m.q_next[i], q[i] + 1e-15);
      }
      if (q[i] < chain.lower()[i] + params.joint_limit_margin) {
        ASSERT_GE(m.q_next[i], q[i] - 1e-15);
      }
    }
  }
}

TEST(JointMotionTest, AJointAtItsLimitIsLockedAndTheOthersStillGiveTheTwist) {
  // The 7-joint arm is redundant: with one joint locked at a limit the other six still produce any
  // tip twist away from singularities, so the clipped joint's share of the motion must not be lost.
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  ServoParams params;
  params.joint_velocity_fraction = 1.0;
  VectorX q = Ready();
  Pose X_BT;
  Matrix6X J;
  chain.ForwardKinematicsAndJacobian(q, &X_BT, &J);
  Vector6 v_c;
  v_c << 0.01, -0.005, 0.004, 0.02, -0.03, 0.01;
  const Vector6 tip = CameraTwistToTipTwist(X_BT, Pose::Identity(), v_c);
  const VectorX free_q_dot = DampedPseudoInverse(J, params.singular_value_threshold, 0.0) * tip;
  // Put the joint that moves most right at the limit it moves towards.
  int k = 0;
  free_q_dot.cwiseAbs().maxCoeff(&k);
  q[k] = free_q_dot[k] > 0 ? chain.upper()[k] - params.joint_limit_margin : chain.lower()[k] + params.joint_limit_margin;
  chain.ForwardKinematicsAndJacobian(q, &X_BT, &J);
  const Vector6 tip_at_limit = CameraTwistToTipTwist(X_BT, Pose::Identity(), v_c);
  const JointMotion m = MapCameraTwistToJoints(chain, q, q, Pose::Identity(), v_c, 0.01, params);
  EXPECT_TRUE(m.joint_limited);
  EXPECT_EQ(m.q_next[k], q[k]) << "the locked joint holds";
  EXPECT_DOUBLE_EQ(m.velocity_scale, 1.0);
  const Vector6 achieved = J * m.q_dot;
  EXPECT_LT((achieved - tip_at_limit).norm(), 1e-6 * tip_at_limit.norm()) << achieved.transpose();
}

TEST(JointMotionTest, BadInputNamesTheJoint) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  const ServoParams params;
  VectorX q = Ready();
  q[5] = NAN;
  try {
    MapCameraTwistToJoints(chain, q, Ready(), Pose::Identity(), Vector6::Zero(), 0.04, params);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_w1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MapCameraTwistToJoints(chain, VectorX::Zero(3), Ready(), Pose::Identity(), Vector6::Zero(), 0.04, params), Error);
  EXPECT_THROW(MapCameraTwistToJoints(chain, Ready(), Ready(), Pose::Identity(), Vector6::Zero(), 0.0, params), Error);
  Vector6 bad = Vector6::Zero();
  bad[2] = INFINITY;
  EXPECT_THROW(MapCameraTwistToJoints(chain, Ready(), Ready(), Pose::Identity(), bad, 0.04, params), Error);
}

}  // namespace
}  // namespace vsrrt
