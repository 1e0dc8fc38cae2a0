#include "vsrrt/servo/surf.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/servo/features.h"

namespace vsrrt {
namespace surf_detail {
namespace {

constexpr float kPi = 3.14159265358979f;

// Offsets of the four corners of a box [x+a0, x+a1) x [y+b0, y+b1) in the integral table, relative to the
// entry of pixel corner (x, y); the box sum is p[br] - p[tr] - p[bl] + p[tl].
struct BoxOffsets {
  std::ptrdiff_t tl, tr, bl, br;
  BoxOffsets(int a0, int b0, int a1, int b1, int row)
      : tl(std::ptrdiff_t(b0) * row + a0), tr(std::ptrdiff_t(b0) * row + a1),
        bl(std::ptrdiff_t(b1) * row + a0), br(std::ptrdiff_t(b1) * row + a1) {}
  std::int32_t Sum(const std::uint32_t* p) const { return std::int32_t(p[br] - p[tr] - p[bl] + p[tl]); }
};

// The eight boxes of the three filters of lobe l (side L = 3l) centred on a pixel (see BoxHessianAt).
struct HessianBoxes {
  BoxOffsets yy_all, yy_mid, xx_all, xx_mid, xy_br, xy_tl, xy_tr, xy_bl;
  float inv_area;
  HessianBoxes(int l, int row)
      : yy_all(-(l - 1), -(3 * l - 1) / 2, l, (3 * l - 1) / 2 + 1, row),
        yy_mid(-(l - 1), -(l - 1) / 2, l, (l - 1) / 2 + 1, row),
        xx_all(-(3 * l - 1) / 2, -(l - 1), (3 * l - 1) / 2 + 1, l, row),
        xx_mid(-(l - 1) / 2, -(l - 1), (l - 1) / 2 + 1, l, row),
        xy_br(1, 1, l + 1, l + 1, row),
        xy_tl(-l, -l, 0, 0, row),
        xy_tr(1, -l, l + 1, 0, row),
        xy_bl(-l, 1, 0, l + 1, row),
        inv_area(1.0f / float(9 * l * l)) {}
  // p points at the integral entry of pixel corner (x, y), i.e. the centre pixel's top-left corner.
  BoxHessian At(const std::uint32_t* p) const {
    BoxHessian h;
    // Dyy: lobes +1, -2, +1 stacked vertically = all three lobes minus 3 times the middle one.
    h.dyy = float(yy_all.Sum(p) - 3 * yy_mid.Sum(p)) * inv_area;
    h.dxx = float(xx_all.Sum(p) - 3 * xx_mid.Sum(p)) * inv_area;
    // Dxy: +1 in the quadrants where x y > 0 (y down), -1 in the others, one pixel gap on the axes.
    h.dxy = float(xy_br.Sum(p) + xy_tl.Sum(p) - xy_tr.Sum(p) - xy_bl.Sum(p)) * inv_area;
    return h;
  }
};

// Axis-aligned Haar wavelets of side 2 half centred near (fx, fy) [px]: dx = right - left, dy = bottom - top,
// from the 3x3 grid of integral entries they share. Zero when a box leaves the image.
inline void Haar(const IntegralImage& ii, float fx, float fy, int half, float& dx, float& dy) {
  // The box [x - half, x + half) is centred on x - 0.5 in pixel-centre coordinates.
  const int x = int(fx + 1.0f), y = int(fy + 1.0f);
  if (fx + 1.0f < 0 || fy + 1.0f < 0 || x - half < 0 || y - half < 0 || x + half > ii.width() ||
      y + half > ii.height()) {
    dx = dy = 0;
    return;
  }
  const int row = ii.row_stride();
  const std::uint32_t* p0 = ii.data() + std::size_t(y - half) * row + (x - half);
  const std::uint32_t* p1 = p0 + std::size_t(half) * row;
  const std::uint32_t* p2 = p1 + std::size_t(half) * row;
  const std::uint32_t a00 = p0[0], a10 = p0[half], a20 = p0[2 * half];
  const std::uint32_t a01 = p1[0], a21 = p1[2 * half];
  const std::uint32_t a02 = p2[0], a12 = p2[half], a22 = p2[2 * half];
  const std::int32_t right = std::int32_t(a22 - a12 - a20 + a10);
  const std::int32_t left = std::int32_t(a12 - a02 - a10 + a00);
  const std::int32_t bottom = std::int32_t(a22 - a02 - a21 + a01);
  const std::int32_t top = std::int32_t(a21 - a01 - a20 + a00);
  dx = float(right - left);
  dy = float(bottom - top);
}

// atan2 in (-pi, pi] to about 1e-5 rad (a minimax polynomial for atan on [0, 1] and the octant symmetries);
// enough to sort responses into the orientation window, and several times cheaper than std::atan2.
inline float FastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0) return 0;
  const float a = mn / mx, a2 = a * a;
  float r = a * (0.99986600f + a2 * (-0.33029950f + a2 * (0.18014100f + a2 * (-0.08513300f + a2 * 0.02083510f))));
  if (ay > ax) r = kPi / 2 - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

// The orientation samples: grid offsets (in units of s) inside radius 6, with their Gaussian weights (sigma 2).
struct OrientationSamples {
  std::vector<std::array<float, 3>> ijw;
  OrientationSamples() {
    for (int j = -6; j <= 6; ++j)
      for (int i = -6; i <= 6; ++i)
        if (i * i + j * j < 36) ijw.push_back({float(i), float(j), std::exp(-float(i * i + j * j) / (2 * 2.0f * 2.0f))});
  }
};

// Gaussian weights (sigma 3.3, units of s) of the 20 x 20 descriptor samples, centred on the keypoint.
struct DescriptorWeights {
  std::array<float, 400> w;
  DescriptorWeights() {
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const float u = float(i) - 9.5f, v = float(j) - 9.5f;
        w[j * 20 + i] = std::exp(-(u * u + v * v) / (2 * 3.3f * 3.3f));
      }
  }
};

}  // namespace

