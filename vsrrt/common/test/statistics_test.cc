#include "vsrrt/common/statistics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(StatisticsTest, QuantilesInterpolateBetweenOrderStatistics) {
  // Sorted 1 2 3 4 5 10: h = q (n - 1) = 0.5, 2.5, 4.5.
  EXPECT_DOUBLE_EQ(Quantile({10, 1, 4, 2, 5, 3}, 0.1), 1.5);
  EXPECT_DOUBLE_EQ(Quantile({10, 1, 4, 2, 5, 3}, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(Quantile({10, 1, 4, 2, 5, 3}, 0.9), 7.5);
  EXPECT_DOUBLE_EQ(Quantile({10, 1, 4, 2, 5, 3}, 0.0), 1);
  EXPECT_DOUBLE_EQ(Quantile({10, 1, 4, 2, 5, 3}, 1.0), 10);
  EXPECT_DOUBLE_EQ(Quantile({7}, 0.9), 7);
  // p90 of 0..9 is 8.1: not the nearest rank (8 or 9) some benches used before.
  EXPECT_DOUBLE_EQ(Quantile({9, 8, 7, 6, 5, 4, 3, 2, 1, 0}, 0.9), 8.1);
  // The same as NumPy's default: numpy.percentile([1, 2, 3, 4], 25) == 1.75.
  EXPECT_DOUBLE_EQ(Quantile({4, 3, 2, 1}, 0.25), 1.75);
  // An infinite value only matters where it is interpolated with.
  EXPECT_DOUBLE_EQ(Quantile({1, 2, kInf}, 0.5), 2);
  EXPECT_EQ(Quantile({1, 2, kInf}, 0.75), kInf);
}

TEST(StatisticsTest, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({-1}), -1);
}

TEST(StatisticsTest, FiniteMedianSkipsWhatIsNotANumber) {
  EXPECT_DOUBLE_EQ(FiniteMedian({NAN, 5, kInf, 1, -kInf, 3}), 3);
  EXPECT_TRUE(std::isnan(FiniteMedian({})));
  EXPECT_TRUE(std::isnan(FiniteMedian({NAN, kInf})));
  EXPECT_EQ(FiniteValues({1, NAN, 2, -kInf}), (std::vector<double>{1, 2}));
}

TEST(StatisticsTest, BadInputThrows) {
  EXPECT_THROW(Quantile({}, 0.5), Error);
  EXPECT_THROW(Median({}), Error);
  EXPECT_THROW(Quantile({1}, 1.5), Error);
  EXPECT_THROW(Quantile({1}, -0.1), Error);
  EXPECT_THROW(Quantile({1}, NAN), Error);
  EXPECT_THROW(Quantile({1, NAN}, 0.5), Error);
}

}  // namespace
}  // namespace vsrrt
