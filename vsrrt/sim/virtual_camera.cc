#include "vsrrt/sim/virtual_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {

VirtualCamera::VirtualCamera(const CameraIntrinsics& k, int max_width, int max_height) : intrinsics_(k) {
  if (k.width <= 0 || k.height <= 0 || !(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    Throw("camera intrinsics {}x{} px, fx {} fy {} cx {} cy {} are invalid", k.width, k.height, k.fx, k.fy, k.cx, k.cy);
  }
  remap_ = k.has_distortion() || std::abs(k.fx - k.fy) > 1e-9 * k.fx;
  if (!remap_) {
    // Square pixels, no distortion: render exactly these intrinsics with an off-centre frustum.
    render_ = {k.width, k.height, k.fx, k.cx, k.cy};
  } else {
    // Bounds of the undistorted rays of every output pixel.
    std::vector<Eigen::Vector2d> rays(size_t(k.width) * k.height);
    double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector2d xy = k.PixelToNormalized(Eigen::Vector2d(u, v));
        const Eigen::Vector2d back = k.Distort(xy);
        const Eigen::Vector2d want((u - k.cx) / k.fx, (v - k.cy) / k.fy);
        if (!xy.allFinite() || (back - want).norm() > 1e-6) {
          Throw("camera distortion (k1 {} k2 {} p1 {} p2 {} k3 {}) cannot be inverted at pixel ({}, {})", k.k1, k.k2, k.p1,
                k.p2, k.k3, u, v);
        }
        rays[size_t(v) * k.width + u] = xy;
        xmin = std::min(xmin, xy.x());
        xmax = std::max(xmax, xy.x());
        ymin = std::min(ymin, xy.y());
        ymax = std::max(ymax, xy.y());
      }
    }
    // Keep the output's resolution at the centre; shrink when the buffer is too small. 2 px margin.
    double f = std::max(k.fx, k.fy);
    constexpr int kMargin = 2;
    const double fit = std::min((max_width - 2 * kMargin - 1) / (xmax - xmin), (max_height - 2 * kMargin - 1) / (ymax - ymin));
    f = std::min(f, fit);
    if (!(f > 0)) Throw("camera of {}x{} px needs a larger offscreen buffer than {}x{}", k.width, k.height, max_width, max_height);
    render_.f = f;
    render_.cx = kMargin - f * xmin;
    render_.cy = kMargin - f * ymin;
    render_.width = int(std::ceil(f * (xmax - xmin))) + 2 * kMargin + 1;
    render_.height = int(std::ceil(f * (ymax - ymin))) + 2 * kMargin + 1;
    // Sample positions of every output pixel in the render.
    index_.resize(rays.size());
    wx_.resize(rays.size());
    wy_.resize(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
      const double us = render_.f * rays[i].x() + render_.cx, vs = render_.f * rays[i].y() + render_.cy;
      const int u0 = std::clamp(int(std::floor(us)), 0, render_.width - 2);
      const int v0 = std::clamp(int(std::floor(vs)), 0, render_.height - 2);
      index_[i] = v0 * render_.width + u0;
      wx_[i] = float(std::clamp(us - u0, 0.0, 1.0));
      wy_[i] = float(std::clamp(vs - v0, 0.0, 1.0));
    }
  }
  if (render_.width > max_width || render_.height > max_height) {
    Throw("camera of {}x{} px needs a render of {}x{} px, larger than the offscreen buffer {}x{}", k.width, k.height,
          render_.width, render_.height, max_width, max_height);
  }
}

Frustum VirtualCamera::FrustumAt(double near) const {
  // Pixel u spans [u - 0.5, u + 0.5]; the image spans [-0.5, width - 0.5]. OpenGL's y points up.
  const PinholeRender& r = render_;
  Frustum fr;
  fr.left = near * (-0.5 - r.cx) / r.f;
  fr.right = near * (r.width - 0.5 - r.cx) / r.f;
  fr.top = near * (r.cy + 0.5) / r.f;
  fr.bottom = -near * (r.height - 0.5 - r.cy) / r.f;
  return fr;
}

ImageU8 VirtualCamera::RemapColor(const ImageU8& rendered) const {
  if (rendered.width != render_.width || rendered.height != render_.height) {
    Throw("rendered image is {}x{}, expected {}x{}", rendered.width, rendered.height, render_.width, render_.height);
  }
  if (!remap_) return rendered;
  const int c = rendered.channels;
  const size_t stride = size_t(render_.width) * c;
  ImageU8 out(intrinsics_.width, intrinsics_.height, c);
  for (size_t i = 0; i < index_.size(); ++i) {
    const std::uint8_t* p = rendered.data.data() + size_t(index_[i]) * c;
    const float ax = wx_[i], ay = wy_[i];
    const float w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
    for (int ch = 0; ch < c; ++ch) {
      const float value = w00 * p[ch] + w10 * p[c + ch] + w01 * p[stride + ch] + w11 * p[stride + c + ch];
      out.data[i * c + ch] = std::uint8_t(std::clamp(value + 0.5f, 0.0f, 255.0f));
    }
  }
  return out;
}

ImageF VirtualCamera::RemapDepth(const ImageF& rendered) const {
  if (rendered.width != render_.width || rendered.height != render_.height) {
    Throw("rendered depth is {}x{}, expected {}x{}", rendered.width, rendered.height, render_.width, render_.height);
  }
  if (!remap_) return rendered;
  const size_t stride = size_t(render_.width);
  ImageF out(intrinsics_.width, intrinsics_.height, 1);
  for (size_t i = 0; i < index_.size(); ++i) {
    const float* p = rendered.data.data() + index_[i];
    const float z[4] = {p[0], p[1], p[stride], p[stride + 1]};
    const float ax = wx_[i], ay = wy_[i];
    const float w[4] = {(1 - ax) * (1 - ay), ax * (1 - ay), (1 - ax) * ay, ax * ay};
    float lo = z[0], hi = z[0];
    bool finite = true;
    for (float zi : z) {
      finite = finite && std::isfinite(zi);
      lo = std::min(lo, zi);
      hi = std::max(hi, zi);
    }
    if (finite && hi - lo <= 0.01f * lo + 0.002f) {
      out.data[i] = w[0] * z[0] + w[1] * z[1] + w[2] * z[2] + w[3] * z[3];
    } else {
      out.data[i] = z[std::max_element(w, w + 4) - w];  // nearest sample
    }
  }
  return out;
}

}  // namespace vsrrt
