#include "vsrrt/sim/texture.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

cv::Mat Grey(const ImageU8& img, int row0 = 0, int rows = -1) {
  if (rows < 0) rows = img.height;
  cv::Mat rgb(rows, img.width, CV_8UC3, const_cast<std::uint8_t*>(&img.data[size_t(row0) * img.width * 3]));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  return grey;
}

int OrbFeatures(const cv::Mat& grey) {
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(2000)->detect(grey, keypoints);
  return int(keypoints.size());
}

TEST(TextureTest, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const ImageU8 a = GenerateTexture(7, 128, 96);
  const ImageU8 b = GenerateTexture(7, 128, 96);
  const ImageU8 c = GenerateTexture(8, 128, 96);
  ASSERT_EQ(a.width, 128);
  ASSERT_EQ(a.height, 96);
  ASSERT_EQ(a.channels, 3);
  EXPECT_EQ(a.data, b.data);
  EXPECT_NE(a.data, c.data);
}

TEST(TextureTest, CubeFacesAllDiffer) {
  const ImageU8 cube = GenerateCubeTexture(3, 64);
  ASSERT_EQ(cube.width, 64);
  ASSERT_EQ(cube.height, 6 * 64);
  const size_t face_bytes = size_t(64) * 64 * 3;
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      EXPECT_FALSE(std::equal(cube.data.begin() + i * face_bytes, cube.data.begin() + (i + 1) * face_bytes,
                              cube.data.begin() + j * face_bytes))
          << "faces " << i << " and " << j;
    }
  }
}

TEST(TextureTest, RichInKeypoints) {
  // Every style carries structure at many scales; object textures the most.
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    EXPECT_GE(OrbFeatures(Grey(GenerateTexture(seed, 256, 256, TextureStyle::kObject))), 300) << "seed " << seed;
  }
  EXPECT_GE(OrbFeatures(Grey(GenerateTexture(1000, 512, 512, TextureStyle::kWood))), 200);
}

TEST(TextureTest, StylesLookDifferent) {
  // Object textures are saturated, wood is muted brown: mean saturation tells them apart.
  auto mean_saturation = [](const ImageU8& img) {
    double sum = 0;
    for (size_t i = 0; i < img.data.size(); i += 3) {
      const int mx = std::max({img.data[i], img.data[i + 1], img.data[i + 2]});
      const int mn = std::min({img.data[i], img.data[i + 1], img.data[i + 2]});
      sum += mx > 0 ? double(mx - mn) / mx : 0;
    }
    return sum / (img.data.size() / 3);
  };
  const double floor = mean_saturation(GenerateTexture(5, 128, 128, TextureStyle::kFloor));
  EXPECT_LT(floor, 0.15);
  EXPECT_GT(mean_saturation(GenerateTexture(5, 128, 128, TextureStyle::kObject)), floor);
}

TEST(TextureTest, RejectsBadSizes) {
  EXPECT_THROW(GenerateTexture(1, 0, 10), Error);
  EXPECT_THROW(GenerateCubeTexture(1, -1), Error);
}

}  // namespace
}  // namespace vsrrt
