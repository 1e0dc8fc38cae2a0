#include "vsrrt/common/geometry.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vsrrt {
namespace {

TEST(GeometryTest, RpyRoundTripsAwayFromGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), pitch(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Vector3 rpy(angle(rng), pitch(rng), angle(rng));
    const Vector3 back = RpyFromRotation(RotationFromRpy(rpy));
    EXPECT_LT((RotationFromRpy(back) - RotationFromRpy(rpy)).norm(), 1e-12);
    EXPECT_NEAR(back.y(), rpy.y(), 1e-9);
  }
}

TEST(GeometryTest, RpyRoundTripsAtGimbalLock) {
  for (double pitch : {M_PI / 2, -M_PI / 2})
    for (double roll : {-2.0, 0.0, 0.7}) {
      const Eigen::Matrix3d R = RotationFromRpy({roll, pitch, 0.4});
      EXPECT_LT((RotationFromRpy(RpyFromRotation(R)) - R).norm(), 1e-9) << roll << " " << pitch;
    }
}

TEST(GeometryTest, RpyMatchesUrdfConvention) {
  // URDF: fixed-axis roll about x, then pitch about y, then yaw about z.
  const Eigen::Matrix3d R = RotationFromRpy({M_PI / 2, 0, 0});
  EXPECT_TRUE(R.col(1).isApprox(Vector3(0, 0, 1), 1e-12));  // y goes to z
  const Eigen::Matrix3d Ry = RotationFromRpy({0, 0, M_PI / 2});
  EXPECT_TRUE(Ry.col(0).isApprox(Vector3(0, 1, 0), 1e-12));
}

TEST(GeometryTest, ErrorsMeasureTranslationAndAngle) {
  const Pose a = MakePose({0, 0, 0});
  const Pose b = MakePose({0.03, 0.04, 0}, {0, 0, 0.2});
  EXPECT_NEAR(PositionError(a, b), 0.05, 1e-12);
  EXPECT_NEAR(OrientationError(a, b), 0.2, 1e-12);
  const Vector6 e = PoseError(a, b);
  EXPECT_NEAR(e[5], 0.2, 1e-12);
  EXPECT_NEAR(e[0], 0.03, 1e-12);
}

TEST(GeometryTest, InvalidPosesAreRejected) {
  Pose X = MakePose({1, 2, 3}, {0.1, 0.2, 0.3});
  EXPECT_TRUE(IsValidPose(X));
  X(0, 3) = std::nan("");
  EXPECT_FALSE(IsValidPose(X));
  Pose Y = Pose::Identity();
  Y.linear() *= 2.0;
  EXPECT_FALSE(IsValidPose(Y));
}

}  // namespace
}  // namespace vsrrt