int FilterSize(int octave, int layer) { return 3 * ((2 << octave) * (layer + 1) + 1); }

BoxHessian BoxHessianAt(const IntegralImage& integral, int x, int y, int lobe) {
  const HessianBoxes boxes(lobe, integral.row_stride());
  return boxes.At(integral.data() + std::size_t(y) * integral.row_stride() + x);
}

void ResponseLayer::Reset(int width, int height, int filter_size_px, int step_px) {
  filter_size = filter_size_px;
  step = step_px;
  cols = width > 0 ? (width - 1) / step + 1 : 0;
  rows = height > 0 ? (height - 1) / step + 1 : 0;
  // Sample x = c step is valid when margin <= x <= width - 1 - margin.
  const int margin = (filter_size - 1) / 2;
  c_begin = (margin + step - 1) / step;
  c_end = std::max(c_begin, (width - 1 - margin) >= 0 ? (width - 1 - margin) / step + 1 : 0);
  r_begin = (margin + step - 1) / step;
  r_end = std::max(r_begin, (height - 1 - margin) >= 0 ? (height - 1 - margin) / step + 1 : 0);
  c_end = std::min(c_end, cols);
  r_end = std::min(r_end, rows);
  c_begin = std::min(c_begin, c_end);
  r_begin = std::min(r_begin, r_end);
  det.assign(std::size_t(cols) * rows, 0.0f);
}

