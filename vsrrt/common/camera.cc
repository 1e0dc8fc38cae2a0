#include "vsrrt/common/camera.h"

#include <cmath>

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

Eigen::Vector2d CameraIntrinsics::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (!has_distortion()) return xy_distorted;
  Eigen::Vector2d xy = xy_distorted;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d step = xy_distorted - Distort(xy);
    xy += step;
    if (step.norm() < 1e-12) break;
  }
  return xy;
}

std::optional<Eigen::Vector2d> CameraIntrinsics::Project(const Eigen::Vector3d& p_C) const {
  if (!(p_C.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xy = Distort(p_C.head<2>() / p_C.z());
  return Eigen::Vector2d(fx * xy.x() + cx, fy * xy.y() + cy);
}

Eigen::Vector2d CameraIntrinsics::PixelToNormalized(const Eigen::Vector2d& uv) const {
  return Undistort({(uv.x() - cx) / fx, (uv.y() - cy) / fy});
}

}  // namespace vsrrt
