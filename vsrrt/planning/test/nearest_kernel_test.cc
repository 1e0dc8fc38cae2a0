// The nearest-neighbour scan of FastRRTConnect's trees: the nearest state by brute force in double, the
// lowest index among equals, the same index on every SIMD target.
#include "vsrrt/planning/internal/nearest_kernel.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string>
#include <vector>

#include "vsrrt/planning/internal/batch_kernel.h"

namespace vsrrt::internal {
namespace {

constexpr int kDim = 14;

std::vector<std::vector<double>> RandomStates(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<std::vector<double>> out(n, std::vector<double>(kDim));
  for (auto& q : out)
    for (double& v : q) v = u(rng);
  return out;
}

double SquaredDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0;
  for (int k = 0; k < kDim; ++k) d2 += (a[k] - b[k]) * (a[k] - b[k]);
  return d2;
}

TEST(NearestBlocks, FindsTheNearestStateOfAnyTreeSize) {
  std::mt19937_64 rng(3);
  for (int n : {1, 15, 16, 17, 100, 1001}) {
    const auto states = RandomStates(n, rng);
    NearestBlocks blocks(kDim);
    for (const auto& q : states) blocks.Add(q.data());
    ASSERT_EQ(blocks.size(), n);
    for (const auto& query : RandomStates(200, rng)) {
      int best = 0;
      for (int i = 1; i < n; ++i)
        if (SquaredDistance(states[i], query) < SquaredDistance(states[best], query)) best = i;
      const int found = blocks.Nearest(query.data());
      ASSERT_GE(found, 0);
      ASSERT_LT(found, n);
      // The float distance may swap two states within its rounding of each other, no more.
      EXPECT_LE(SquaredDistance(states[found], query), SquaredDistance(states[best], query) * (1 + 1e-5)) << n;
    }
  }
}

TEST(NearestBlocks, EqualDistancesGiveTheLowestIndex) {
  NearestBlocks blocks(kDim);
  const std::vector<double> far(kDim, 2.0), twin(kDim, 0.5);
  for (int i = 0; i < 40; ++i) blocks.Add(i == 21 || i == 37 ? twin.data() : far.data());
  const std::vector<double> query(kDim, 0.0);
  EXPECT_EQ(blocks.Nearest(query.data()), 21);
  EXPECT_EQ(blocks.Nearest(far.data()), 0);
}

TEST(NearestBlocks, SameIndexOnEverySimdTarget) {
  std::mt19937_64 rng(11);
  // Many near-equal distances: states on a coarse grid, queries too.
  std::vector<std::vector<double>> states(700, std::vector<double>(kDim)), queries(300, std::vector<double>(kDim));
  std::uniform_int_distribution<int> cell(-2, 2);
  for (auto* set : {&states, &queries})
    for (auto& q : *set)
      for (double& v : q) v = 0.25 * cell(rng) + 1e-7 * cell(rng);
  std::vector<std::vector<int>> found;
  std::vector<std::string> names;
  for (std::int64_t target : BatchTargets()) {
    UseBatchTargetForTest(target);
    names.push_back(BatchTargetName());
    NearestBlocks blocks(kDim);
    for (const auto& q : states) blocks.Add(q.data());
    std::vector<int> f;
    for (const auto& q : queries) f.push_back(blocks.Nearest(q.data()));
    found.push_back(f);
  }
  UseBatchTargetForTest(0);
  ASSERT_GE(names.size(), 2u) << "expected a SIMD target and the scalar one";
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "each target must really run";
  for (std::size_t t = 1; t < found.size(); ++t) EXPECT_EQ(found[t], found[0]) << names[t] << " vs " << names[0];
}

}  // namespace
}  // namespace vsrrt::internal