void ComputeResponseLayer(const IntegralImage& integral, ResponseLayer& layer) {
  const HessianBoxes b(layer.filter_size / 3, integral.row_stride());
  const int row = integral.row_stride(), step = layer.step;
  const float w2 = kDxyWeight * kDxyWeight, inv_area = b.inv_area;
  // Loop-invariant corner offsets in locals, so that the step-1 loop vectorises.
  const std::ptrdiff_t ya0 = b.yy_all.tl, ya1 = b.yy_all.tr, ya2 = b.yy_all.bl, ya3 = b.yy_all.br;
  const std::ptrdiff_t ym0 = b.yy_mid.tl, ym1 = b.yy_mid.tr, ym2 = b.yy_mid.bl, ym3 = b.yy_mid.br;
  const std::ptrdiff_t xa0 = b.xx_all.tl, xa1 = b.xx_all.tr, xa2 = b.xx_all.bl, xa3 = b.xx_all.br;
  const std::ptrdiff_t xm0 = b.xx_mid.tl, xm1 = b.xx_mid.tr, xm2 = b.xx_mid.bl, xm3 = b.xx_mid.br;
  const std::ptrdiff_t b0 = b.xy_br.tl, b1 = b.xy_br.tr, b2 = b.xy_br.bl, b3 = b.xy_br.br;
  const std::ptrdiff_t t0 = b.xy_tl.tl, t1 = b.xy_tl.tr, t2 = b.xy_tl.bl, t3 = b.xy_tl.br;
  const std::ptrdiff_t r0 = b.xy_tr.tl, r1 = b.xy_tr.tr, r2 = b.xy_tr.bl, r3 = b.xy_tr.br;
  const std::ptrdiff_t l0 = b.xy_bl.tl, l1 = b.xy_bl.tr, l2 = b.xy_bl.bl, l3 = b.xy_bl.br;
  auto det_at = [&](const std::uint32_t* __restrict p) {
    const std::int32_t yy = std::int32_t(p[ya3] - p[ya1] - p[ya2] + p[ya0]) - 3 * std::int32_t(p[ym3] - p[ym1] - p[ym2] + p[ym0]);
    const std::int32_t xx = std::int32_t(p[xa3] - p[xa1] - p[xa2] + p[xa0]) - 3 * std::int32_t(p[xm3] - p[xm1] - p[xm2] + p[xm0]);
    const std::int32_t xy = std::int32_t(p[b3] - p[b1] - p[b2] + p[b0]) + std::int32_t(p[t3] - p[t1] - p[t2] + p[t0]) -
                            std::int32_t(p[r3] - p[r1] - p[r2] + p[r0]) - std::int32_t(p[l3] - p[l1] - p[l2] + p[l0]);
    const float dxx = float(xx) * inv_area, dyy = float(yy) * inv_area, dxy = float(xy) * inv_area;
    return dxx * dyy - w2 * dxy * dxy;
  };
  for (int r = layer.r_begin; r < layer.r_end; ++r) {
    const std::uint32_t* __restrict p = integral.data() + std::size_t(r) * step * row;
    float* __restrict out = layer.det.data() + std::size_t(r) * layer.cols;
    if (step == 1) {
      for (int c = layer.c_begin; c < layer.c_end; ++c) out[c] = det_at(p + c);
    } else {
      for (int c = layer.c_begin; c < layer.c_end; ++c) out[c] = det_at(p + std::size_t(c) * step);
    }
  }
}

float Orientation(const IntegralImage& integral, float x, float y, float scale) {
  static const OrientationSamples kSamples;
  const int half = std::max(1, int(std::lround(2 * scale)));  // side 4s
  struct Response {
    float angle, x, y;
  };
  std::array<Response, 128> responses;
  int n = 0;
  for (const auto& [i, j, w] : kSamples.ijw) {
    float dx, dy;
    Haar(integral, x + i * scale, y + j * scale, half, dx, dy);
    if (dx == 0 && dy == 0) continue;
    responses[n++] = {FastAtan2(dy, dx), w * dx, w * dy};
  }
  if (n == 0) return 0;
  std::sort(responses.begin(), responses.begin() + n,
            [](const Response& a, const Response& b) { return a.angle < b.angle; });
  // Sliding window of pi/3 starting at each response's angle, around the circle (indices wrap around).
  const float kWindow = kPi / 3;
  float best = -1, best_x = 0, best_y = 0, sum_x = 0, sum_y = 0;
  int end = 0;  // the window is [start, end) in the sequence repeated twice
  for (int start = 0; start < n; ++start) {
    const float a0 = responses[start].angle;
    while (end < start + n) {
      const Response& r = responses[end < n ? end : end - n];
      if (r.angle + (end >= n ? 2 * kPi : 0) >= a0 + kWindow) break;
      sum_x += r.x;
      sum_y += r.y;
      ++end;
    }
    const float norm2 = sum_x * sum_x + sum_y * sum_y;
    if (norm2 > best) best = norm2, best_x = sum_x, best_y = sum_y;
    sum_x -= responses[start].x;
    sum_y -= responses[start].y;
  }
  return std::atan2(best_y, best_x);
}

