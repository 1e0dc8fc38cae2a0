#include "vsrrt/sim/texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// cv::RNG is OpenCV's own multiply-with-carry generator: the same numbers on every platform.
std::uint64_t MixSeed(std::uint32_t seed, std::uint32_t salt) {
  std::uint64_t x = (std::uint64_t(seed) << 32) ^ (0x9E3779B97F4A7C15ull * (salt + 1));
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  return x | 1;  // cv::RNG treats 0 as a special state
}

cv::Vec3f HsvToRgb(float h, float s, float v) {  // h in [0, 1)
  h = h - std::floor(h);
  const float f = h * 6;
  const int i = int(f) % 6;
  const float r = f - std::floor(f);
  const float p = v * (1 - s), q = v * (1 - s * r), t = v * (1 - s * (1 - r));
  switch (i) {
    case 0: return {v, t, p};
    case 1: return {q, v, p};
    case 2: return {p, v, t};
    case 3: return {p, q, v};
    case 4: return {t, p, v};
    default: return {v, p, q};
  }
}

cv::Scalar ToScalar(const cv::Vec3f& rgb) { return cv::Scalar(rgb[0] * 255, rgb[1] * 255, rgb[2] * 255); }

// Fractal value noise in [0, 1]: random grids of doubling resolution, bicubically upsampled and summed.
cv::Mat FractalNoise(cv::RNG& rng, int width, int height, int base_cells, int octaves, float persistence) {
  cv::Mat sum(height, width, CV_32F, cv::Scalar(0));
  float amplitude = 1, total = 0;
  int cells = base_cells;
  for (int o = 0; o < octaves; ++o) {
    const int gw = std::max(2, std::min(cells, width)), gh = std::max(2, std::min(cells * height / width + 1, height));
    cv::Mat grid(gh, gw, CV_32F);
    rng.fill(grid, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::Mat up;
    cv::resize(grid, up, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
    sum += amplitude * up;
    total += amplitude;
    amplitude *= persistence;
    cells *= 2;
  }
  sum /= total;
  cv::normalize(sum, sum, 0, 1, cv::NORM_MINMAX);
  return sum;
}

// Maps a scalar field in [0, 1] through a piecewise-linear colour ramp.
cv::Mat ApplyRamp(const cv::Mat& field, const std::vector<cv::Vec3f>& ramp) {
  cv::Mat out(field.size(), CV_8UC3);
  const int n = int(ramp.size()) - 1;
  for (int y = 0; y < field.rows; ++y) {
    const float* f = field.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < field.cols; ++x) {
      const float t = std::clamp(f[x], 0.0f, 1.0f) * n;
      const int i = std::min(int(t), n - 1);
      const float a = t - i;
      const cv::Vec3f c = ramp[i] * (1 - a) + ramp[i + 1] * a;
      o[x] = cv::Vec3b(cv::saturate_cast<uchar>(c[0] * 255), cv::saturate_cast<uchar>(c[1] * 255),
                       cv::saturate_cast<uchar>(c[2] * 255));
    }
  }
  return out;
}

std::string RandomWord(cv::RNG& rng) {
  static const char kChars[] = "ABCDEFGHJKLMNPQRSTUVWXYZ0123456789abcdefghkmnpqrstuvwxyz#&%+";
  const int length = 2 + rng.uniform(0, 7);
  std::string word;
  for (int i = 0; i < length; ++i) word += kChars[rng.uniform(0, int(sizeof(kChars)) - 1)];
  return word;
}

// Shapes, strokes and text-like marks drawn over a background; colours from the palette or contrasting.
// `feature` [texel] sets the size of the largest marks; their number grows with the area in features^2.
void DrawMarks(cv::RNG& rng, cv::Mat& img, const std::vector<cv::Vec3f>& palette, double density, bool muted,
               double feature) {
  const int w = img.cols, h = img.rows;
  const double side = feature;
  const double area_scale = double(w) * h / (feature * feature);
  auto colour = [&]() {
    if (!muted && rng.uniform(0.0, 1.0) < 0.35) {
      // A contrasting random colour (hue anywhere, bright or dark).
      return ToScalar(HsvToRgb(float(rng.uniform(0.0, 1.0)), float(rng.uniform(0.4, 1.0)),
                               rng.uniform(0.0, 1.0) < 0.5 ? float(rng.uniform(0.05, 0.3)) : float(rng.uniform(0.7, 1.0))));
    }
    cv::Vec3f c = palette[rng.uniform(0, int(palette.size()))];
    const float k = float(rng.uniform(0.4, 1.4));
    return ToScalar(cv::Vec3f(std::min(1.f, c[0] * k), std::min(1.f, c[1] * k), std::min(1.f, c[2] * k)));
  };
  const int mx = int(side / 10);
  auto point = [&]() { return cv::Point(rng.uniform(-mx, w + mx), rng.uniform(-mx, h + mx)); };
  auto size = [&]() {  // log-uniform between side/40 and side/5
    return int(side / 40 * std::exp(rng.uniform(0.0, std::log(8.0))));
  };

  const int num_shapes = int((25 + rng.uniform(0, 30)) * density * area_scale);
  for (int i = 0; i < num_shapes; ++i) {
    const cv::Scalar c = colour();
    const int thickness = rng.uniform(0.0, 1.0) < 0.6 ? cv::FILLED : 1 + rng.uniform(0, 4);
    const cv::Point p = point();
    const int s = std::max(2, size());
    switch (rng.uniform(0, 5)) {
      case 0:
        cv::circle(img, p, s, c, thickness, cv::LINE_AA);
        break;
      case 1: {
        const cv::RotatedRect r(p, cv::Size2f(float(s * rng.uniform(0.5, 2.0)), float(s * rng.uniform(0.5, 2.0))),
                                float(rng.uniform(0.0, 180.0)));
        cv::Point2f corners[4];
        r.points(corners);
        std::vector<cv::Point> poly(corners, corners + 4);
        if (thickness == cv::FILLED) {
          cv::fillConvexPoly(img, poly, c, cv::LINE_AA);
        } else {
          cv::polylines(img, poly, true, c, thickness, cv::LINE_AA);
        }
        break;
      }
      case 2: {
        std::vector<cv::Point> tri;
        for (int k = 0; k < 3; ++k) tri.push_back(p + cv::Point(rng.uniform(-s, s + 1), rng.uniform(-s, s + 1)));
        if (thickness == cv::FILLED) {
          cv::fillConvexPoly(img, tri, c, cv::LINE_AA);
        } else {
          cv::polylines(img, tri, true, c, thickness, cv::LINE_AA);
        }
        break;
      }
      case 3:
        cv::ellipse(img, p, cv::Size(s, std::max(1, int(s * rng.uniform(0.2, 0.9)))), rng.uniform(0.0, 180.0), 0,
                    rng.uniform(180.0, 360.0), c, thickness, cv::LINE_AA);
        break;
      default: {  // a small checker or stripe patch
        const int cell = std::max(2, s / 3);
        const cv::Scalar c2 = colour();
        for (int gy = 0; gy < 3; ++gy) {
          for (int gx = 0; gx < 3; ++gx) {
            cv::rectangle(img, cv::Rect(p.x + gx * cell, p.y + gy * cell, cell, cell), (gx + gy) % 2 ? c : c2, cv::FILLED);
          }
        }
      }
    }
  }

  const int num_strokes = int((8 + rng.uniform(0, 12)) * density * area_scale);
  for (int i = 0; i < num_strokes; ++i) {
    std::vector<cv::Point> line{point()};
    const int segments = 1 + rng.uniform(0, 4);
    for (int k = 0; k < segments; ++k) {
      line.push_back(line.back() + cv::Point(rng.uniform(-int(side / 4), int(side / 4) + 1),
                                             rng.uniform(-int(side / 4), int(side / 4) + 1)));
    }
    cv::polylines(img, line, false, colour(), 1 + rng.uniform(0, 3), cv::LINE_AA);
  }

  static const int kFonts[] = {cv::FONT_HERSHEY_SIMPLEX, cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_COMPLEX,
                               cv::FONT_HERSHEY_TRIPLEX, cv::FONT_HERSHEY_PLAIN};
  const int num_words = int((10 + rng.uniform(0, 12)) * density * area_scale);
  for (int i = 0; i < num_words; ++i) {
    const double scale = side / 256.0 * rng.uniform(0.3, 1.1);
    cv::putText(img, RandomWord(rng), point(), kFonts[rng.uniform(0, 5)], scale, colour(),
                std::max(1, int(scale * rng.uniform(1.0, 2.5))), cv::LINE_AA);
  }
}

cv::Mat ObjectFace(cv::RNG& rng, int width, int height, float hue) {
  // A palette around the object's dominant hue (shared by its faces), plus one accent.
  std::vector<cv::Vec3f> palette;
  for (int i = 0; i < 5; ++i) {
    palette.push_back(HsvToRgb(hue + float(rng.uniform(-0.12, 0.12)), float(rng.uniform(0.35, 1.0)),
                               float(rng.uniform(0.2, 1.0))));
  }
  palette.push_back(HsvToRgb(hue + 0.5f, float(rng.uniform(0.5, 1.0)), float(rng.uniform(0.5, 1.0))));
  cv::Mat img = ApplyRamp(FractalNoise(rng, width, height, 3, 6, 0.6f), palette);
  DrawMarks(rng, img, palette, 1.0, false, std::min(width, height));
  // Fine speckle for texture at the smallest scale.
  cv::Mat speckle(img.size(), CV_8UC3);
  rng.fill(speckle, cv::RNG::UNIFORM, 0, 40);
  cv::subtract(img, speckle, img);
  return img;
}

cv::Mat WoodFace(cv::RNG& rng, int width, int height) {
  // Grain runs along x; rings are warped by low-frequency noise.
  const float hue = float(rng.uniform(0.05, 0.10));
  const cv::Mat warp = FractalNoise(rng, width, height, 2, 4, 0.5f);
  const cv::Mat fine = FractalNoise(rng, width, height, 16, 4, 0.6f);
  const double rings = rng.uniform(18.0, 30.0);
  cv::Mat field(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    const float* wp = warp.ptr<float>(y);
    const float* fp = fine.ptr<float>(y);
    float* out = field.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      const double v = double(y) / height * rings + 6.0 * wp[x] + 0.15 * double(x) / width * rings;
      const double ring = 0.5 + 0.5 * std::sin(2 * M_PI * v);
      out[x] = float(0.55 * std::pow(ring, 3.0) + 0.45 * fp[x]);
    }
  }
  std::vector<cv::Vec3f> ramp{HsvToRgb(hue, 0.75f, 0.28f), HsvToRgb(hue, 0.65f, 0.45f), HsvToRgb(hue + 0.01f, 0.55f, 0.62f),
                              HsvToRgb(hue + 0.02f, 0.45f, 0.75f)};
  cv::Mat img = ApplyRamp(field, ramp);
  // Knots.
  const int knots = 3 + rng.uniform(0, 5);
  for (int i = 0; i < knots; ++i) {
    const cv::Point p(rng.uniform(0, width), rng.uniform(0, height));
    const int r = int(std::min(width, height) * rng.uniform(0.01, 0.03));
    for (int k = 3; k >= 1; --k) {
      cv::ellipse(img, p, cv::Size(r * k, std::max(1, r * k / 3)), rng.uniform(-10.0, 10.0), 0, 360,
                  ToScalar(ramp[3 - k]), cv::FILLED, cv::LINE_AA);
    }
  }
  // Scratches, stains and a few printed marks: small, sparse and muted (objects must stand out).
  DrawMarks(rng, img, ramp, 0.25, true, std::min(width, height) / 3.0);
  return img;
}

