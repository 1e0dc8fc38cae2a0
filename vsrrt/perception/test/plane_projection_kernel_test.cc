#include "vsrrt/perception/internal/plane_projection_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "vsrrt/perception/test/simd_targets.h"

namespace vsrrt::internal {
namespace {

// 1003 random points (not a multiple of any vector width: the scalar tails run too) and a shuffled subset.
struct Points {
  std::vector<float> xyz;
  std::vector<std::int32_t> indices;
};

Points MakePoints(std::uint64_t seed) {
  Points p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> coord(-2.0f, 2.0f);
  for (int i = 0; i < 3 * 1003; ++i) p.xyz.push_back(coord(rng));
  for (std::int32_t i = 0; i < 1003; ++i)
    if (i % 3 != 1) p.indices.push_back(i);
  std::shuffle(p.indices.begin(), p.indices.end(), rng);
  return p;
}

constexpr float kDirs[3][3] = {{0.6f, 0.8f, 0.0f}, {-0.8f, 0.6f, 0.0f}, {0.0f, 0.0f, 1.0f}};
constexpr float kOffsets[3] = {0.25f, -0.5f, 1.0f};

std::vector<float> Project(const Points& p) {
  const std::size_t n = p.indices.size();
  std::vector<float> out(3 * n, -7.0f);
  float* rows[3] = {out.data(), out.data() + n, out.data() + 2 * n};
  ProjectPoints(p.xyz.data(), p.indices.data(), n, 3, kDirs, kOffsets, rows);
  return out;
}

TEST(PlaneProjectionKernel, ProjectsGatheredPointsAlongEachDirection) {
  const Points p = MakePoints(1);
  const std::vector<float> out = Project(p);
  const std::size_t n = p.indices.size();
  for (std::size_t k = 0; k < n; ++k) {
    const float* q = &p.xyz[3 * std::size_t(p.indices[k])];
    for (int j = 0; j < 3; ++j) {
      const double expected = double(kDirs[j][0]) * q[0] + double(kDirs[j][1]) * q[1] + double(kDirs[j][2]) * q[2] -
                              kOffsets[j];
      EXPECT_NEAR(out[j * n + k], expected, 1e-6) << k << " along " << j;
    }
  }
  // Two directions only: the third row is not touched.
  std::vector<float> two(2 * n), untouched(n, -7.0f);
  float* rows[3] = {two.data(), two.data() + n, untouched.data()};
  ProjectPoints(p.xyz.data(), p.indices.data(), n, 2, kDirs, kOffsets, rows);
  EXPECT_TRUE(std::equal(two.begin(), two.end(), out.begin()));
  EXPECT_TRUE(std::all_of(untouched.begin(), untouched.end(), [](float v) { return v == -7.0f; }));
}

TEST(PlaneProjectionKernel, ExtentsAndMinMaxAreTheExactExtremes) {
  const Points p = MakePoints(2);
  const std::vector<float> out = Project(p);
  const std::size_t n = p.indices.size();
  const float* x = out.data();
  const float* y = out.data() + n;
  const float u0 = 0.28f, u1 = 0.96f;
  std::vector<float> a(n), b(n);
  const Extents2 e = ExtentsAlong(x, y, n, u0, u1, a.data(), b.data());
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(a[k], u0 * x[k] + u1 * y[k]) << k;
    EXPECT_EQ(b[k], u0 * y[k] - u1 * x[k]) << k;
  }
  EXPECT_EQ(e.umin, *std::min_element(a.begin(), a.end()));
  EXPECT_EQ(e.umax, *std::max_element(a.begin(), a.end()));
  EXPECT_EQ(e.wmin, *std::min_element(b.begin(), b.end()));
  EXPECT_EQ(e.wmax, *std::max_element(b.begin(), b.end()));
  const Extents2 without = ExtentsAlong(x, y, n, u0, u1);
  EXPECT_EQ(std::memcmp(&without, &e, sizeof e), 0);
  for (std::size_t len : {std::size_t(1), std::size_t(5), std::size_t(17), n}) {
    float lo, hi;
    MinMaxOf(a.data(), len, &lo, &hi);
    EXPECT_EQ(lo, *std::min_element(a.begin(), a.begin() + std::ptrdiff_t(len))) << len;
    EXPECT_EQ(hi, *std::max_element(a.begin(), a.begin() + std::ptrdiff_t(len))) << len;
  }
}

TEST(PlaneProjectionKernel, SameBitsOnEverySimdTarget) {
  const Points p = MakePoints(3);
  const std::size_t n = p.indices.size();
  std::vector<std::vector<float>> outputs;
  const std::vector<std::string> names = test::OnEverySimdTarget(PlaneProjectionTargetName, [&] {
    std::vector<float> out = Project(p);
    std::vector<float> a(n), b(n);
    const Extents2 e = ExtentsAlong(out.data(), out.data() + n, n, 0.6f, -0.8f, a.data(), b.data());
    out.insert(out.end(), a.begin(), a.end());
    out.insert(out.end(), b.begin(), b.end());
    out.insert(out.end(), {e.umin, e.umax, e.wmin, e.wmax});
    outputs.push_back(std::move(out));
  });
  ASSERT_GE(names.size(), 2u) << "expected a SIMD target and the scalar one";
  for (std::size_t k = 1; k < outputs.size(); ++k)
    EXPECT_EQ(std::memcmp(outputs[k].data(), outputs[0].data(), outputs[0].size() * sizeof(float)), 0)
        << names[k] << " vs " << names[0];
}

}  // namespace
}  // namespace vsrrt::internal
