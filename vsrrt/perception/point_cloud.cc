#include "vsrrt/perception/point_cloud.h"

#include <cmath>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {

std::size_t CountFinite(const PointCloud& cloud) {
  std::size_t n = 0;
  for (const auto& p : cloud.points) n += IsFinitePoint(p);
  return n;
}

std::vector<Eigen::Vector2f> PixelRays(const CameraIntrinsics& K) {
  const std::vector<Eigen::Vector2d> xy = K.PixelGridToNormalized();
  std::vector<Eigen::Vector2f> rays(xy.size());
  for (std::size_t i = 0; i < xy.size(); ++i) rays[i] = xy[i].cast<float>();
  return rays;
}

PointCloud PointCloudFromDepth(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC, const ImageU8* rgb) {
  if (depth.width != K.width || depth.height != K.height || depth.channels != 1)
    Throw("depth image is {}x{}x{} but the intrinsics are {}x{} (1 channel expected)", depth.width, depth.height,
          depth.channels, K.width, K.height);
  if (!IsValidPose(X_WC)) Throw("camera pose X_WC is not a valid pose: {}", ToString(X_WC));
  if (rgb && (rgb->width != depth.width || rgb->height != depth.height || rgb->channels != 3))
    Throw("rgb image is {}x{}x{} but the depth image is {}x{} (3 channels expected)", rgb->width, rgb->height,
          rgb->channels, depth.width, depth.height);
  PointCloud cloud;
  cloud.width = depth.width;
  cloud.height = depth.height;
  cloud.sensor_origin = X_WC.translation();
  cloud.points.resize(depth.data.size());
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Eigen::Vector3f t = X_WC.translation().cast<float>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector2f> rays = PixelRays(K);
  for (std::size_t i = 0; i < depth.data.size(); ++i) {
    const float z = depth.data[i];
    if (!(z > 0) || !std::isfinite(z)) {
      cloud.points[i] = Eigen::Vector3f::Constant(nan);
      continue;
    }
    cloud.points[i] = R * Eigen::Vector3f(rays[i].x() * z, rays[i].y() * z, z) + t;
  }
  if (rgb) {
    cloud.rgb.resize(depth.data.size());
    for (std::size_t i = 0; i < cloud.rgb.size(); ++i)
      cloud.rgb[i] = {rgb->data[3 * i], rgb->data[3 * i + 1], rgb->data[3 * i + 2]};
  }
  return cloud;
}

PointCloud TransformCloud(const PointCloudView& cloud_A, const Pose& X_BA) {
  if (!IsValidPose(X_BA)) Throw("TransformCloud: X_BA is not a valid pose: {}", ToString(X_BA));
  PointCloud out;
  out.width = cloud_A.width;
  out.height = cloud_A.height;
  out.points.resize(cloud_A.size());
  const Eigen::Matrix3f R = X_BA.linear().cast<float>();
  const Eigen::Vector3f t = X_BA.translation().cast<float>();
  for (std::size_t i = 0; i < cloud_A.size(); ++i) {
    const Eigen::Vector3f& p = cloud_A.points[i];
    out.points[i] = IsFinitePoint(p) ? Eigen::Vector3f(R * p + t) : p;
  }
  out.sensor_origin = X_BA * cloud_A.sensor_origin;
  return out;
}

PointCloud TransformCloud(const PointCloud& cloud_A, const Pose& X_BA) {
  PointCloud out = TransformCloud(PointCloudView(cloud_A), X_BA);
  out.rgb = cloud_A.rgb;
  out.labels = cloud_A.labels;
  return out;
}

}  // namespace vsrrt
