#pragma once
// Pinhole camera with optional Brown-Conrady distortion. Optical frame: x right, y down, z forward.

#include <optional>

#include <Eigen/Core>

namespace vsrrt {

/// Intrinsics of a camera; pixel (u, v) = (fx * x + cx, fy * y + cy) for distorted normalized (x, y).
struct CameraIntrinsics {
  int width = 640;   ///< [px]
  int height = 480;  ///< [px]
  double fx = 525, fy = 525;  ///< Focal lengths [px].
  double cx = 319.5, cy = 239.5;  ///< Principal point [px] (centre of pixel (0,0) is (0,0)).
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;  ///< Distortion (OpenCV's plumb_bob order).

  bool has_distortion() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
  /// Horizontal field of view [rad] of the undistorted pinhole.
  double horizontal_fov() const;
  /// Vertical field of view [rad] of the undistorted pinhole.
  double vertical_fov() const;
  /// Intrinsics for a given size and horizontal field of view [rad], square pixels, centred.
  static CameraIntrinsics FromHorizontalFov(int width, int height, double hfov_rad);

  /// Applies the distortion model to normalized coordinates.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy) const;
  /// Inverts Distort by fixed-point iteration (to 1e-12 or 50 iterations).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xy_distorted) const;
  /// Projects a point in the optical frame to pixels; nullopt when z <= 0.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_C) const;
  /// Normalized undistorted coordinates (x, y) of a pixel, i.e. the ray (x, y, 1).
  Eigen::Vector2d PixelToNormalized(const Eigen::Vector2d& uv) const;
};

}  // namespace vsrrt
