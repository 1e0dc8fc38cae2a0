#include "vsrrt/pipeline/obstacle_depth.h"

#include <cmath>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {

ImageF DepthFromBoxes(const CameraIntrinsics& K, const Pose& X_WC, const std::vector<Obstacle>& boxes) {
  if (!IsValidPose(X_WC)) Throw("depth from boxes: camera pose {} is not a finite rigid transform", ToString(X_WC));
  struct Box {
    Pose X_BW;
    Vector3 half;
  };
  std::vector<Box> local;
  for (const Obstacle& o : boxes) {
    if (!o.size.allFinite() || (o.size.array() <= 0).any() || !IsValidPose(o.X_FB))
      Throw("depth from boxes: obstacle '{}' has size [{}, {}, {}] or pose {}", o.name, o.size.x(), o.size.y(),
            o.size.z(), ToString(o.X_FB));
    local.push_back({o.X_FB.inverse(), 0.5 * o.size});
  }
  constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
  ImageF depth(K.width, K.height, 1, kNone);
  const Vector3 origin_W = X_WC.translation();
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      // The ray (x, y, 1) in the camera: its parameter t is the depth along the optical axis.
      const Eigen::Vector2d xy = K.PixelToNormalized(Eigen::Vector2d(u, v));
      const Vector3 dir_W = X_WC.linear() * Vector3(xy.x(), xy.y(), 1.0);
      double best = INFINITY;
      for (const Box& b : local) {
        const Vector3 o = b.X_BW * origin_W;
        const Vector3 d = b.X_BW.linear() * dir_W;
        // Slab test.
        double t0 = -INFINITY, t1 = INFINITY;
        bool miss = false;
        for (int k = 0; k < 3 && !miss; ++k) {
          if (std::abs(d[k]) < 1e-15) {
            miss = std::abs(o[k]) > b.half[k];
            continue;
          }
          double a = (-b.half[k] - o[k]) / d[k], c = (b.half[k] - o[k]) / d[k];
          if (a > c) std::swap(a, c);
          t0 = std::max(t0, a);
          t1 = std::min(t1, c);
          miss = t0 > t1;
        }
        if (miss || t0 <= 0) continue;  // behind the camera, or the camera inside the box: not seen
        best = std::min(best, t0);
      }
      if (std::isfinite(best)) depth.at(u, v) = float(best);
    }
  }
  return depth;
}

}  // namespace vsrrt
