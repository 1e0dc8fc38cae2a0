#include "vsrrt/perception/internal/back_projection_kernel.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vsrrt/perception/test/simd_targets.h"

namespace vsrrt::internal {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint8_t kInvalid = 7, kCropped = 9;

struct Output {
  std::vector<float> points;
  std::vector<std::uint8_t> labels;
  std::vector<std::int32_t> candidates;
  BackProjectionCounts counts;
};

Output RunKernel(const BackProjection& in, std::size_t n) {
  Output o;
  o.points.assign(3 * n, -1.0f);
  o.labels.assign(n, 0);
  o.candidates.assign(n, -1);
  o.counts = BackProjectPixels(in, 0, n, o.points.data(), o.labels.data(), o.candidates.data());
  o.candidates.resize(std::size_t(o.counts.candidates));
  return o;
}

// A camera 1 m above the origin looking down (camera z = world -z), a crop box around the origin, and depths
// that are valid, zero, negative, NaN, infinite and so large that the point overflows.
struct Frame {
  std::vector<float> depth, rays;
  BackProjection in;
};

Frame MakeFrame(std::size_t n, std::uint64_t seed) {
  Frame f;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> ray(-0.6f, 0.6f), z(0.2f, 2.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  for (std::size_t i = 0; i < n; ++i) {
    f.rays.push_back(ray(rng));
    f.rays.push_back(ray(rng));
    const int k = kind(rng);
    f.depth.push_back(k == 0   ? 0.0f
                      : k == 1 ? std::numeric_limits<float>::quiet_NaN()
                      : k == 2 ? kInf
                      : k == 3 ? -0.5f
                      : k == 4 ? (i % 2 ? 3.4e38f : 2e38f)
                               : z(rng));
    if (k == 4 && i % 2) f.rays[2 * i] = 2.0f;  // 2 x 3.4e38 overflows to inf
  }
  const float R[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
  std::memcpy(f.in.R_WC, R, sizeof R);
  f.in.p_WC[2] = 1.0f;
  for (int a = 0; a < 3; ++a) {
    f.in.lo[a] = -0.3f;
    f.in.hi[a] = 0.3f;
  }
  f.in.lo[2] = 0.0f;
  f.in.hi[2] = 0.5f;
  f.in.invalid_label = kInvalid;
  f.in.cropped_label = kCropped;
  f.in.depth = f.depth.data();
  f.in.rays = f.rays.data();
  return f;
}

TEST(BackProjectionKernel, KnownPointsLabelsAndCandidates) {
  const std::size_t n = 1003;  // not a multiple of any vector width: the scalar tail runs too
  const Frame f = MakeFrame(n, 1);
  const Output o = RunKernel(f.in, n);
  std::vector<std::int32_t> expected_candidates;
  int finite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float z = f.depth[i];
    const float* p = &o.points[3 * i];
    if (!(z > 0 && z < kInf)) {
      EXPECT_TRUE(std::isnan(p[0]) && std::isnan(p[1]) && std::isnan(p[2])) << i;
      EXPECT_EQ(o.labels[i], kInvalid) << i;
      continue;
    }
    // The world point of the ray (x, y, 1) at depth z seen from (0, 0, 1) looking down.
    const double x = double(f.rays[2 * i]) * z, y = -double(f.rays[2 * i + 1]) * z, w = 1.0 - z;
    if (z > 1e38f) {  // finite or overflowed: cropped exactly when finite, never a candidate
      const bool is_finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
      EXPECT_EQ(o.labels[i], is_finite ? kCropped : kInvalid) << i;
      finite += is_finite;
      continue;
    }
    EXPECT_NEAR(p[0], x, 1e-6) << i;
    EXPECT_NEAR(p[1], y, 1e-6) << i;
    EXPECT_NEAR(p[2], w, 1e-6) << i;
    ++finite;
    const bool inside = std::abs(p[0]) <= 0.3f && std::abs(p[1]) <= 0.3f && p[2] >= 0 && p[2] <= 0.5f;
    EXPECT_EQ(o.labels[i], inside ? kInvalid : kCropped) << i;
    if (inside) expected_candidates.push_back(std::int32_t(i));
  }
  EXPECT_EQ(o.counts.finite, finite);
  EXPECT_EQ(o.candidates, expected_candidates);
  EXPECT_GT(expected_candidates.size(), 50u);
  EXPECT_LT(expected_candidates.size(), n / 2);
}

TEST(BackProjectionKernel, SameBitsOnEverySimdTarget) {
  const std::size_t n = 4099;
  const Frame f = MakeFrame(n, 2);
  std::vector<Output> outputs;
  const std::vector<std::string> names =
      test::OnEverySimdTarget(BackProjectionTargetName, [&] { outputs.push_back(RunKernel(f.in, n)); });
  ASSERT_GE(names.size(), 2u) << "expected a SIMD target and the scalar one";
  for (std::size_t k = 1; k < outputs.size(); ++k) {
    EXPECT_EQ(std::memcmp(outputs[k].points.data(), outputs[0].points.data(), 3 * n * sizeof(float)), 0)
        << names[k] << " vs " << names[0];
    EXPECT_EQ(outputs[k].labels, outputs[0].labels) << names[k];
    EXPECT_EQ(outputs[k].candidates, outputs[0].candidates) << names[k];
    EXPECT_EQ(outputs[k].counts.finite, outputs[0].counts.finite) << names[k];
  }
  std::string list;
  for (const auto& s : names) list += s + "; ";
  std::printf("[ info ] targets: %s\n", list.c_str());
}

}  // namespace
}  // namespace vsrrt::internal