cv::Mat FloorFace(cv::RNG& rng, int width, int height) {
  const cv::Mat mottled = FractalNoise(rng, width, height, 4, 6, 0.65f);
  std::vector<cv::Vec3f> ramp{{0.25f, 0.25f, 0.27f}, {0.42f, 0.42f, 0.44f}, {0.55f, 0.54f, 0.52f}};
  cv::Mat img = ApplyRamp(mottled, ramp);
  const int tiles = 4;
  for (int i = 1; i < tiles; ++i) {
    cv::line(img, cv::Point(i * width / tiles, 0), cv::Point(i * width / tiles, height), cv::Scalar(30, 30, 30), 2);
    cv::line(img, cv::Point(0, i * height / tiles), cv::Point(width, i * height / tiles), cv::Scalar(30, 30, 30), 2);
  }
  return img;
}

// The dominant hue of an object texture, from its seed alone.
float ObjectHue(std::uint32_t seed) {
  cv::RNG rng(MixSeed(seed, 999));
  return float(rng.uniform(0.0, 1.0));
}

cv::Mat Generate(cv::RNG& rng, int width, int height, TextureStyle style, float hue) {
  switch (style) {
    case TextureStyle::kWood: return WoodFace(rng, width, height);
    case TextureStyle::kFloor: return FloorFace(rng, width, height);
    default: return ObjectFace(rng, width, height, hue);
  }
}

