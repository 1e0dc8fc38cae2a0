// The voxel baseline (pcl_reference.h) against ground truth: the synthetic tabletop's and the mOSD labels.
// (FitPlanePcl and EuclideanClustersPcl are checked as oracles in plane_fit_test, organized_clustering_test
// and real_data_test.)
#include "vsrrt/perception/pcl_reference.h"

#include <iostream>

#include <gtest/gtest.h>

#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/test/pcl_baseline_fixtures.h"

namespace vsrrt {
namespace {

TEST(PclVoxelPipelineTest, MatchedParametersComeFromTheShippedStage) {
  SegmentationParams p;
  p.cluster.min_size = 77;
  p.cluster.tolerance = 0.03;
  p.plane.distance_threshold = 0.012;
  const PclVoxelParams b = PclVoxelParams::MatchedTo(p);
  EXPECT_EQ(b.min_size, 77);
  EXPECT_DOUBLE_EQ(b.tolerance, 0.03);
  EXPECT_DOUBLE_EQ(b.plane.distance_threshold, 0.012);
  EXPECT_TRUE(b.crop.enabled);
  EXPECT_FALSE(PclVoxelParams::MatchedTo(SegmentationParams::CameraFramePreset()).crop.enabled);
}

TEST(PclVoxelPipelineTest, FindsTheSyntheticTabletopObjects) {
  const test::NoisyTabletop t = test::MakeNoisyTabletop();
  PclVoxelPipeline baseline(PclVoxelParams::MatchedTo(SegmentationParams{}));
  baseline.SetInput(t.cloud_W);
  const PclBaselineResult r = baseline.Run();
  ASSERT_TRUE(r.segmentation.ok()) << r.segmentation.message;
  EXPECT_LT(AngleBetweenDeg(r.segmentation.table_plane.normal, Vector3::UnitZ()), 0.5);
  EXPECT_GT(r.num_voxels, 1000);
  EXPECT_LT(r.num_voxels, int(t.cloud_W.size()) / 4);
  const SegmentationMetrics m = ScoreSegmentation(t.cloud_W, r.segmentation, t.frame.truth);
  std::cout << "[ voxel    ] synthetic tabletop: " << test::Describe(m) << "\n";
  EXPECT_EQ(m.objects_total, 4);  // the can hides behind the cereal box
  EXPECT_EQ(m.objects_matched, 4);
  EXPECT_GE(m.mean_iou, 0.75);
  EXPECT_GE(m.object_points_covered, 0.999);
  EXPECT_GE(m.table_recall, 0.95);
  ASSERT_EQ(r.segmentation.obstacles.size(), r.segmentation.objects.size() + 1);
}

TEST(PclVoxelPipelineTest, AnEmptyViewHasNoPlane) {
  PointCloud empty;
  empty.points.assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  PclVoxelPipeline baseline;
  baseline.SetInput(empty);
  const PclBaselineResult r = baseline.Run();
  EXPECT_EQ(r.segmentation.status, SegmentationStatus::kEmptyCloud);
  EXPECT_EQ(r.segmentation.labels.size(), 100u);
}

// The recorded Kinect scenes: the baseline with the camera preset's matched parameters, scored against
// the labels as the shipped stage is (real_data_test).
class PclVoxelMosdTest : public ::testing::TestWithParam<int> {};

TEST_P(PclVoxelMosdTest, TableAndObjectsAgainstTheLabels) {
  const std::string path = test::MosdPath(GetParam());
  if (path.empty()) GTEST_SKIP() << "recorded data not found: mosd/learn" << GetParam() << ".pcd";
  const PointCloud cloud = LoadPcd(path);
  PclVoxelPipeline baseline(PclVoxelParams::MatchedTo(SegmentationParams::CameraFramePreset()));
  baseline.SetInput(cloud);
  const PclBaselineResult r = baseline.Run();
  ASSERT_TRUE(r.segmentation.ok()) << r.segmentation.message;
  const SegmentationMetrics m = ScoreSegmentation(cloud, r.segmentation, GroundTruthFromMosdLabels(cloud.labels));
  std::cout << "[ voxel    ] learn" << GetParam() << ": " << test::Describe(m) << "\n";
  // What it reaches (see docs/BENCHMARKS.md; the shipped stage's figures are in real_data_test).
  EXPECT_GE(m.table_precision, 0.98);
  EXPECT_GE(m.table_recall, 0.99);
  EXPECT_GE(m.object_points_covered, 0.995);
  EXPECT_GE(test::ObjectRecall(m).first, 0.7);  // learn40's flat part (label 40) lies in the table band
}

INSTANTIATE_TEST_SUITE_P(Learn, PclVoxelMosdTest, ::testing::ValuesIn(test::kMosdScenes));

}  // namespace
}  // namespace vsrrt
