#include "vsrrt/servo/masked_feature_extractor.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/servo/test/plane_scene.h"

namespace vsrrt {
namespace {

ImageU8 PlaneImage() {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  X.translation() = Vector3(0.65, 0.2, 0.11);
  return test::RenderPlane(test::MakeTexturedPlane(2), X, test::WristIntrinsics());
}

TEST(MaskedFeatureExtractorTest, NoMaskGivesWhatFeatureExtractorGives) {
  const ImageU8 image = PlaneImage();
  for (const char* d : {"surf", "orb", "akaze"}) {
    SCOPED_TRACE(d);
    FeatureParams p;
    p.detector = d;
    p.max_features = 300;
    const Features a = MaskedFeatureExtractor(p).Extract(image), b = FeatureExtractor(p).Extract(image);
    ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
    for (std::size_t i = 0; i < a.keypoints.size(); ++i) EXPECT_EQ(a.keypoints[i].x, b.keypoints[i].x);
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
  }
}

TEST(MaskedFeatureExtractorTest, KeypointsStayOutOfTheMaskedRegion) {
  const ImageU8 image = PlaneImage();
  ImageU8 robot(640, 400, 1, 0);  // "the gripper": two corner blocks
  for (int v = 0; v < 150; ++v)
    for (int u = 0; u < 120; ++u) robot.at(u, v) = robot.at(639 - u, v) = 255;
  const int margin = 10;
  const ImageU8 mask = MaskExcluding(robot, margin);
  EXPECT_EQ(mask.at(0, 0), 0);
  EXPECT_EQ(mask.at(120 + margin - 1, 10), 0);
  EXPECT_EQ(mask.at(120 + margin + 1, 10), 255);
  EXPECT_EQ(mask.at(320, 300), 255);
  for (const std::string& d : DetectorNames()) {
    SCOPED_TRACE(d);
    FeatureParams p;
    p.detector = d;
    const Features f = MaskedFeatureExtractor(p).Extract(image, mask);
    EXPECT_GT(f.keypoints.size(), 30u);
    for (const Keypoint& k : f.keypoints) {
      const int u = std::clamp(int(std::lround(k.x)), 0, 639), v = std::clamp(int(std::lround(k.y)), 0, 399);
      ASSERT_NE(mask.at(u, v), 0) << "keypoint at " << k.x << ", " << k.y;
    }
    EXPECT_EQ(f.descriptors.rows, int(f.keypoints.size()));
  }
}

TEST(MaskedFeatureExtractorTest, BadMasksAreErrors) {
  const MaskedFeatureExtractor e(FeatureParams{});
  EXPECT_THROW(e.Extract(PlaneImage(), ImageU8(10, 10, 1)), Error);
  EXPECT_THROW(e.Extract(PlaneImage(), ImageU8(640, 400, 3)), Error);
  EXPECT_THROW(e.Extract(ImageU8()), Error);
  EXPECT_THROW(MaskExcluding(ImageU8(), 3), Error);
  EXPECT_THROW(MaskExcluding(ImageU8(5, 5, 1), -1), Error);
}

}  // namespace
}  // namespace vsrrt
