#pragma once
// Compares a clustering with PCL's EuclideanClusterExtraction on the same points (test helper).

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "vsrrt/perception/organized_clustering.h"

namespace vsrrt::test {

/// Every cluster of `ours` lies inside one cluster of `pcl` (ours only makes Euclidean links), and
/// each PCL cluster is recovered by one of ours up to `min_overlap` of its points.
inline void ExpectSameClusters(const Clusters& ours, const Clusters& pcl, double min_overlap, const std::string& where) {
  std::map<int, int> pcl_of;
  for (std::size_t k = 0; k < pcl.size(); ++k)
    for (int i : pcl[k]) pcl_of[i] = int(k);
  std::vector<std::size_t> best(pcl.size(), 0);
  for (const auto& c : ours) {
    ASSERT_FALSE(c.empty());
    const auto it = pcl_of.find(c.front());
    ASSERT_NE(it, pcl_of.end()) << where << ": a cluster of ours is in no PCL cluster";
    for (int i : c) {
      const auto jt = pcl_of.find(i);
      ASSERT_TRUE(jt != pcl_of.end() && jt->second == it->second) << where << ": a cluster of ours spans two PCL clusters";
    }
    best[it->second] = std::max(best[it->second], c.size());
  }
  for (std::size_t k = 0; k < pcl.size(); ++k)
    EXPECT_GE(double(best[k]), min_overlap * double(pcl[k].size()))
        << where << ": PCL cluster " << k << " of " << pcl[k].size() << " points is split (largest part " << best[k] << ")";
}

}  // namespace vsrrt::test