int LaplacianSign(const IntegralImage& integral, float x, float y, float scale) {
  // Lobe l = L / 3 with L = 9 s / 1.2, rounded to the nearest odd number; shrunk to fit the image.
  int lobe = std::max(3, 2 * int(std::floor(2.5f * scale / 2)) + 1);
  while (lobe > 3 && 3 * lobe > std::min(integral.width(), integral.height())) lobe -= 2;
  const int margin = (3 * lobe - 1) / 2;
  if (integral.width() <= 2 * margin || integral.height() <= 2 * margin) return 1;
  const int xi = std::clamp(int(std::lround(x)), margin, integral.width() - 1 - margin);
  const int yi = std::clamp(int(std::lround(y)), margin, integral.height() - 1 - margin);
  return BoxHessianAt(integral, xi, yi, lobe).trace() >= 0 ? 1 : -1;
}

void Descriptor(const IntegralImage& integral, float x, float y, float scale, float angle, bool extended,
                float* out) {
  static const DescriptorWeights kWeights;
  const int size = extended ? 128 : 64;
  std::fill(out, out + size, 0.0f);
  const float co = std::cos(angle), si = std::sin(angle);
  const int half = std::max(1, int(std::lround(scale)));  // side 2s
  for (int j = 0; j < 20; ++j) {
    const float v = (float(j) - 9.5f) * scale;
    for (int i = 0; i < 20; ++i) {
      const float u = (float(i) - 9.5f) * scale;
      float dx, dy;
      Haar(integral, x + co * u - si * v, y + si * u + co * v, half, dx, dy);
      // Responses in the keypoint's frame (u along the orientation), Gaussian weighted.
      const float w = kWeights.w[j * 20 + i];
      const float rx = w * (co * dx + si * dy);
      const float ry = w * (-si * dx + co * dy);
      // Bay et al. 2008, Sec. 4.2: v = (sum dx, sum dy, sum |dx|, sum |dy|) per subregion. SURF-128 splits
      // the dx sums by the sign of dy and the dy sums by the sign of dx: (v | other < 0, v | other >= 0).
      const int sub = (j / 5) * 4 + (i / 5);
      if (!extended) {
        float* d = out + sub * 4;
        d[0] += rx;
        d[1] += ry;
        d[2] += std::abs(rx);
        d[3] += std::abs(ry);
      } else {
        float* d = out + sub * 8;
        float* dx_half = ry < 0 ? d : d + 4;
        float* dy_half = rx < 0 ? d : d + 4;
        dx_half[0] += rx;
        dx_half[2] += std::abs(rx);
        dy_half[1] += ry;
        dy_half[3] += std::abs(ry);
      }
    }
  }
  double norm2 = 0;
  for (int k = 0; k < size; ++k) norm2 += double(out[k]) * out[k];
  if (norm2 > 0) {
    const float inv = float(1.0 / std::sqrt(norm2));
    for (int k = 0; k < size; ++k) out[k] *= inv;
  }
}

}  // namespace surf_detail

