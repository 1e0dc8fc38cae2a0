#include "vsrrt/servo/integral_image.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace vsrrt {
namespace {

std::vector<std::uint8_t> RandomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pixel(0, 255);
  std::vector<std::uint8_t> image(std::size_t(w) * h);
  for (auto& p : image) p = std::uint8_t(pixel(rng));
  return image;
}

std::int64_t NaiveSum(const std::vector<std::uint8_t>& image, int w, int x0, int y0, int x1, int y1) {
  std::int64_t sum = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += image[std::size_t(y) * w + x];
  return sum;
}

TEST(IntegralImageTest, BoxSumsEqualNaiveSums) {
  const int w = 37, h = 23;
  const auto image = RandomImage(w, h, 7);
  const IntegralImage ii(image.data(), w, h, w);
  EXPECT_EQ(ii.width(), w);
  EXPECT_EQ(ii.height(), h);
  EXPECT_EQ(ii.row_stride(), w + 1);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    int x0 = int(rng() % (w + 1)), x1 = int(rng() % (w + 1)), y0 = int(rng() % (h + 1)), y1 = int(rng() % (h + 1));
    if (x0 > x1) std::swap(x0, x1);
    if (y0 > y1) std::swap(y0, y1);
    ASSERT_EQ(ii.BoxSum(x0, y0, x1, y1), NaiveSum(image, w, x0, y0, x1, y1)) << x0 << " " << y0 << " " << x1 << " " << y1;
  }
  EXPECT_EQ(ii.BoxSum(0, 0, w, h), NaiveSum(image, w, 0, 0, w, h));
  EXPECT_EQ(ii.at(0, 5), 0u);
  EXPECT_EQ(ii.at(5, 0), 0u);
}

TEST(IntegralImageTest, HonoursTheRowStride) {
  const int w = 10, h = 6, stride = 16;
  auto padded = RandomImage(stride, h, 11);
  std::vector<std::uint8_t> packed(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) packed[std::size_t(y) * w + x] = padded[std::size_t(y) * stride + x];
  const IntegralImage a(padded.data(), w, h, stride), b(packed.data(), w, h, w);
  for (int y = 0; y <= h; ++y)
    for (int x = 0; x <= w; ++x) EXPECT_EQ(a.at(x, y), b.at(x, y));
}

TEST(IntegralImageTest, ClippedBoxSumIntersectsWithTheImage) {
  const int w = 12, h = 9;
  const auto image = RandomImage(w, h, 5);
  const IntegralImage ii(image.data(), w, h, w);
  EXPECT_EQ(ii.ClippedBoxSum(-5, -5, 4, 3), NaiveSum(image, w, 0, 0, 4, 3));
  EXPECT_EQ(ii.ClippedBoxSum(8, 6, 30, 30), NaiveSum(image, w, 8, 6, w, h));
  EXPECT_EQ(ii.ClippedBoxSum(-10, -10, -1, -1), 0);
  EXPECT_EQ(ii.ClippedBoxSum(20, 0, 30, 5), 0);
}

// The table wraps around 2^32 on a big bright image; box sums stay exact.
TEST(IntegralImageTest, BoxSumsStayExactWhenTheTableWrapsAround) {
  const int w = 4200, h = 4100;  // 255 w h = 4.39e9 > 2^32
  const std::vector<std::uint8_t> image(std::size_t(w) * h, 255);
  const IntegralImage ii(image.data(), w, h, w);
  EXPECT_NE(std::uint64_t(ii.at(w, h)), 255ull * w * h);  // it did wrap
  EXPECT_EQ(ii.BoxSum(w - 100, h - 50, w, h), 255 * 100 * 50);
  EXPECT_EQ(ii.BoxSum(10, h - 3, 3000, h), 255 * 2990 * 3);
}

// The library's summed-area table as the oracle.
TEST(IntegralImageTest, MatchesOpenCvIntegral) {
  const int w = 64, h = 48;
  auto image = RandomImage(w, h, 9);
  const cv::Mat mat(h, w, CV_8UC1, image.data());
  cv::Mat reference;
  cv::integral(mat, reference, CV_32S);
  const IntegralImage ii(image.data(), w, h, w);
  for (int y = 0; y <= h; ++y)
    for (int x = 0; x <= w; ++x) ASSERT_EQ(std::int64_t(ii.at(x, y)), reference.at<std::int32_t>(y, x));
}

TEST(IntegralImageTest, EmptyImage) {
  const IntegralImage ii(nullptr, 0, 0, 0);
  EXPECT_TRUE(ii.empty());
  EXPECT_EQ(ii.BoxSum(0, 0, 0, 0), 0);
}

}  // namespace
}  // namespace vsrrt
