#pragma once
// A textured plane seen by a pinhole camera, rendered through the plane-induced homography: the test
// world of the servo controller (no simulator). Deterministic for a seed.

#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"

namespace vsrrt::test {

/// A horizontal plane z = z_W [m] in world carrying a square texture of side `side` [m] centred on (cx, cy).
struct TexturedPlane {
  cv::Mat texture;      ///< CV_8UC1, square.
  double z_W = -0.19;   ///< Height of the plane [m].
  double cx = 0.65, cy = 0.2;  ///< Centre of the texture in world [m].
  double side = 0.8;    ///< Side of the texture [m].
};

/// Random blobs, boxes and lines on a mid-grey background, smoothed: plenty of keypoints at any scale.
inline TexturedPlane MakeTexturedPlane(std::uint64_t seed, int texels = 1024) {
  TexturedPlane plane;
  cv::Mat t(texels, texels, CV_8UC1, cv::Scalar(128));
  cv::RNG rng(seed);
  for (int i = 0; i < 900; ++i) {
    const cv::Point c(rng.uniform(0, texels), rng.uniform(0, texels));
    const int r = rng.uniform(3, 28);
    const cv::Scalar grey(rng.uniform(0, 256));
    switch (i % 3) {
      case 0: cv::circle(t, c, r, grey, cv::FILLED, cv::LINE_AA); break;
      case 1: cv::rectangle(t, cv::Rect(c.x, c.y, r, rng.uniform(3, 28)), grey, cv::FILLED); break;
      default: cv::line(t, c, c + cv::Point(rng.uniform(-40, 40), rng.uniform(-40, 40)), grey, 2, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(t, t, cv::Size(0, 0), 1.0);
  plane.texture = t;
  return plane;
}

/// The image (RGB, grey replicated) of the plane seen from the camera at X_WC (optical frame);
/// black where the plane is not seen. @pre the camera is above the plane, looking down at it.
inline ImageU8 RenderPlane(const TexturedPlane& plane, const Pose& X_WC, const CameraIntrinsics& K) {
  // Texel (i, j) -> world (x, y, z_W) -> camera -> pixel, all linear in homogeneous texel coordinates.
  const double s = plane.side / plane.texture.cols;
  Eigen::Matrix3d A;  // texel -> plane point (x, y, 1) in world
  A << s, 0, plane.cx - plane.side / 2, 0, s, plane.cy - plane.side / 2, 0, 0, 1;
  const Pose X_CW = X_WC.inverse();
  Eigen::Matrix3d M;  // (x, y, 1) -> camera point
  M.col(0) = X_CW.linear().col(0);
  M.col(1) = X_CW.linear().col(1);
  M.col(2) = X_CW.linear().col(2) * plane.z_W + X_CW.translation();
  Eigen::Matrix3d Kmat;
  Kmat << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1;
  const Eigen::Matrix3d H = Kmat * M * A;
  cv::Mat Hcv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
  cv::Mat grey;
  cv::warpPerspective(plane.texture, grey, Hcv, cv::Size(K.width, K.height), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(0));
  ImageU8 out(K.width, K.height, 3);
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u)
      for (int c = 0; c < 3; ++c) out.at(u, v, c) = grey.at<std::uint8_t>(v, u);
  return out;
}

/// The wrist camera of the simulated Baxter: 640 x 400, fx = fy = 404, centred.
inline CameraIntrinsics WristIntrinsics() {
  CameraIntrinsics K;
  K.width = 640;
  K.height = 400;
  K.fx = K.fy = 404;
  K.cx = 319.5;
  K.cy = 199.5;
  return K;
}

}  // namespace vsrrt::test
