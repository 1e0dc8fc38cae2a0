#include "vsrrt/sim/depth_noise.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

TEST(DepthNoiseTest, DisabledIsANoOp) {
  ImageF depth(8, 8, 1, 1.5f);
  const ImageF before = depth;
  ApplyDepthNoise(DepthNoise{}, 0, &depth);
  EXPECT_EQ(depth.data, before.data);
}

TEST(DepthNoiseTest, SigmaGrowsWithDepthAndIsDeterministic) {
  DepthNoise noise;
  noise.enabled = true;
  noise.sigma_base = 0.001;
  noise.sigma_quadratic = 0.002;
  noise.seed = 42;
  for (float z : {1.0f, 2.0f}) {
    ImageF a(200, 200, 1, z), b(200, 200, 1, z), c(200, 200, 1, z);
    ApplyDepthNoise(noise, 3, &a);
    ApplyDepthNoise(noise, 3, &b);
    ApplyDepthNoise(noise, 4, &c);
    EXPECT_EQ(a.data, b.data);
    EXPECT_NE(a.data, c.data);
    double sum = 0, sum2 = 0;
    for (float x : a.data) {
      sum += x - z;
      sum2 += (x - z) * (x - z);
    }
    const double n = a.data.size(), mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
    const double expected = 0.001 + 0.002 * z * z;
    EXPECT_NEAR(mean, 0, 4 * expected / std::sqrt(n));
    EXPECT_NEAR(sigma, expected, 0.03 * expected);
  }
}

TEST(DepthNoiseTest, DropoutAndNanPixels) {
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout = 0.25;
  ImageF depth(100, 100, 1, 1.0f);
  depth.at(0, 0) = std::numeric_limits<float>::quiet_NaN();
  ApplyDepthNoise(noise, 0, &depth);
  int nan = 0;
  for (float z : depth.data) nan += std::isnan(z);
  EXPECT_TRUE(std::isnan(depth.at(0, 0)));
  EXPECT_NEAR(nan / 10000.0, 0.25, 0.02);
  noise.dropout = 2;
  EXPECT_THROW(ApplyDepthNoise(noise, 0, &depth), Error);
}

}  // namespace
}  // namespace vsrrt
