#include "vsrrt/servo/servo_reference.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/servo/test/plane_scene.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;

ImageU8 PlaneImage() {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  X.translation() = Vector3(0.65, 0.2, 0.11);
  return test::RenderPlane(test::MakeTexturedPlane(1), X, test::WristIntrinsics());
}

std::string TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vsrrt_servo_reference_test_" + name);
  fs::remove_all(dir);
  return dir.string();
}

TEST(ServoReferenceTest, SaveAndLoadRoundTrip) {
  FeatureParams fp;
  fp.surf_hessian_threshold = 100;
  ImageU8 mask(640, 400, 1, 255);
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 100; ++u) mask.at(u, v) = 0;
  ImageF depth(640, 400, 1, 0.3f);
  depth.at(5, 5) = NAN;
  const ServoReference r = MakeServoReference(PlaneImage(), test::WristIntrinsics(), fp, mask, depth);
  ASSERT_GT(r.features.keypoints.size(), 60u);
  for (const Keypoint& k : r.features.keypoints) EXPECT_FALSE(k.x < 100 && k.y < 100) << "keypoint in the mask";

  const std::string dir = TempDir("round_trip");
  SaveServoReference(r, dir);
  for (const char* f : {"reference.png", "reference.json", "features.yml", "mask.png", "depth_mm.png"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const ServoReference l = LoadServoReference(dir);
  EXPECT_EQ(l.image.data, r.image.data);
  EXPECT_EQ(l.mask.data, r.mask.data);
  EXPECT_EQ(l.intrinsics.fx, r.intrinsics.fx);
  EXPECT_EQ(l.intrinsics.cy, r.intrinsics.cy);
  EXPECT_EQ(l.feature_params.ToJson(), r.feature_params.ToJson());
  ASSERT_EQ(l.features.keypoints.size(), r.features.keypoints.size());
  for (std::size_t i = 0; i < r.features.keypoints.size(); ++i) {
    EXPECT_FLOAT_EQ(l.features.keypoints[i].x, r.features.keypoints[i].x);
    EXPECT_EQ(l.features.keypoints[i].laplacian_sign, r.features.keypoints[i].laplacian_sign);
  }
  EXPECT_EQ(cv::norm(l.features.descriptors, r.features.descriptors, cv::NORM_INF), 0.0);
  EXPECT_NEAR(l.depth.at(10, 10), 0.3f, 1e-3);
  EXPECT_TRUE(std::isnan(l.depth.at(5, 5)));
  fs::remove_all(dir);
}

TEST(ServoReferenceTest, BadInputIsNamed) {
  const FeatureParams fp;
  CameraIntrinsics K = test::WristIntrinsics();
  // Image and intrinsics of different sizes.
  try {
    MakeServoReference(ImageU8(320, 200, 3, 0), K, fp);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("320x200"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeServoReference(ImageU8(), K, fp), Error);
  EXPECT_THROW(MakeServoReference(ImageU8(640, 400, 4, 0), K, fp), Error);
  // Intrinsics that do not make sense.
  K.fx = NAN;
  EXPECT_THROW(MakeServoReference(PlaneImage(), K, fp), Error);
  K = test::WristIntrinsics();
  K.cx = 700;
  try {
    CheckIntrinsics(K, "wrist");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("principal point (700"), std::string::npos) << e.what();
  }
  // A mask or depth of the wrong size.
  EXPECT_THROW(MakeServoReference(PlaneImage(), test::WristIntrinsics(), fp, ImageU8(10, 10, 1)), Error);
  EXPECT_THROW(MakeServoReference(PlaneImage(), test::WristIntrinsics(), fp, {}, ImageF(10, 10, 1)), Error);
  // No reference folder, or one without its files.
  try {
    LoadServoReference("/nonexistent/reference");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/reference"), std::string::npos) << e.what();
  }
  const std::string dir = TempDir("partial");
  SaveServoReference(MakeServoReference(PlaneImage(), test::WristIntrinsics(), fp), dir);
  fs::remove(dir + "/features.yml");
  try {
    LoadServoReference(dir);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("features.yml"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vsrrt
