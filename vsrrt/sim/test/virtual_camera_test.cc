#include "vsrrt/sim/virtual_camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

CameraIntrinsics Wrist() {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 400;
  k.fx = k.fy = 404;
  k.cx = 320;
  k.cy = 200;
  return k;
}

TEST(VirtualCameraTest, PinholeRendersDirectlyWithOffCentreFrustum) {
  const VirtualCamera vc(Wrist(), 2000, 2000);
  EXPECT_FALSE(vc.needs_remap());
  EXPECT_EQ(vc.render().width, 640);
  EXPECT_EQ(vc.render().height, 400);
  // The frustum edges are the outer pixel edges: u = -0.5 and u = 639.5.
  const Frustum f = vc.FrustumAt(1.0);
  EXPECT_NEAR(f.left, (-0.5 - 320) / 404, 1e-15);
  EXPECT_NEAR(f.right, (639.5 - 320) / 404, 1e-15);
  EXPECT_NEAR(f.top, (200 + 0.5) / 404, 1e-15);
  EXPECT_NEAR(f.bottom, -(399.5 - 200) / 404, 1e-15);
  // Its width matches the aspect ratio (MuJoCo derives left/right from top/bottom and the viewport).
  EXPECT_NEAR((f.right - f.left) / (f.top - f.bottom), 640.0 / 400.0, 1e-12);
}

// A synthetic "render" whose pixel values encode their own position, to check where the remap samples.
TEST(VirtualCameraTest, RemapSamplesTheRayOfEachOutputPixel) {
  CameraIntrinsics k = Wrist();
  k.k1 = -0.25;
  k.k2 = 0.08;
  k.p1 = 0.001;
  const VirtualCamera vc(k, 4000, 4000);
  ASSERT_TRUE(vc.needs_remap());
  const PinholeRender& r = vc.render();
  // Barrel distortion: the undistorted pinhole must see a wider field than the output.
  EXPECT_GT(r.width, 640);
  // Depth render: a plane z = 1 + 0.001 * u_render (linear in render pixels, so bilinear is exact).
  ImageF plane(r.width, r.height, 1);
  for (int v = 0; v < r.height; ++v) {
    for (int u = 0; u < r.width; ++u) plane.at(u, v) = float(1.0 + 0.001 * u + 0.0005 * v);
  }
  const ImageF out = vc.RemapDepth(plane);
  ASSERT_EQ(out.width, 640);
  ASSERT_EQ(out.height, 400);
  for (int v = 0; v < 400; v += 37) {
    for (int u = 0; u < 640; u += 41) {
      const Eigen::Vector2d xy = k.PixelToNormalized(Eigen::Vector2d(u, v));
      const double us = r.f * xy.x() + r.cx, vs = r.f * xy.y() + r.cy;
      EXPECT_NEAR(out.at(u, v), 1.0 + 0.001 * us + 0.0005 * vs, 2e-6) << u << "," << v;
    }
  }
}

TEST(VirtualCameraTest, DepthRemapDoesNotBlendAcrossEdges) {
  CameraIntrinsics k = Wrist();
  k.k1 = -0.1;
  const VirtualCamera vc(k, 4000, 4000);
  const PinholeRender& r = vc.render();
  ImageF step(r.width, r.height, 1);
  for (int v = 0; v < r.height; ++v) {
    for (int u = 0; u < r.width; ++u) step.at(u, v) = u < r.width / 2 ? 0.5f : 2.0f;
  }
  const ImageF out = vc.RemapDepth(step);
  for (float z : out.data) EXPECT_TRUE(std::abs(z - 0.5f) < 1e-6f || std::abs(z - 2.0f) < 1e-6f) << z;
}

TEST(VirtualCameraTest, ColorRemapIsBilinear) {
  CameraIntrinsics k = Wrist();
  k.fy = 380;  // non-square pixels also need the remap
  const VirtualCamera vc(k, 4000, 4000);
  ASSERT_TRUE(vc.needs_remap());
  const PinholeRender& r = vc.render();
  ImageU8 img(r.width, r.height, 3, 100);
  const ImageU8 out = vc.RemapColor(img);
  ASSERT_EQ(out.width, 640);
  for (std::uint8_t value : out.data) EXPECT_EQ(value, 100);
}

TEST(VirtualCameraTest, RejectsBadInput) {
  CameraIntrinsics k = Wrist();
  k.fx = 0;
  EXPECT_THROW(VirtualCamera(k, 2000, 2000), Error);
  EXPECT_THROW(VirtualCamera(Wrist(), 320, 200), Error);  // buffer too small
  const VirtualCamera vc(Wrist(), 2000, 2000);
  EXPECT_THROW(vc.RemapColor(ImageU8(10, 10, 3)), Error);
}

}  // namespace
}  // namespace vsrrt
