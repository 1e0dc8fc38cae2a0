#include "vsrrt/servo/features.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

std::string GrafPath(const std::string& name) { return std::string(VSRRT_SHARED_DATA_DIR) + "/oxford-graf/" + name; }

TEST(FeaturesTest, EveryNamedDetectorFindsKeypointsOnGraf1) {
  if (!std::filesystem::exists(GrafPath("graf1.png"))) GTEST_SKIP() << "recorded data missing: " << GrafPath("graf1.png");
  const ImageU8 rgb = ReadImage(GrafPath("graf1.png"));
  for (const std::string& name : DetectorNames()) {
    SCOPED_TRACE(name);
    FeatureParams p;
    p.detector = name;
    const Features f = FeatureExtractor(p).Extract(rgb);
    EXPECT_EQ(f.detector, name);
    EXPECT_GT(f.keypoints.size(), 200u);
    EXPECT_EQ(f.descriptors.rows, int(f.keypoints.size()));
    EXPECT_EQ(f.image_width, 400);
    EXPECT_EQ(f.image_height, 320);
    EXPECT_EQ(f.binary(), name == "orb" || name == "brisk" || name == "akaze");
    for (const Keypoint& k : f.keypoints) {
      ASSERT_GE(k.x, -0.5f);
      ASSERT_LT(k.x, 400.0f);
      ASSERT_GE(k.y, -0.5f);
      ASSERT_LT(k.y, 320.0f);
      ASSERT_EQ(k.laplacian_sign != 0, name == "surf");
    }
  }
}

TEST(FeaturesTest, NamesAreCaseInsensitiveAndUnknownOnesAreNamed) {
  FeatureParams p;
  p.detector = "SURF";
  EXPECT_NO_THROW(FeatureExtractor{p});
  EXPECT_EQ(FeatureExtractor(p).params().detector, "surf");
  p.detector = "Sift";
  EXPECT_NO_THROW(FeatureExtractor{p});
  p.detector = "freak";
  try {
    FeatureExtractor extractor(p);
    FAIL() << "no error for an unknown detector";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'freak'"), std::string::npos) << what;
    for (const std::string& name : DetectorNames()) EXPECT_NE(what.find(name), std::string::npos) << what;
  }
}

TEST(FeaturesTest, GreyAndRgbGiveTheSameFeaturesAndMaxFeaturesIsHonoured) {
  cv::RNG rng(3);
  cv::Mat noise(120, 160, CV_8U);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  ImageU8 grey(160, 120, 1), rgb(160, 120, 3);
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) {
      grey.at(u, v) = noise.at<std::uint8_t>(v, u);
      for (int c = 0; c < 3; ++c) rgb.at(u, v, c) = noise.at<std::uint8_t>(v, u);
    }
  for (const std::string& name : DetectorNames()) {
    SCOPED_TRACE(name);
    FeatureParams p;
    p.detector = name;
    const FeatureExtractor extractor(p);
    const Features a = extractor.Extract(grey), b = extractor.Extract(rgb);
    ASSERT_EQ(a.keypoints.size(), b.keypoints.size());
    EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
    p.max_features = 15;
    const Features c = FeatureExtractor(p).Extract(grey);
    EXPECT_LE(c.keypoints.size(), 15u);
    EXPECT_GE(c.keypoints.size(), std::min<std::size_t>(10, a.keypoints.size()));
  }
}

TEST(FeaturesTest, BadImagesThrow) {
  const FeatureExtractor extractor{FeatureParams{}};
  EXPECT_THROW(extractor.Extract(ImageU8{}), Error);
  EXPECT_THROW(extractor.Extract(ImageU8(10, 10, 4)), Error);
  EXPECT_THROW(extractor.Extract(cv::Mat(10, 10, CV_32F)), Error);
}

TEST(FeaturesTest, ParamsFromYamlAndValidation) {
  const YAML::Node node = YAML::Load("{detector: orb, max_features: 300, surf_hessian_threshold: 250, surf_upsample: true}");
  const FeatureParams p = FeatureParams::FromYaml(node, "test.yaml");
  EXPECT_EQ(p.detector, "orb");
  EXPECT_EQ(p.max_features, 300);
  EXPECT_EQ(p.surf_hessian_threshold, 250);
  EXPECT_TRUE(p.surf_upsample);
  EXPECT_EQ(p.surf_octaves, FeatureParams{}.surf_octaves);  // absent: default
  EXPECT_EQ(p.ToJson()["max_features"], 300);
  try {
    FeatureParams::FromYaml(YAML::Load("{surf_octaves: 0}"), "params.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("params.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("surf_octaves"), std::string::npos);
  }
  EXPECT_THROW(FeatureParams::FromYaml(YAML::Load("{max_features: many}"), "p.yaml"), Error);
  FeatureParams bad;
  bad.max_features = -1;
  EXPECT_THROW(bad.Validate(), Error);
}

TEST(FeaturesTest, KeypointConversionsRoundTrip) {
  std::vector<Keypoint> k(2);
  k[0] = {1.5f, 2.5f, 18, 45, 300, 1, -1};
  k[1] = {3, 4, 9, 0, 100, 0, 1};
  const auto cv_kps = ToCvKeypoints(k);
  EXPECT_EQ(cv_kps[0].class_id, -1);
  EXPECT_EQ(cv_kps[1].class_id, 1);
  const auto back = FromCvKeypoints(cv_kps, true);
  EXPECT_EQ(back[0].laplacian_sign, -1);
  EXPECT_EQ(back[1].x, 3);
  EXPECT_EQ(back[0].angle, 45);
  EXPECT_EQ(FromCvKeypoints(cv_kps, false)[0].laplacian_sign, 0);
  EXPECT_EQ(ToJson(k).size(), 2u);
}

}  // namespace
}  // namespace vsrrt