namespace {

using surf_detail::ResponseLayer;

// Fits a quadratic to the 3x3x3 neighbourhood of (c, r) in the middle layer and returns the offset of its
// extremum in (c, r, layer) units and the interpolated response; false when it is degenerate or the
// extremum lies more than kMaxRefineOffset away.
bool RefineExtremum(const ResponseLayer& lo, const ResponseLayer& mid, const ResponseLayer& hi, int c, int r,
                    double offset[3], double& value) {
  const double v = mid.at(c, r);
  const double g[3] = {(mid.at(c + 1, r) - mid.at(c - 1, r)) / 2.0, (mid.at(c, r + 1) - mid.at(c, r - 1)) / 2.0,
                       (hi.at(c, r) - lo.at(c, r)) / 2.0};
  const double dxx = mid.at(c + 1, r) + mid.at(c - 1, r) - 2 * v;
  const double dyy = mid.at(c, r + 1) + mid.at(c, r - 1) - 2 * v;
  const double dss = hi.at(c, r) + lo.at(c, r) - 2 * v;
  const double dxy = (mid.at(c + 1, r + 1) - mid.at(c - 1, r + 1) - mid.at(c + 1, r - 1) + mid.at(c - 1, r - 1)) / 4.0;
  const double dxs = (hi.at(c + 1, r) - hi.at(c - 1, r) - lo.at(c + 1, r) + lo.at(c - 1, r)) / 4.0;
  const double dys = (hi.at(c, r + 1) - hi.at(c, r - 1) - lo.at(c, r + 1) + lo.at(c, r - 1)) / 4.0;
  // Solve H offset = -g by Cramer's rule.
  const double H[3][3] = {{dxx, dxy, dxs}, {dxy, dyy, dys}, {dxs, dys, dss}};
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(H);
  if (!(std::abs(d) > 1e-30)) return false;
  for (int k = 0; k < 3; ++k) {
    double m[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] = (b == k) ? -g[a] : H[a][b];
    offset[k] = det3(m) / d;
    if (!(std::abs(offset[k]) <= surf_detail::kMaxRefineOffset)) return false;
  }
  value = v + 0.5 * (g[0] * offset[0] + g[1] * offset[1] + g[2] * offset[2]);
  return true;
}

// Strict maximum of the 26 neighbours in the three layers.
bool IsLocalMax(const ResponseLayer& lo, const ResponseLayer& mid, const ResponseLayer& hi, int c, int r, float v) {
  const int cols = mid.cols;
  for (const ResponseLayer* layer : {&lo, &mid, &hi}) {
    const float* p = layer->det.data() + std::size_t(r) * cols + c;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc) {
        if (layer == &mid && dr == 0 && dc == 0) continue;
        if (p[dr * cols + dc] >= v) return false;
      }
  }
  return true;
}

// The blobs of the filter pyramid: positions, scales and responses (no orientation yet).
std::vector<cv::KeyPoint> FindBlobs(const SurfParams& params, const IntegralImage& ii, const cv::Mat* mask) {
  std::vector<cv::KeyPoint> keypoints;
  const int n_layers = params.n_octave_layers + 2;
  const float threshold = float(params.hessian_threshold);
  std::vector<ResponseLayer> prev(n_layers), cur(n_layers);
  for (int o = 0; o < params.n_octaves; ++o) {
    const int step = 1 << o;
    // Stop when the largest filter of the octave no longer fits the image.
    if (surf_detail::FilterSize(o, n_layers - 1) > std::min(ii.width(), ii.height())) break;
    for (int i = 0; i < n_layers; ++i) {
      ResponseLayer& layer = cur[i];
      layer.Reset(ii.width(), ii.height(), surf_detail::FilterSize(o, i), step);
      // Octave o's layer i has the filter of octave o-1's layer 2i+1: subsample it instead of recomputing.
      if (o > 0 && 2 * i + 1 < n_layers) {
        const ResponseLayer& src = prev[2 * i + 1];
        for (int r = layer.r_begin; r < layer.r_end; ++r)
          for (int c = layer.c_begin; c < layer.c_end; ++c)
            layer.det[std::size_t(r) * layer.cols + c] = src.at(2 * c, 2 * r);
      } else {
        surf_detail::ComputeResponseLayer(ii, layer);
      }
    }
    // 3x3x3 non-maximum suppression in the inner layers, then sub-sample / sub-scale refinement.
    for (int i = 1; i + 1 < n_layers; ++i) {
      const ResponseLayer &lo = cur[i - 1], &mid = cur[i], &hi = cur[i + 1];
      const int filter = mid.filter_size, filter_step = hi.filter_size - mid.filter_size;
      for (int r = hi.r_begin + 1; r + 1 < hi.r_end; ++r) {
        const float* row = mid.det.data() + std::size_t(r) * mid.cols;
        for (int c = hi.c_begin + 1; c + 1 < hi.c_end; ++c) {
          const float v = row[c];
          if (v <= threshold || !IsLocalMax(lo, mid, hi, c, r, v)) continue;
          double offset[3], value;
          if (!RefineExtremum(lo, mid, hi, c, r, offset, value)) continue;
          const float x = float((c + offset[0]) * step), y = float((r + offset[1]) * step);
          if (mask && mask->at<std::uint8_t>(std::clamp(int(std::lround(y)), 0, mask->rows - 1),
                                             std::clamp(int(std::lround(x)), 0, mask->cols - 1)) == 0)
            continue;
          const float filter_px = float(filter + offset[2] * filter_step);
          const float scale = 1.2f * filter_px / 9.0f;
          keypoints.emplace_back(cv::Point2f(x, y), 9.0f * scale, 0.0f, float(value), o, 0);
        }
      }
    }
    std::swap(prev, cur);
  }
  return keypoints;
}

