#include "vsrrt/pipeline/robot_pixels.h"

#include <algorithm>

#include "vsrrt/common/error.h"
#include "vsrrt/sim/mjcf_builder.h"

namespace vsrrt {

ImageU8 RobotPixels(const Simulator& sim, SimCamera camera, int stride) {
  if (stride < 1) Throw("RobotPixels: stride = {} must be >= 1", stride);
  const CameraIntrinsics& K = sim.Intrinsics(camera);
  const Pose X_WC = sim.TrueCameraPose(camera);
  const std::string prefix = mjcf_names::kRobotGeomPrefix;
  ImageU8 mask(K.width, K.height, 1, 0);
  for (int v0 = 0; v0 < K.height; v0 += stride)
    for (int u0 = 0; u0 < K.width; u0 += stride) {
      const Eigen::Vector2d xy = K.PixelToNormalized(Eigen::Vector2d(u0, v0));
      const Vector3 dir_W = X_WC.linear() * Vector3(xy.x(), xy.y(), 1.0);
      const auto hit = sim.CastRay(X_WC.translation(), dir_W);
      if (!hit || hit->geom.rfind(prefix, 0) != 0) continue;
      for (int v = v0; v < std::min(v0 + stride, K.height); ++v)
        for (int u = u0; u < std::min(u0 + stride, K.width); ++u) mask.at(u, v) = 255;
    }
  return mask;
}

}  // namespace vsrrt
