#pragma once
// A plain point cloud (no PCL types): organized (one point per pixel, row-major) or not, NaN where a
// pixel saw nothing, optional colour and per-point labels. Built from a depth image or read from PCD.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/point_span.h"

namespace vsrrt {

/// Points in one frame (the world W for depth images, the file's frame for PCDs).
struct PointCloud {
  int width = 0;   ///< Points per row (= size() when unorganized).
  int height = 0;  ///< Rows: > 1 for an organized cloud (image structure), 1 when unorganized.
  std::vector<Eigen::Vector3f> points;             ///< [m]; NaN coordinates where nothing was seen.
  std::vector<std::array<std::uint8_t, 3>> rgb;    ///< Per-point colour (R, G, B), or empty.
  std::vector<std::uint32_t> labels;               ///< Per-point 'label' field (e.g. mOSD ground truth), or empty.
  Vector3 sensor_origin = Vector3::Zero();         ///< Viewpoint in the cloud's frame [m] (PCD VIEWPOINT).

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  /// True when the cloud keeps its image structure: height > 1 and width * height == size().
  bool organized() const { return height > 1 && std::size_t(width) * std::size_t(height) == points.size(); }
  bool has_rgb() const { return !rgb.empty() && rgb.size() == points.size(); }
  bool has_labels() const { return !labels.empty() && labels.size() == points.size(); }
};

/// A cloud read in place: a PointCloud's points and structure, or a caller's buffer (PointsOfFloats) that
/// must outlive the view. What Segmenter::Segment reads (it needs neither colour nor labels).
struct PointCloudView {
  PointSpan points;                         ///< [m]; NaN coordinates where nothing was seen.
  int width = 0;                            ///< As PointCloud::width.
  int height = 0;                           ///< As PointCloud::height.
  Vector3 sensor_origin = Vector3::Zero();  ///< As PointCloud::sensor_origin.

  PointCloudView() = default;
  PointCloudView(PointSpan p, int w, int h, const Vector3& origin = Vector3::Zero())
      : points(p), width(w), height(h), sensor_origin(origin) {}
  /// A view of `cloud` (implicit: a PointCloud is segmented in place).
  PointCloudView(const PointCloud& cloud)  // NOLINT(google-explicit-constructor)
      : points(cloud.points), width(cloud.width), height(cloud.height), sensor_origin(cloud.sensor_origin) {}

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  /// As PointCloud::organized().
  bool organized() const { return height > 1 && std::size_t(width) * std::size_t(height) == points.size(); }
};

/// True when all three coordinates of p are finite.
inline bool IsFinitePoint(const Eigen::Vector3f& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

/// Number of points with finite coordinates.
std::size_t CountFinite(const PointCloud& cloud);

/// Back-projects a metric depth image [m] (z along the optical axis, NaN or <= 0 = none) into an
/// organized cloud in world: p_W = X_WC * (z * ray(u, v)). `rgb` (same size, 3 channels) is optional.
/// @throws vsrrt::Error when the image size differs from the intrinsics, rgb has the wrong size, or
/// X_WC is not a valid pose (non-finite or not a rotation).
PointCloud PointCloudFromDepth(const ImageF& depth_m, const CameraIntrinsics& intrinsics, const Pose& X_WC,
                               const ImageU8* rgb = nullptr);

/// Normalized rays (x, y, 1) of every pixel, row-major, distortion removed (the back-projection table).
std::vector<Eigen::Vector2f> PixelRays(const CameraIntrinsics& intrinsics);

/// Applies X_BA to every point of a cloud in A (NaNs stay NaN); the sensor origin moves with it.
PointCloud TransformCloud(const PointCloud& cloud_A, const Pose& X_BA);
/// As above for a borrowed cloud: the points, structure and sensor origin (no colour, no labels).
PointCloud TransformCloud(const PointCloudView& cloud_A, const Pose& X_BA);

}  // namespace vsrrt
