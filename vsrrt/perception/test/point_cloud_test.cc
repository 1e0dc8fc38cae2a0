#include "vsrrt/perception/point_cloud.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

TEST(PointCloudTest, DepthBackProjectsThroughThePinholeIntoTheWorld) {
  CameraIntrinsics K;
  K.width = 8;
  K.height = 6;
  K.fx = K.fy = 10;
  K.cx = 3.5;
  K.cy = 2.5;
  ImageF depth(8, 6, 1, 2.0f);
  depth.at(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at(1, 0) = 0.f;
  depth.at(2, 0) = -1.f;
  const Pose X_WC = MakePose(Vector3(1, 2, 3), Vector3(0.1, -0.2, 0.3));
  const PointCloud cloud = PointCloudFromDepth(depth, K, X_WC);
  ASSERT_TRUE(cloud.organized());
  EXPECT_EQ(cloud.width, 8);
  EXPECT_EQ(cloud.height, 6);
  EXPECT_FALSE(IsFinitePoint(cloud.points[0]));
  EXPECT_FALSE(IsFinitePoint(cloud.points[1]));
  EXPECT_FALSE(IsFinitePoint(cloud.points[2]));
  EXPECT_EQ(CountFinite(cloud), 45u);
  EXPECT_TRUE(cloud.sensor_origin.isApprox(Vector3(1, 2, 3)));
  // Every finite point projects back to its own pixel at its depth.
  for (int v = 0; v < 6; ++v)
    for (int u = 0; u < 8; ++u) {
      const auto& p = cloud.points[v * 8 + u];
      if (!IsFinitePoint(p)) continue;
      const Vector3 p_C = X_WC.inverse() * p.cast<double>();
      EXPECT_NEAR(p_C.z(), 2.0, 1e-5);
      const auto uv = K.Project(p_C);
      ASSERT_TRUE(uv);
      EXPECT_NEAR(uv->x(), u, 1e-4);
      EXPECT_NEAR(uv->y(), v, 1e-4);
    }
}

TEST(PointCloudTest, DistortedPixelsBackProjectOntoTheirRays) {
  CameraIntrinsics K;
  K.width = 16;
  K.height = 12;
  K.fx = K.fy = 20;
  K.cx = 7.5;
  K.cy = 5.5;
  K.k1 = 0.1;
  K.p2 = 0.01;
  ImageF depth(16, 12, 1, 1.5f);
  const PointCloud cloud = PointCloudFromDepth(depth, K, Pose::Identity());
  const auto uv = K.Project(cloud.points[5 * 16 + 13].cast<double>());
  ASSERT_TRUE(uv);
  EXPECT_NEAR(uv->x(), 13, 1e-3);
  EXPECT_NEAR(uv->y(), 5, 1e-3);
}

TEST(PointCloudTest, BadInputThrowsNamingIt) {
  CameraIntrinsics K;
  ImageF depth(10, 10, 1, 1.f);
  EXPECT_THROW(PointCloudFromDepth(depth, K, Pose::Identity()), Error);  // 10x10 vs 640x480
  K.width = K.height = 10;
  Pose bad = Pose::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  try {
    PointCloudFromDepth(depth, K, bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("X_WC"), std::string::npos) << e.what();
  }
  ImageU8 rgb(5, 5, 3);
  EXPECT_THROW(PointCloudFromDepth(depth, K, Pose::Identity(), &rgb), Error);
}

TEST(PointCloudTest, TransformMovesPointsAndSensorKeepsNaN) {
  PointCloud c;
  c.width = 2;
  c.height = 1;
  c.points = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN())};
  const Pose X = MakePose(Vector3(0, 0, 1), Vector3(0, 0, M_PI / 2));
  const PointCloud t = TransformCloud(c, X);
  EXPECT_TRUE(t.points[0].isApprox(Eigen::Vector3f(0, 1, 1), 1e-6f));
  EXPECT_FALSE(IsFinitePoint(t.points[1]));
  EXPECT_TRUE(t.sensor_origin.isApprox(Vector3(0, 0, 1)));
}

}  // namespace
}  // namespace vsrrt
