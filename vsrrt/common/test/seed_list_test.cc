#include "vsrrt/common/seed_list.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/expect_error.h"

namespace vsrrt {
namespace {

// ---- seed lists ----
TEST(ParseSeedListTest, RangesAndSingleSeedsInTheOrderGiven) {
  const auto all = ParseSeedList("0-99");
  ASSERT_EQ(all.size(), 100u);
  for (std::uint64_t i = 0; i < 100; ++i) EXPECT_EQ(all[i], i);
  EXPECT_EQ(ParseSeedList("0,3,7-9"), (std::vector<std::uint64_t>{0, 3, 7, 8, 9}));
  EXPECT_EQ(ParseSeedList(" 12 , 4-4, 2 "), (std::vector<std::uint64_t>{12, 4, 2}));
  EXPECT_EQ(ParseSeedList("18446744073709551615"), (std::vector<std::uint64_t>{18446744073709551615ull}));
}

TEST(ParseSeedListTest, BadListsAreNamedWithTheOffendingItem) {
  EXPECT_THROW_WITH(ParseSeedList(""), "empty");
  EXPECT_THROW_WITH(ParseSeedList("  "), "empty");
  EXPECT_THROW_WITH(ParseSeedList("a"), "'a' is not a non-negative integer");
  EXPECT_THROW_WITH(ParseSeedList("0,x-3"), "'x-3'");
  EXPECT_THROW_WITH(ParseSeedList("-3"), "'-3'");
  EXPECT_THROW_WITH(ParseSeedList("1-"), "'1-'");
  EXPECT_THROW_WITH(ParseSeedList("1-2-3"), "'1-2-3'");
  EXPECT_THROW_WITH(ParseSeedList("1.5"), "'1.5'");
  EXPECT_THROW_WITH(ParseSeedList("9-7"), "range '9-7' ends below its start");
  EXPECT_THROW_WITH(ParseSeedList("1,1"), "seed 1 is given twice");
  EXPECT_THROW_WITH(ParseSeedList("0-5,3"), "seed 3 is given twice");
  EXPECT_THROW_WITH(ParseSeedList("1,"), "empty item");
  EXPECT_THROW_WITH(ParseSeedList(",1"), "empty item");
  EXPECT_THROW_WITH(ParseSeedList("1,,2"), "empty item");
  EXPECT_THROW_WITH(ParseSeedList("99999999999999999999999"), "too large");
  EXPECT_THROW_WITH(ParseSeedList("0-10", 10), "more than 10 seeds");
  EXPECT_THROW_WITH(ParseSeedList("0-5,6-11", 10), "more than 10 seeds");
  EXPECT_THROW_WITH(ParseSeedList("0-18446744073709551615"), "more than 100000 seeds");
  EXPECT_EQ(ParseSeedList("0-9", 10).size(), 10u);
}

}  // namespace
}  // namespace vsrrt
