// PCL's organized pipeline (both plane methods) against ground truth: the synthetic tabletop's and the
// mOSD labels; and its bad input.
#include "vsrrt/perception/pcl_organized_pipeline.h"

#include <iostream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/test/pcl_baseline_fixtures.h"

namespace vsrrt {
namespace {

class PclOrganizedTest : public ::testing::TestWithParam<OrganizedPlaneMethod> {};

TEST_P(PclOrganizedTest, FindsTheSyntheticTabletopObjectsFromTheCameraFrame) {
  const test::NoisyTabletop t = test::MakeNoisyTabletop();
  PclOrganizedPipeline baseline(PclOrganizedParams::MatchedTo(SegmentationParams{}, GetParam()));
  baseline.SetInput(t.cloud_C, t.camera.X_WC);
  const PclBaselineResult r = baseline.Run();
  ASSERT_TRUE(r.segmentation.ok()) << r.segmentation.message;
  // The result is in the world, as the parameters: table up, at the table's height.
  EXPECT_LT(AngleBetweenDeg(r.segmentation.table_plane.normal, Vector3::UnitZ()), 0.5);
  EXPECT_NEAR(r.segmentation.table_plane.SignedDistance(Vector3(0.8, 0, -0.19)), 0, 0.003);
  const SegmentationMetrics m = ScoreSegmentation(t.cloud_W, r.segmentation, t.frame.truth);
  std::cout << "[ " << to_string(GetParam()) << " ] synthetic tabletop: " << test::Describe(m) << "\n";
  EXPECT_EQ(m.objects_total, 4);
  EXPECT_EQ(m.objects_matched, 4);
  EXPECT_GE(m.mean_iou, 0.75);
  EXPECT_GE(m.object_points_covered, 0.999);
  EXPECT_GE(m.table_precision, 0.95);
  EXPECT_GE(m.table_recall, 0.95);
  EXPECT_EQ(GetParam() == OrganizedPlaneMethod::kMultiPlane, r.normals_ms > 0);
}

TEST_P(PclOrganizedTest, TableAndObjectsOfTheRecordedScenesAgainstTheLabels) {
  for (int scene : test::kMosdScenes) {
    const std::string path = test::MosdPath(scene);
    if (path.empty()) GTEST_SKIP() << "recorded data not found: mosd/learn" << scene << ".pcd";
    const PointCloud cloud = LoadPcd(path);
    PclOrganizedPipeline baseline(PclOrganizedParams::MatchedTo(SegmentationParams::CameraFramePreset(), GetParam()));
    baseline.SetInput(cloud);
    const PclBaselineResult r = baseline.Run();
    ASSERT_TRUE(r.segmentation.ok()) << r.segmentation.message;
    const SegmentationMetrics m = ScoreSegmentation(cloud, r.segmentation, GroundTruthFromMosdLabels(cloud.labels));
    std::cout << "[ " << to_string(GetParam()) << " ] learn" << scene << ": " << test::Describe(m) << "\n";
    // What both plane methods reach (docs/BENCHMARKS.md): multi-plane leaves 3 % of learn0's table out.
    EXPECT_GE(m.table_precision, 0.98) << scene;
    EXPECT_GE(m.table_recall, 0.96) << scene;
    EXPECT_GE(m.object_points_covered, 0.995) << scene;
    EXPECT_GE(test::ObjectRecall(m).first, 0.7) << scene;
  }
}

INSTANTIATE_TEST_SUITE_P(Plane, PclOrganizedTest,
                         ::testing::Values(OrganizedPlaneMethod::kMultiPlane, OrganizedPlaneMethod::kSacRandomSample),
                         [](const auto& info) { return to_string(info.param); });

TEST(PclOrganizedPipelineTest, BadInput) {
  PclOrganizedPipeline baseline;
  PointCloud unorganized;
  unorganized.points.assign(10, Eigen::Vector3f::Zero());
  EXPECT_THROW(baseline.SetInput(unorganized), Error);
  PointCloud nan;
  nan.width = 8;
  nan.height = 6;
  nan.points.assign(48, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  Pose bad = Pose::Identity();
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(baseline.SetInput(nan, bad), Error);
  baseline.SetInput(nan);
  const PclBaselineResult r = baseline.Run();
  EXPECT_EQ(r.segmentation.status, SegmentationStatus::kEmptyCloud);
  EXPECT_EQ(r.segmentation.labels.size(), 48u);
}

}  // namespace
}  // namespace vsrrt
