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

// The batch forms agree with the one-pixel form, and every pixel of a distorted image re-distorts onto
// itself (the undistortion is converged, not OpenCV's default five steps).
TEST(CameraTest, PixelGridUndistortsEveryPixelOntoItsRay) {
  CameraIntrinsics k;
  k.width = 64, k.height = 40, k.fx = 40.4, k.fy = 40.4, k.cx = 32, k.cy = 20;
  k.k1 = -0.12, k.k2 = 0.03, k.p1 = 0.001, k.p2 = -0.0005, k.k3 = 0.002;
  const std::vector<Eigen::Vector2d> grid = k.PixelGridToNormalized();
  ASSERT_EQ(grid.size(), 64u * 40u);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector2d& xy = grid[std::size_t(v) * k.width + u];
      const Eigen::Vector2d uv = *k.Project(Eigen::Vector3d(xy.x(), xy.y(), 1));
      ASSERT_LT((uv - Eigen::Vector2d(u, v)).norm(), 1e-7) << u << ", " << v;
      ASSERT_LT((k.PixelToNormalized(Eigen::Vector2d(u, v)) - xy).norm(), 1e-12);
    }
  const std::vector<Eigen::Vector2d> some = k.PixelsToNormalized({{0.5, 0.25}, {63, 39}});
  ASSERT_EQ(some.size(), 2u);
  EXPECT_LT((some[1] - grid.back()).norm(), 1e-12);
  // Without distortion the pinhole's inverse, exactly.
  CameraIntrinsics pinhole;
  EXPECT_EQ(pinhole.PixelToNormalized({319.5 + 52.5, 239.5}), Eigen::Vector2d(0.1, 0));
  EXPECT_TRUE(pinhole.PixelsToNormalized({}).empty());
}

}  // namespace
}  // namespace vsrrt