ImageU8 ToImage(const cv::Mat& m) {
  ImageU8 out(m.cols, m.rows, 3);
  for (int y = 0; y < m.rows; ++y) std::copy_n(m.ptr<uchar>(y), size_t(m.cols) * 3, &out.at(0, y));
  return out;
}

}  // namespace

ImageU8 GenerateTexture(std::uint32_t seed, int width, int height, TextureStyle style) {
  if (width <= 0 || height <= 0) Throw("texture size {}x{} must be positive", width, height);
  cv::RNG rng(MixSeed(seed, 1000 + int(style)));
  return ToImage(Generate(rng, width, height, style, ObjectHue(seed)));
}

ImageU8 GenerateCubeTexture(std::uint32_t seed, int face_size, TextureStyle style) {
  if (face_size <= 0) Throw("cube texture face size {} must be positive", face_size);
  cv::Mat all(6 * face_size, face_size, CV_8UC3);
  for (int face = 0; face < 6; ++face) {
    cv::RNG rng(MixSeed(seed, std::uint32_t(face) * 7 + 1 + int(style) * 100));
    Generate(rng, face_size, face_size, style, ObjectHue(seed)).copyTo(all(cv::Rect(0, face * face_size, face_size, face_size)));
  }
  return ToImage(all);
}

}  // namespace vsrrt
