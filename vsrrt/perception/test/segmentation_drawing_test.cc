#include "vsrrt/perception/segmentation_drawing.h"

#include <gtest/gtest.h>

#include "vsrrt/perception/synthetic_scene.h"

namespace vsrrt {
namespace {

TEST(SegmentationDrawingTest, EstimatesTheIntrinsicsOfACameraFrameCloud) {
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const SyntheticFrame frame = RenderSynthetic(SyntheticScene::DefaultTabletop(), camera);
  const PointCloud cloud_C = PointCloudFromDepth(frame.depth, camera.intrinsics, Pose::Identity());
  const auto K = EstimateIntrinsics(cloud_C);
  ASSERT_TRUE(K);
  EXPECT_NEAR(K->fx, camera.intrinsics.fx, 1e-3);
  EXPECT_NEAR(K->fy, camera.intrinsics.fy, 1e-3);
  EXPECT_NEAR(K->cx, camera.intrinsics.cx, 1e-3);
  EXPECT_NEAR(K->cy, camera.intrinsics.cy, 1e-3);
  // The same cloud in the world frame is not a camera-frame cloud.
  EXPECT_FALSE(EstimateIntrinsics(PointCloudFromDepth(frame.depth, camera.intrinsics, camera.X_WC)));
}

TEST(SegmentationDrawingTest, OrganizedCloudsAreDrawnInImageSpaceOthersTopDown) {
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const SyntheticFrame frame = RenderSynthetic(SyntheticScene::DefaultTabletop(), camera);
  Segmenter segmenter;
  const SegmentationResult r = segmenter.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(r.ok());
  const ImageU8 image = DrawSegmentation(segmenter.cloud(), r, DrawingCamera{camera.intrinsics, camera.X_WC});
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);
  EXPECT_EQ(image.channels, 3);
  // A pixel of the first object carries its palette colour's hue (red dominant for cluster 0).
  for (std::size_t i = 0; i < r.cluster.size(); ++i)
    if (r.cluster[i] == 0) {
      const auto c = ClusterColor(0);
      EXPECT_GT(int(image.data[3 * i]), int(image.data[3 * i + 2])) << "pixel " << i;
      EXPECT_GT(c[0], c[2]);
      break;
    }
  // Unorganized: a top-down view.
  PointCloud flat = segmenter.cloud();
  flat.width = int(flat.size());
  flat.height = 1;
  const ImageU8 top = DrawSegmentation(flat, r);
  EXPECT_GT(top.width, 100);
  EXPECT_GT(top.height, 100);
  EXPECT_EQ(top.channels, 3);
  // A failed segmentation still draws.
  SegmentationResult failed = r;
  failed.status = SegmentationStatus::kNoPlane;
  failed.obstacles.clear();
  EXPECT_FALSE(DrawSegmentation(flat, failed).empty());
}

}  // namespace
}  // namespace vsrrt
