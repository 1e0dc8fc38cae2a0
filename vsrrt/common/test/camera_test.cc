#include "vsrrt/common/camera.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vsrrt {
namespace {

TEST(CameraTest, FieldOfViewRoundTrips) {
  const auto k = CameraIntrinsics::FromHorizontalFov(640, 480, 58 * M_PI / 180);
  EXPECT_NEAR(k.horizontal_fov(), 58 * M_PI / 180, 1e-12);
  EXPECT_NEAR(k.fx, 577.3, 0.1);
}

TEST(CameraTest, ProjectThenUnprojectRecoversTheRayWithDistortion) {
  CameraIntrinsics k;
  k.width = 640, k.height = 400, k.fx = k.fy = 404, k.cx = 320, k.cy = 200;
  k.k1 = -0.12, k.k2 = 0.03, k.p1 = 0.001;
  for (double x : {-0.6, -0.1, 0.0, 0.3, 0.7})
    for (double y : {-0.4, 0.0, 0.45}) {
      const Eigen::Vector3d p(x * 2, y * 2, 2);
      const auto uv = k.Project(p);
      ASSERT_TRUE(uv);
      const Eigen::Vector2d xy = k.PixelToNormalized(*uv);
      EXPECT_NEAR(xy.x(), x, 1e-9);
      EXPECT_NEAR(xy.y(), y, 1e-9);
    }
  EXPECT_FALSE(k.Project({0, 0, -1}));
}

}  // namespace
}  // namespace vsrrt