// Sets the orientation (unless upright) and the sign of the Laplacian of each keypoint.
void Orient(const SurfParams& params, const IntegralImage& ii, std::vector<cv::KeyPoint>& keypoints) {
  for (cv::KeyPoint& kp : keypoints) {
    const float scale = kp.size / 9.0f;
    kp.class_id = surf_detail::LaplacianSign(ii, kp.pt.x, kp.pt.y, scale);
    if (params.upright) {
      kp.angle = 0;
    } else {
      float deg = surf_detail::Orientation(ii, kp.pt.x, kp.pt.y, scale) * 180.0f / surf_detail::kPi;
      if (deg < 0) deg += 360.0f;
      if (deg >= 360.0f) deg -= 360.0f;
      kp.angle = deg;
    }
  }
}

void DescribeOriented(const SurfParams& params, const IntegralImage& ii, const std::vector<cv::KeyPoint>& keypoints,
                      cv::Mat& descriptors) {
  const int size = params.extended ? 128 : 64;
  descriptors.create(int(keypoints.size()), size, CV_32F);
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    const cv::KeyPoint& kp = keypoints[k];
    const float angle = params.upright ? 0.0f : kp.angle * surf_detail::kPi / 180.0f;
    surf_detail::Descriptor(ii, kp.pt.x, kp.pt.y, kp.size / 9.0f, angle, params.extended,
                            descriptors.ptr<float>(int(k)));
  }
}

void Validate(const SurfParams& p) {
  if (!std::isfinite(p.hessian_threshold) || p.hessian_threshold < 0)
    Throw("SURF hessian_threshold = {} must be finite and >= 0", p.hessian_threshold);
  if (p.n_octaves < 1 || p.n_octaves > 12) Throw("SURF n_octaves = {} must be in [1, 12]", p.n_octaves);
  if (p.n_octave_layers < 1 || p.n_octave_layers > 16)
    Throw("SURF n_octave_layers = {} must be in [1, 16]", p.n_octave_layers);
  if (p.max_features < 0) Throw("SURF max_features = {} must be >= 0 (0 = all)", p.max_features);
  if (p.upsample_below_px < 0) Throw("SURF upsample_below_px = {} must be >= 0 (0 = never)", p.upsample_below_px);
}

}  // namespace

cv::Ptr<Surf> Surf::create(double hessian_threshold, int n_octaves, int n_octave_layers, bool extended,
                           bool upright, int max_features, bool upsample) {
  SurfParams p;
  p.hessian_threshold = hessian_threshold;
  p.n_octaves = n_octaves;
  p.n_octave_layers = n_octave_layers;
  p.extended = extended;
  p.upright = upright;
  p.max_features = max_features;
  p.upsample = upsample;
  return create(p);
}

