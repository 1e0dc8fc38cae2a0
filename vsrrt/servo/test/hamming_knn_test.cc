#include "vsrrt/servo/hamming_knn.h"

#include <opencv2/features2d.hpp>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// Random descriptors with planted near-duplicates, so that both unique and tied distances occur.
cv::Mat RandomDescriptors(int rows, int cols, std::uint64_t seed) {
  cv::Mat m(rows, cols, CV_8U);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(HammingKnnTest, AgreesWithOpenCvBruteForce) {
  for (int cols : {32, 64, 61}) {
    const cv::Mat train = RandomDescriptors(300, cols, 1 + cols);
    cv::Mat query = RandomDescriptors(200, cols, 2 + cols);
    for (int i = 0; i < 100; ++i) {  // half the queries are noisy copies of a train row
      train.row(i * 3).copyTo(query.row(i));
      query.at<std::uint8_t>(i, i % cols) ^= 0x5;
    }
    std::vector<std::vector<cv::DMatch>> expected;
    cv::BFMatcher(cv::NORM_HAMMING).knnMatch(query, train, expected, 2);
    const auto actual = HammingKnn2(query, train);
    ASSERT_EQ(actual.size(), expected.size());
    for (size_t i = 0; i < actual.size(); ++i) {
      ASSERT_EQ(actual[i].size(), 2u);
      EXPECT_EQ(actual[i][0].distance, expected[i][0].distance) << "row " << i;
      EXPECT_EQ(actual[i][1].distance, expected[i][1].distance) << "row " << i;
      if (expected[i][0].distance < expected[i][1].distance) {
        EXPECT_EQ(actual[i][0].trainIdx, expected[i][0].trainIdx) << "row " << i;
      }
      EXPECT_EQ(actual[i][0].queryIdx, int(i));
    }
    for (int i = 0; i < 100; ++i) EXPECT_EQ(actual[i][0].trainIdx, i * 3);
  }
}

TEST(HammingKnnTest, SmallTrainSetsAndBadInput) {
  const cv::Mat one = RandomDescriptors(1, 32, 5);
  const auto r = HammingKnn2(RandomDescriptors(4, 32, 6), one);
  ASSERT_EQ(r.size(), 4u);
  for (const auto& n : r) EXPECT_EQ(n.size(), 1u);
  EXPECT_TRUE(HammingKnn2(RandomDescriptors(3, 32, 7), cv::Mat(0, 32, CV_8U))[0].empty());
  EXPECT_THROW(HammingKnn2(RandomDescriptors(3, 32, 7), RandomDescriptors(3, 16, 8)), Error);
  EXPECT_THROW(HammingKnn2(cv::Mat(3, 32, CV_32F, cv::Scalar(0)), cv::Mat(3, 32, CV_32F, cv::Scalar(0))), Error);
}

}  // namespace
}  // namespace vsrrt
