#include "vsrrt/perception/organized_clustering.h"

#include <limits>

#include <gtest/gtest.h>

#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/perception/test/cluster_oracle.h"

namespace vsrrt {
namespace {

// A 40x20 organized grid of two flat patches: columns 0-19 at x = u mm, columns 20-39 shifted by
// `jump` [m] in depth.
std::vector<Eigen::Vector3f> TwoPatches(float jump) {
  std::vector<Eigen::Vector3f> p;
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u < 40; ++u) p.emplace_back(0.002f * u, 0.002f * v, 1.0f + (u >= 20 ? jump : 0.f));
  return p;
}

TEST(OrganizedClusteringTest, SplitsAtDepthJumpsBeyondTheTolerance) {
  ClusterParams params;
  params.tolerance = 0.02;
  params.min_size = 10;
  const std::vector<std::uint8_t> mask(800, 1);
  EXPECT_EQ(ClusterOrganized(TwoPatches(0.05f), 40, 20, mask, params).size(), 2u);
  const Clusters one = ClusterOrganized(TwoPatches(0.01f), 40, 20, mask, params);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 800u);
}

TEST(OrganizedClusteringTest, BridgesMaskedGapsUpToMaxPixelGapAndDropsSmallClusters) {
  ClusterParams params;
  params.tolerance = 0.02;
  params.min_size = 10;
  params.max_pixel_gap = 6;
  std::vector<std::uint8_t> mask(800, 1);
  for (int v = 0; v < 20; ++v)
    for (int u = 18; u < 23; ++u) mask[v * 40 + u] = 0;  // a 5-pixel stripe (1 cm) the scans look past
  EXPECT_EQ(ClusterOrganized(TwoPatches(0.f), 40, 20, mask, params).size(), 1u);
  params.max_pixel_gap = 3;
  EXPECT_EQ(ClusterOrganized(TwoPatches(0.f), 40, 20, mask, params).size(), 2u);
  params.min_size = 400;  // each half has 360 points
  EXPECT_TRUE(ClusterOrganized(TwoPatches(0.f), 40, 20, mask, params).empty());
  params.min_size = 10;
  params.max_size = 300;
  EXPECT_TRUE(ClusterOrganized(TwoPatches(0.f), 40, 20, mask, params).empty());
}

TEST(OrganizedClusteringTest, CanonicalOrderIsBySizeThenFirstIndex) {
  const Clusters c = CanonicalClusters({{5, 3}, {9, 8, 7}, {1, 2}, {4}}, 2, 10);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], (std::vector<int>{7, 8, 9}));
  EXPECT_EQ(c[1], (std::vector<int>{1, 2}));
  EXPECT_EQ(c[2], (std::vector<int>{3, 5}));
}

TEST(OrganizedClusteringTest, MatchesPclEuclideanClusteringOnASyntheticTabletop) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  for (std::uint64_t seed : {0u, 1u}) {
    SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
    camera.sigma_base = 0.0005;
    camera.sigma_quadratic = seed ? 0.003 : 0.0;  // also a noisier sensor
    camera.seed = seed;
    const SyntheticFrame frame = RenderSynthetic(scene, camera);
    Segmenter segmenter;
    const SegmentationResult r = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
    ASSERT_TRUE(r.ok()) << r.message;
    // The points that reach clustering: neither table, below the table, cropped nor NaN.
    const PointCloud& cloud = segmenter.cloud();
    std::vector<std::uint8_t> mask(cloud.size(), 0);
    std::vector<int> rest;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      if (r.labels[i] == PointLabel::kObject || r.labels[i] == PointLabel::kNoise) {
        mask[i] = 1;
        rest.push_back(int(i));
      }
    const ClusterParams& params = segmenter.params().cluster;
    const Clusters ours = ClusterOrganized(cloud.points, cloud.width, cloud.height, mask, params);
    const Clusters pcl = EuclideanClustersPcl(cloud.points, rest, params.tolerance, params.min_size, params.max_size);
    ASSERT_FALSE(pcl.empty());
    EXPECT_EQ(ours.size(), pcl.size()) << "seed " << seed;
    test::ExpectSameClusters(ours, pcl, 0.99, "tabletop seed " + std::to_string(seed));
  }
}

}  // namespace
}  // namespace vsrrt