cv::Ptr<Surf> Surf::create(const SurfParams& params) { return cv::makePtr<Surf>(params); }

Surf::Surf(const SurfParams& params) : params_(params) { Validate(params_); }

std::vector<cv::KeyPoint> Surf::Detect(const IntegralImage& integral, const cv::Mat* mask) const {
  std::vector<cv::KeyPoint> keypoints = FindBlobs(params_, integral, mask);
  cv::Mat no_descriptors;
  RetainStrongest(keypoints, no_descriptors, params_.max_features);
  Orient(params_, integral, keypoints);
  return keypoints;
}

void Surf::Describe(const IntegralImage& integral, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const {
  Orient(params_, integral, keypoints);
  DescribeOriented(params_, integral, keypoints, descriptors);
}

void Surf::detectAndCompute(cv::InputArray image, cv::InputArray mask, std::vector<cv::KeyPoint>& keypoints,
                            cv::OutputArray descriptors, bool use_provided_keypoints) {
  // A grey 8-bit image and its integral.
  const cv::Mat input = image.getMat();
  if (input.empty()) Throw("SURF: the image is empty");
  cv::Mat grey;
  if (input.type() == CV_8UC1)
    grey = input;
  else if (input.type() == CV_8UC3)
    cv::cvtColor(input, grey, cv::COLOR_BGR2GRAY);
  else if (input.type() == CV_8UC4)
    cv::cvtColor(input, grey, cv::COLOR_BGRA2GRAY);
  else
    Throw("SURF: image type {} is not 8-bit grey, BGR or BGRA", cv::typeToString(input.type()));
  // With upsampling, everything happens in the 2x image: pixel centre u there is (u + 0.5) / 2 - 0.5 here.
  const bool upsample = params_.upsample || std::max(grey.cols, grey.rows) < params_.upsample_below_px;
  cv::Mat work = grey;
  if (upsample) cv::resize(grey, work, cv::Size(grey.cols * 2, grey.rows * 2), 0, 0, cv::INTER_LINEAR);
  const IntegralImage integral(work.data, work.cols, work.rows, int(work.step));
  const float factor = upsample ? 2.0f : 1.0f;
  auto to_work = [&](cv::KeyPoint& kp) {
    kp.pt = (kp.pt + cv::Point2f(0.5f, 0.5f)) * factor - cv::Point2f(0.5f, 0.5f);
    kp.size *= factor;
  };
  auto to_input = [&](cv::KeyPoint& kp) {
    kp.pt = (kp.pt + cv::Point2f(0.5f, 0.5f)) * (1.0f / factor) - cv::Point2f(0.5f, 0.5f);
    kp.size /= factor;
  };

  if (!use_provided_keypoints) {
    const cv::Mat mask_mat = mask.getMat();
    if (!mask_mat.empty() && (mask_mat.type() != CV_8UC1 || mask_mat.size() != grey.size()))
      Throw("SURF: the mask must be CV_8UC1 of the image size {}x{}, got {} {}x{}", grey.cols, grey.rows,
            cv::typeToString(mask_mat.type()), mask_mat.cols, mask_mat.rows);
    cv::Mat work_mask = mask_mat;
    if (!mask_mat.empty() && upsample) cv::resize(mask_mat, work_mask, work.size(), 0, 0, cv::INTER_NEAREST);
    keypoints = FindBlobs(params_, integral, work_mask.empty() ? nullptr : &work_mask);
    cv::Mat no_descriptors;
    RetainStrongest(keypoints, no_descriptors, params_.max_features);
  } else if (upsample) {
    for (cv::KeyPoint& kp : keypoints) to_work(kp);
  }
  Orient(params_, integral, keypoints);
  cv::Mat out;
  if (descriptors.needed() && !keypoints.empty()) DescribeOriented(params_, integral, keypoints, out);
  if (upsample)
    for (cv::KeyPoint& kp : keypoints) to_input(kp);
  if (!descriptors.needed()) return;
  if (keypoints.empty())
    descriptors.release();
  else
    out.copyTo(descriptors);
}

}  // namespace vsrrt
