// Real recorded clouds from ../shared/data (skipped with a message when the folder is missing):
// the five labelled mOSD scenes and PCL's table_scene_mug_stereo_textured.pcd.
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/test/cluster_oracle.h"

namespace vsrrt {
namespace {

std::string DataFile(const std::string& relative) { return std::string(VSRRT_SHARED_DATA_DIR) + "/" + relative; }

#define SKIP_IF_MISSING(path)                                                                       \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "recorded data not found: " << (path)         \
                                                   << " (the shared data folder is not on this machine)"

class MosdTest : public ::testing::TestWithParam<int> {};

TEST_P(MosdTest, TableAndObjectsFound) {
  const std::string path = DataFile(fmt::format("mosd/learn{}.pcd", GetParam()));
  SKIP_IF_MISSING(path);
  const PointCloud cloud = LoadPcd(path);
  ASSERT_TRUE(cloud.organized());
  ASSERT_TRUE(cloud.has_labels());
  Segmenter segmenter(SegmentationParams::CameraFramePreset());
  const SegmentationResult result = segmenter.Segment(cloud);
  ASSERT_TRUE(result.ok()) << result.message;
  const SegmentationMetrics m = ScoreSegmentation(cloud, result, GroundTruthFromMosdLabels(cloud.labels));
  std::string per_object;
  for (const auto& o : m.per_object) per_object += fmt::format(" {}:{:.3f}", o.name, o.recall);
  RecordProperty("table_precision", fmt::format("{:.4f}", m.table_precision));
  RecordProperty("table_recall", fmt::format("{:.4f}", m.table_recall));
  RecordProperty("object_points_covered", fmt::format("{:.4f}", m.object_points_covered));
  RecordProperty("per_object_recall", per_object);
  std::cout << fmt::format("[ mOSD     ] learn{}: table precision {:.4f} recall {:.4f}, object points covered {:.4f} "
                           "(object boxes only {:.4f}), {} objects, {} clusters, per-object recall{}\n",
                           GetParam(), m.table_precision, m.table_recall, m.object_points_covered,
                           m.object_points_in_object_boxes, m.objects_total, result.objects.size(), per_object);
  EXPECT_GE(m.table_precision, 0.95);
  EXPECT_GE(m.table_recall, 0.95);
  EXPECT_GE(m.object_points_covered, 0.99);
}


TEST_P(MosdTest, OrganizedClustersMatchPclEuclideanClustering) {
  const std::string path = DataFile(fmt::format("mosd/learn{}.pcd", GetParam()));
  SKIP_IF_MISSING(path);
  const PointCloud cloud = LoadPcd(path);
  Segmenter segmenter(SegmentationParams::CameraFramePreset());
  const SegmentationResult r = segmenter.Segment(cloud);
  ASSERT_TRUE(r.ok());
  std::vector<std::uint8_t> mask(cloud.size(), 0);
  std::vector<int> rest;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (r.labels[i] == PointLabel::kObject || r.labels[i] == PointLabel::kNoise) {
      mask[i] = 1;
      rest.push_back(int(i));
    }
  const ClusterParams& p = segmenter.params().cluster;
  const Clusters ours = ClusterOrganized(cloud.points, cloud.width, cloud.height, mask, p);
  const Clusters pcl = EuclideanClustersPcl(cloud.points, rest, p.tolerance, p.min_size, p.max_size);
  EXPECT_EQ(ours.size(), pcl.size());
  test::ExpectSameClusters(ours, pcl, 0.98, path);
}

TEST_P(MosdTest, FastPlaneAgreesWithPclSacSegmentation) {
  const std::string path = DataFile(fmt::format("mosd/learn{}.pcd", GetParam()));
  SKIP_IF_MISSING(path);
  const PointCloud cloud = LoadPcd(path);
  std::vector<int> finite;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (IsFinitePoint(cloud.points[i])) finite.push_back(int(i));
  const PlaneParams params = SegmentationParams::CameraFramePreset().plane;
  const PlaneFit ours = FitPlaneRansac(cloud.points, finite, params, cloud.sensor_origin);
  const PlaneFit pcl = FitPlanePcl(cloud.points, finite, params, cloud.sensor_origin);
  ASSERT_TRUE(ours.found);
  ASSERT_TRUE(pcl.found);
  EXPECT_LT(AngleBetweenDeg(ours.plane.normal, pcl.plane.normal), 0.5);
  EXPECT_NEAR(ours.plane.offset, pcl.plane.offset, 0.003);
  EXPECT_NEAR(ours.num_inliers, pcl.num_inliers, 0.02 * pcl.num_inliers);
}

INSTANTIATE_TEST_SUITE_P(Learn, MosdTest, ::testing::Values(0, 17, 25, 33, 40));

TEST(RealDataTest, MugSceneTableAndMugAreFound) {
  const std::string path = DataFile("pcl/table_scene_mug_stereo_textured.pcd");
  SKIP_IF_MISSING(path);
  const PointCloud cloud = LoadPcd(path);
  Segmenter segmenter(SegmentationParams::CameraFramePreset());
  const SegmentationResult r = segmenter.Segment(cloud);
  ASSERT_TRUE(r.ok()) << r.message;
  // The table: the dominant plane, facing the camera, most of the finite points.
  EXPECT_GT(r.table_inliers, 100000);
  EXPECT_GT(r.table_plane.SignedDistance(Vector3::Zero()), 0.3);
  // The mug: the one big cluster, about 8-9 cm across (12 cm with the handle) and 10-11 cm tall.
  ASSERT_GE(r.objects.size(), 1u);
  const ObjectCluster& mug = r.objects[0];
  EXPECT_GT(mug.num_points, 10000);
  EXPECT_NEAR(mug.height, 0.11, 0.015);
  const double longest = std::max(mug.oriented.size.x(), mug.oriented.size.y());
  const double shortest = std::min(mug.oriented.size.x(), mug.oriented.size.y());
  EXPECT_NEAR(longest, 0.125, 0.02);
  EXPECT_NEAR(shortest, 0.085, 0.015);
  // Anything else is small (stereo speckle at the mug's silhouette).
  for (std::size_t k = 1; k < r.objects.size(); ++k) EXPECT_LT(r.objects[k].num_points, 1000);
  std::cout << fmt::format("[ mug      ] table {} inliers, {} clusters, mug {} points, {:.3f} x {:.3f} x {:.3f} m\n",
                           r.table_inliers, r.objects.size(), mug.num_points, longest, shortest, mug.height);
}

}  // namespace
}  // namespace vsrrt
