#include "vsrrt/common/camera.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

namespace vsrrt {

double CameraIntrinsics::horizontal_fov() const { return 2 * std::atan(width / (2 * fx)); }
double CameraIntrinsics::vertical_fov() const { return 2 * std::atan(height / (2 * fy)); }

CameraIntrinsics CameraIntrinsics::FromHorizontalFov(int width, int height, double hfov_rad) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = width / (2 * std::tan(hfov_rad / 2));
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

Eigen::Vector2d CameraIntrinsics::Distort(const Eigen::Vector2d& xy) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

namespace {

// OpenCV's iteration, stopped when the point re-distorted lies within 1e-9 px of the pixel (or after 100
// steps): its default (5 steps, 0.01 px) is too coarse for the ray tables built from it.
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9);

// cv::undistortPoints on pixels: normalized undistorted coordinates (no rectification, no new camera).
void UndistortPixels(const CameraIntrinsics& k, const std::vector<cv::Point2d>& uv, std::vector<cv::Point2d>& xy) {
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Vec<double, 5> D(k.k1, k.k2, k.p1, k.p2, k.k3);
  cv::undistortPoints(uv, xy, K, D, cv::noArray(), cv::noArray(), kUndistortCriteria);
}

}  // namespace

Eigen::Vector2d CameraIntrinsics::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (!has_distortion()) return xy_distorted;
  return PixelToNormalized({fx * xy_distorted.x() + cx, fy * xy_distorted.y() + cy});
}

std::optional<Eigen::Vector2d> CameraIntrinsics::Project(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xy = Distort(p_C.head<2>() / p_C.z());
  return Eigen::Vector2d(fx * xy.x() + cx, fy * xy.y() + cy);
}

Eigen::Vector2d CameraIntrinsics::PixelToNormalized(const Eigen::Vector2d& uv) const {
  if (!has_distortion()) return {(uv.x() - cx) / fx, (uv.y() - cy) / fy};
  const std::vector<cv::Point2d> in{{uv.x(), uv.y()}};
  std::vector<cv::Point2d> out;
  UndistortPixels(*this, in, out);
  return {out[0].x, out[0].y};
}

std::vector<Eigen::Vector2d> CameraIntrinsics::PixelsToNormalized(const std::vector<Eigen::Vector2d>& uv) const {
  std::vector<Eigen::Vector2d> xy(uv.size());
  if (!has_distortion()) {
    for (std::size_t i = 0; i < uv.size(); ++i) xy[i] = {(uv[i].x() - cx) / fx, (uv[i].y() - cy) / fy};
    return xy;
  }
  std::vector<cv::Point2d> in(uv.size()), out;
  for (std::size_t i = 0; i < uv.size(); ++i) in[i] = {uv[i].x(), uv[i].y()};
  UndistortPixels(*this, in, out);
  for (std::size_t i = 0; i < uv.size(); ++i) xy[i] = {out[i].x, out[i].y};
  return xy;
}

std::vector<Eigen::Vector2d> CameraIntrinsics::PixelGridToNormalized() const {
  std::vector<Eigen::Vector2d> uv(std::size_t(std::max(0, width)) * std::size_t(std::max(0, height)));
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) uv[std::size_t(v) * width + u] = {double(u), double(v)};
  return PixelsToNormalized(uv);
}

}  // namespace vsrrt
