#include "vsrrt/servo/surf.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/servo/matcher.h"

namespace vsrrt {
namespace {

using surf_detail::BoxHessianAt;

// Smooth random texture (seeded), 8-bit, with enough structure for many keypoints.
cv::Mat Texture(int w, int h, std::uint64_t seed, double blur_sigma = 2.5) {
  cv::RNG rng(seed);
  cv::Mat noise(h, w, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0, 1);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), blur_sigma);
  cv::Mat out;
  cv::normalize(noise, noise, 0, 255, cv::NORM_MINMAX);
  noise.convertTo(out, CV_8U);
  return out;
}

// A Gaussian blob of std deviation sigma [px] centred at (cx, cy) on a flat background.
cv::Mat Blob(int w, int h, double cx, double cy, double sigma, double background, double amplitude) {
  cv::Mat out(h, w, CV_8U);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
      out.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(background + amplitude * std::exp(-r2 / (2 * sigma * sigma)));
    }
  return out;
}

IntegralImage Integral(const cv::Mat& grey) { return IntegralImage(grey.data, grey.cols, grey.rows, int(grey.step)); }

// SURF on the image as it is, whatever its size (the geometry tests use small images, which the
// defaults would upsample).
cv::Ptr<Surf> NativeSurf(double threshold = 100, int octaves = 4) {
  SurfParams p;
  p.hessian_threshold = threshold;
  p.n_octaves = octaves;
  p.upsample_below_px = 0;
  return Surf::create(p);
}

double AngleDifferenceDeg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return d;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// The paper's filter layout written out as explicit weights, lobe l, side 3l (independent of the box code).
void NaiveKernels(int l, cv::Mat& kxx, cv::Mat& kyy, cv::Mat& kxy) {
  const int L = 3 * l, half = (L - 1) / 2;
  kxx = cv::Mat::zeros(L, L, CV_64F);
  kyy = cv::Mat::zeros(L, L, CV_64F);
  kxy = cv::Mat::zeros(L, L, CV_64F);
  for (int v = -half; v <= half; ++v)
    for (int u = -half; u <= half; ++u) {
      // Dyy: width 2l - 1 (|u| <= l - 1), lobes of l rows: +1 / -2 (middle, |v| <= (l-1)/2) / +1.
      if (std::abs(u) <= l - 1) kyy.at<double>(v + half, u + half) = std::abs(v) <= (l - 1) / 2 ? -2 : 1;
      if (std::abs(v) <= l - 1) kxx.at<double>(v + half, u + half) = std::abs(u) <= (l - 1) / 2 ? -2 : 1;
      // Dxy: four l x l squares, one pixel off the axes, +1 where u v > 0.
      if (std::abs(u) >= 1 && std::abs(u) <= l && std::abs(v) >= 1 && std::abs(v) <= l)
        kxy.at<double>(v + half, u + half) = (u * v > 0) ? 1 : -1;
    }
}

TEST(SurfTest, FilterSizesFollowThePaper) {
  EXPECT_EQ(surf_detail::FilterSize(0, 0), 9);
  EXPECT_EQ(surf_detail::FilterSize(0, 1), 15);
  EXPECT_EQ(surf_detail::FilterSize(0, 2), 21);
  EXPECT_EQ(surf_detail::FilterSize(0, 3), 27);
  EXPECT_EQ(surf_detail::FilterSize(1, 0), 15);
  EXPECT_EQ(surf_detail::FilterSize(1, 1), 27);
  EXPECT_EQ(surf_detail::FilterSize(1, 2), 39);
  EXPECT_EQ(surf_detail::FilterSize(1, 3), 51);
  EXPECT_EQ(surf_detail::FilterSize(2, 0), 27);
  EXPECT_EQ(surf_detail::FilterSize(2, 3), 99);
}

TEST(SurfTest, BoxHessianEqualsNaiveFiltering) {
  const cv::Mat image = Texture(48, 44, 1, 1.0);
  const IntegralImage ii = Integral(image);
  for (int l : {3, 5, 7}) {
    cv::Mat kxx, kyy, kxy;
    NaiveKernels(l, kxx, kyy, kxy);
    const int L = 3 * l, half = (L - 1) / 2;
    for (int y = half; y < image.rows - half; y += 3)
      for (int x = half; x < image.cols - half; x += 2) {
        double sxx = 0, syy = 0, sxy = 0;
        for (int v = -half; v <= half; ++v)
          for (int u = -half; u <= half; ++u) {
            const double p = image.at<std::uint8_t>(y + v, x + u);
            sxx += kxx.at<double>(v + half, u + half) * p;
            syy += kyy.at<double>(v + half, u + half) * p;
            sxy += kxy.at<double>(v + half, u + half) * p;
          }
        const double area = double(L) * L;
        const auto h = BoxHessianAt(ii, x, y, l);
        ASSERT_NEAR(h.dxx, sxx / area, 1e-3) << "l " << l << " at " << x << "," << y;
        ASSERT_NEAR(h.dyy, syy / area, 1e-3);
        ASSERT_NEAR(h.dxy, sxy / area, 1e-3);
        const double det = (sxx / area) * (syy / area) - 0.81 * (sxy / area) * (sxy / area);
        ASSERT_NEAR(h.det(), det, 1e-3 * std::max(1.0, std::abs(det)));
      }
  }
}

TEST(SurfTest, ResponseLayerEqualsPointwiseHessianAndIsZeroOutside) {
  const cv::Mat image = Texture(67, 53, 2);
  const IntegralImage ii = Integral(image);
  for (int step : {1, 2, 4}) {
    surf_detail::ResponseLayer layer;
    layer.Reset(image.cols, image.rows, 15, step);
    surf_detail::ComputeResponseLayer(ii, layer);
    for (int r = 0; r < layer.rows; ++r)
      for (int c = 0; c < layer.cols; ++c) {
        const int x = c * step, y = r * step;
        const bool fits = x >= 7 && y >= 7 && x <= image.cols - 8 && y <= image.rows - 8;
        const bool inside = c >= layer.c_begin && c < layer.c_end && r >= layer.r_begin && r < layer.r_end;
        ASSERT_EQ(fits, inside) << "step " << step << " sample " << c << "," << r;
        if (fits)
          ASSERT_NEAR(layer.at(c, r), BoxHessianAt(ii, x, y, 5).det(), 1e-5 * std::max(1.0f, std::abs(layer.at(c, r))));
        else
          ASSERT_EQ(layer.at(c, r), 0.0f);
      }
  }
}

// The SURF scale of a filter is s = 1.2 L / 9 (the paper). A Gaussian blob of sigma sb is found at its centre
// at one scale ratio s / sb for every sb: the box filters behave like Gaussians of about 1.37 s (their lobes
// are flat to the edge), so the determinant peaks at s = 0.73 sb rather than at sb.
constexpr double kBlobScaleRatio = 0.73;

TEST(SurfTest, FindsABlobAtItsPositionAndScale) {
  for (double sigma : {2.5, 4.0, 6.0, 9.0}) {
    for (bool bright : {true, false}) {
      const double cx = 70.3, cy = 64.6;
      const cv::Mat image = Blob(144, 136, cx, cy, sigma, bright ? 40 : 220, bright ? 180 : -180);
      auto surf = NativeSurf(100);
      std::vector<cv::KeyPoint> kps;
      surf->detect(image, kps);
      ASSERT_FALSE(kps.empty()) << "sigma " << sigma;
      const auto best = *std::max_element(kps.begin(), kps.end(), [](auto& a, auto& b) { return a.response < b.response; });
      SCOPED_TRACE(testing::Message() << "sigma " << sigma << " bright " << bright << " found " << best.pt << " s "
                                      << best.size / 9);
      EXPECT_NEAR(best.pt.x, cx, 0.1);
      EXPECT_NEAR(best.pt.y, cy, 0.1);
      EXPECT_NEAR(best.size / 9.0 / sigma, kBlobScaleRatio, 0.05);
      // A blob of peak A gives a determinant of about A^2 / 32 at its scale.
      EXPECT_NEAR(best.response, 180.0 * 180.0 / 32, 0.2 * 180.0 * 180.0 / 32);
      // Bright blob: negative second derivatives, a negative Laplacian.
      EXPECT_EQ(best.class_id, bright ? -1 : 1);
    }
  }
}

TEST(SurfTest, NothingOnAFlatImageOrAboveTheThreshold) {
  const cv::Mat flat(100, 120, CV_8U, cv::Scalar(90));
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  Surf::create()->detectAndCompute(flat, cv::noArray(), kps, desc);
  EXPECT_TRUE(kps.empty());
  EXPECT_TRUE(desc.empty());
  const cv::Mat image = Texture(160, 120, 3);
  std::vector<cv::KeyPoint> low, high;
  Surf::create(10)->detect(image, low);
  Surf::create(1000)->detect(image, high);
  EXPECT_GT(low.size(), high.size());
  for (const auto& kp : high) EXPECT_GT(kp.response, 1000);
}

// Rotating the image by 90 degrees (exactly) moves each keypoint and turns its angle by 90 degrees;
// the descriptors stay (nearly) the same.
TEST(SurfTest, ExactQuarterTurnRotatesKeypointsAndKeepsDescriptors) {
  const int n = 161;  // n - 1 divisible by the octave steps, so the sample grids coincide
  const cv::Mat image = Texture(n, n, 4);
  cv::Mat rotated;
  cv::rotate(image, rotated, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (n - 1 - y, x)
  auto surf = NativeSurf(100, 3);
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  surf->detectAndCompute(image, cv::noArray(), k1, d1);
  surf->detectAndCompute(rotated, cv::noArray(), k2, d2);
  ASSERT_GT(k1.size(), 30u);
  int found = 0;
  std::vector<double> angle_errors, distances;
  for (std::size_t i = 0; i < k1.size(); ++i) {
    const cv::Point2f expected(float(n - 1) - k1[i].pt.y, k1[i].pt.x);
    for (std::size_t j = 0; j < k2.size(); ++j) {
      if (cv::norm(k2[j].pt - expected) > 0.3 || std::abs(k2[j].size / k1[i].size - 1) > 0.05) continue;
      ++found;
      angle_errors.push_back(std::abs(AngleDifferenceDeg(k2[j].angle, k1[i].angle + 90)));
      distances.push_back(cv::norm(d1.row(int(i)), d2.row(int(j))));
      EXPECT_EQ(k1[i].class_id, k2[j].class_id);
      break;
    }
  }
  EXPECT_GE(found, int(0.9 * k1.size()));
  EXPECT_LT(Median(angle_errors), 2.0);
  EXPECT_LT(Median(distances), 0.1);  // unit-length descriptors: unrelated ones are ~0.5-1 apart
}

// A 30 degree rotation with interpolation: repeated keypoints turn by the rotation and their descriptors
// find each other among all keypoints of the rotated image.
TEST(SurfTest, ArbitraryRotationChangesOrientationByTheAngleAndDescriptorsMatch) {
  const int n = 241;
  const cv::Mat image = Texture(n, n, 5);
  const cv::Mat A = cv::getRotationMatrix2D(cv::Point2f(float(n - 1) / 2, float(n - 1) / 2), 30, 1.0);
  cv::Mat rotated;
  cv::warpAffine(image, rotated, A, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  auto surf = NativeSurf(100, 3);
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  surf->detectAndCompute(image, cv::noArray(), k1, d1);
  surf->detectAndCompute(rotated, cv::noArray(), k2, d2);
  auto map = [&](cv::Point2f p) {
    return cv::Point2f(float(A.at<double>(0, 0) * p.x + A.at<double>(0, 1) * p.y + A.at<double>(0, 2)),
                       float(A.at<double>(1, 0) * p.x + A.at<double>(1, 1) * p.y + A.at<double>(1, 2)));
  };
  int considered = 0, repeated = 0, nn_correct = 0;
  std::vector<double> angle_errors;
  for (std::size_t i = 0; i < k1.size(); ++i) {
    const cv::Point2f q = map(k1[i].pt);
    const float margin = 12 * k1[i].size / 9;
    if (cv::norm(k1[i].pt - cv::Point2f(120, 120)) > 120 - margin * 1.5f) continue;  // window inside both
    ++considered;
    int partner = -1;
    for (std::size_t j = 0; j < k2.size(); ++j)
      if (cv::norm(k2[j].pt - q) < 1.5 && std::abs(std::log(k2[j].size / k1[i].size)) < 0.2) partner = int(j);
    if (partner < 0) continue;
    ++repeated;
    // The expected orientation: the keypoint's direction mapped through the rotation.
    const double th = k1[i].angle * CV_PI / 180;
    const cv::Point2f dir = map(k1[i].pt + cv::Point2f(float(std::cos(th)), float(std::sin(th)))) - q;
    angle_errors.push_back(std::abs(AngleDifferenceDeg(k2[partner].angle, std::atan2(dir.y, dir.x) * 180 / CV_PI)));
    int best = -1;
    double best_d = 1e9;
    for (int j = 0; j < d2.rows; ++j) {
      const double d = cv::norm(d1.row(int(i)), d2.row(j));
      if (d < best_d) best_d = d, best = j;
    }
    nn_correct += cv::norm(k2[best].pt - q) < 3;
  }
  ASSERT_GT(considered, 40);
  EXPECT_GT(repeated, considered / 2);
  EXPECT_LT(Median(angle_errors), 8.0);
  EXPECT_GT(nn_correct, int(0.8 * repeated));
}

TEST(SurfTest, UprightKeepsTheAngleConstantAndStillDescribes) {
  const cv::Mat image = Texture(160, 120, 6);
  auto surf = Surf::create(100, 4, 2, false, true);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  surf->detectAndCompute(image, cv::noArray(), kps, desc);
  ASSERT_GT(kps.size(), 10u);
  for (const auto& kp : kps) EXPECT_EQ(kp.angle, 0.0f);
  EXPECT_EQ(desc.rows, int(kps.size()));
}

TEST(SurfTest, Feature2DInterface) {
  const cv::Mat image = Texture(160, 120, 7);
  cv::Ptr<cv::Feature2D> surf = Surf::create(50);
  EXPECT_EQ(surf->descriptorSize(), 64);
  EXPECT_EQ(surf->descriptorType(), CV_32F);
  EXPECT_EQ(surf->defaultNorm(), cv::NORM_L2);
  EXPECT_EQ(Surf::create(50, 4, 2, true)->descriptorSize(), 128);

  // detect + compute equals detectAndCompute.
  std::vector<cv::KeyPoint> k1, k2;
  cv::Mat d1, d2;
  surf->detectAndCompute(image, cv::noArray(), k1, d1);
  surf->detect(image, k2);
  surf->compute(image, k2, d2);
  ASSERT_EQ(k1.size(), k2.size());
  ASSERT_GT(k1.size(), 10u);
  EXPECT_EQ(cv::norm(d1, d2, cv::NORM_INF), 0.0);
  for (std::size_t i = 0; i < k1.size(); ++i) {
    EXPECT_EQ(k1[i].pt, k2[i].pt);
    EXPECT_EQ(k1[i].angle, k2[i].angle);
    EXPECT_TRUE(k1[i].class_id == 1 || k1[i].class_id == -1);
    EXPECT_NEAR(cv::norm(d1.row(int(i))), 1.0, 1e-5);  // unit length
    EXPECT_GE(k1[i].angle, 0.0f);
    EXPECT_LT(k1[i].angle, 360.0f);
  }

  // BGR input gives the same as its grey version; OpenCV's matcher takes the descriptors.
  cv::Mat bgr;
  cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  std::vector<cv::KeyPoint> k3;
  cv::Mat d3;
  surf->detectAndCompute(bgr, cv::noArray(), k3, d3);
  EXPECT_EQ(k3.size(), k1.size());
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(surf->defaultNorm()).match(d1, d3, matches);
  ASSERT_EQ(matches.size(), k1.size());
  for (const auto& m : matches) EXPECT_EQ(m.queryIdx, m.trainIdx);
}

TEST(SurfTest, MaskMaxFeaturesAndExtended) {
  const cv::Mat image = Texture(200, 150, 8);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
  mask(cv::Rect(0, 0, 100, 150)).setTo(255);
  std::vector<cv::KeyPoint> all, left, best;
  Surf::create(50)->detect(image, all);
  Surf::create(50)->detect(image, left, mask);
  ASSERT_GT(all.size(), 20u);
  EXPECT_LT(left.size(), all.size());
  for (const auto& kp : left) EXPECT_LT(kp.pt.x, 100.5f);
  Surf::create(50, 4, 2, false, false, 10)->detect(image, best);
  ASSERT_EQ(best.size(), 10u);
  std::vector<float> responses;
  for (const auto& kp : all) responses.push_back(kp.response);
  std::sort(responses.rbegin(), responses.rend());
  for (const auto& kp : best) EXPECT_GE(kp.response, responses[9]);

  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  Surf::create(50, 4, 2, true)->detectAndCompute(image, cv::noArray(), k, d);
  EXPECT_EQ(d.cols, 128);
  EXPECT_NEAR(cv::norm(d.row(0)), 1.0, 1e-5);
}

TEST(SurfTest, UpsampleReportsInputPixels) {
  const double cx = 40.3, cy = 36.6, sigma = 2.0;
  const cv::Mat image = Blob(80, 72, cx, cy, sigma, 40, 180);
  std::vector<cv::KeyPoint> kps;
  Surf::create(100, 2, 2, false, false, 0, true)->detect(image, kps);
  ASSERT_FALSE(kps.empty());
  const auto best = *std::max_element(kps.begin(), kps.end(), [](auto& a, auto& b) { return a.response < b.response; });
  EXPECT_NEAR(best.pt.x, cx, 0.4);
  EXPECT_NEAR(best.pt.y, cy, 0.4);
  EXPECT_NEAR(best.size / 9 / sigma, kBlobScaleRatio, 0.05);
}

// Images whose longer side is below upsample_below_px (640 by default) are upsampled as with `upsample`;
// larger ones are not.
TEST(SurfTest, SmallImagesAreUpsampledByDefault) {
  SurfParams forced;
  forced.upsample = true;
  SurfParams native;
  native.upsample_below_px = 0;
  auto keypoints = [](const SurfParams& p, const cv::Mat& image) {
    std::vector<cv::KeyPoint> kps;
    Surf::create(p)->detect(image, kps);
    return kps;
  };
  const cv::Mat small = Texture(320, 240, 5);
  const std::vector<cv::KeyPoint> by_default = keypoints(SurfParams{}, small), upsampled = keypoints(forced, small);
  ASSERT_EQ(by_default.size(), upsampled.size());
  for (std::size_t i = 0; i < by_default.size(); ++i) EXPECT_EQ(by_default[i].pt, upsampled[i].pt);
  EXPECT_GT(upsampled.size(), keypoints(native, small).size());
  const cv::Mat wrist_sized = Texture(640, 400, 6);
  EXPECT_EQ(keypoints(SurfParams{}, wrist_sized).size(), keypoints(native, wrist_sized).size());
  EXPECT_LT(keypoints(SurfParams{}, wrist_sized).size(), keypoints(forced, wrist_sized).size());
  SurfParams bad;
  bad.upsample_below_px = -1;
  EXPECT_THROW(Surf::create(bad), Error);
}

// Bay et al. 2008's order per subregion: sum dx, sum dy, sum |dx|, sum |dy|; SURF-128 splits the dx sums
// by the sign of dy and the dy sums by the sign of dx (first the negative half, then the rest).
TEST(SurfTest, DescriptorComponentsInThePapersOrder) {
  cv::Mat ramp_x(120, 120, CV_8U), ramp_y(120, 120, CV_8U);
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 120; ++u) {
      ramp_x.at<std::uint8_t>(v, u) = std::uint8_t(u * 2);
      ramp_y.at<std::uint8_t>(v, u) = std::uint8_t(v * 2);
    }
  for (bool extended : {false, true}) {
    const int size = extended ? 128 : 64;
    std::vector<float> dx(size), dy(size);
    surf_detail::Descriptor(Integral(ramp_x), 59.5f, 59.5f, 1.2f, 0.0f, extended, dx.data());
    surf_detail::Descriptor(Integral(ramp_y), 59.5f, 59.5f, 1.2f, 0.0f, extended, dy.data());
    for (int sub = 0; sub < 16; ++sub) {
      const float* a = dx.data() + sub * (size / 16);
      const float* b = dy.data() + sub * (size / 16);
      // Intensity grows along x: dx > 0 and dy = 0 everywhere (so dy >= 0: the second half when extended).
      const int o = extended ? 4 : 0;
      SCOPED_TRACE(testing::Message() << "extended " << extended << " subregion " << sub);
      EXPECT_GT(a[o + 0], 0.001f);
      EXPECT_NEAR(a[o + 1], 0, 1e-6);
      EXPECT_NEAR(a[o + 2], a[o + 0], 1e-6);
      EXPECT_NEAR(a[o + 3], 0, 1e-6);
      // Along y: dy > 0, dx = 0 (dx >= 0: the second half when extended).
      EXPECT_NEAR(b[o + 0], 0, 1e-6);
      EXPECT_GT(b[o + 1], 0.001f);
      EXPECT_NEAR(b[o + 2], 0, 1e-6);
      EXPECT_NEAR(b[o + 3], b[o + 1], 1e-6);
      if (extended)
        for (int k = 0; k < 4; ++k) {
          EXPECT_NEAR(a[k], 0, 1e-6);
          EXPECT_NEAR(b[k], 0, 1e-6);
        }
    }
  }
}

TEST(SurfTest, BadInputThrows) {
  EXPECT_THROW(Surf::create(-1), Error);
  EXPECT_THROW(Surf::create(NAN), Error);
  EXPECT_THROW(Surf::create(100, 0), Error);
  EXPECT_THROW(Surf::create(100, 4, 0), Error);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  EXPECT_THROW(Surf::create()->detectAndCompute(cv::Mat(), cv::noArray(), kps, desc), Error);
  Surf::create()->detect(cv::Mat(), kps);  // OpenCV's detect() returns nothing for an empty image
  EXPECT_TRUE(kps.empty());
  EXPECT_THROW(Surf::create()->detect(cv::Mat(50, 50, CV_32F, cv::Scalar(0)), kps), Error);
  EXPECT_THROW(Surf::create()->detect(cv::Mat(50, 50, CV_8U, cv::Scalar(0)), kps, cv::Mat(10, 10, CV_8U)), Error);
  // An image smaller than the first filter: no keypoints, no crash.
  EXPECT_NO_THROW(Surf::create()->detect(cv::Mat(8, 8, CV_8U, cv::Scalar(3)), kps));
  EXPECT_TRUE(kps.empty());
}

// The accuracy target on the Oxford graffiti pair (real photos, ground-truth homography).
class SurfGrafTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::string(VSRRT_SHARED_DATA_DIR) + "/oxford-graf";
    if (!std::filesystem::exists(dir_ + "/graf1.png"))
      GTEST_SKIP() << "recorded data missing: " << dir_ << " (graf1.png, graf2.png, H_graf1_to_graf2.txt)";
  }
  std::string dir_;
};

struct RatioOutcome {
  int matches = 0;
  double precision = 0;
};

RatioOutcome MatchAt(const Features& a, const Features& b, const Homography& H, double ratio) {
  MatchParams mp;
  mp.ratio = ratio;
  const MatchResult r = MatchFeatures(a, b, mp);
  const HomographyCheck c = CheckWithHomography(r.matches, a, b, H, 3.0);
  return {int(r.matches.size()), c.precision};
}

TEST_F(SurfGrafTest, TunedSurfReachesThePrecisionTargetOnGraf1ToGraf2) {
  FeatureParams fp;
  fp.detector = "surf";
  fp.surf_upsample = true;  // the images are 400 x 320: work on 2x as SIFT does
  fp.surf_hessian_threshold = 50;
  fp.surf_octaves = 2;
  const FeatureExtractor extractor(fp);
  const Features f1 = extractor.Extract(cv::imread(dir_ + "/graf1.png", cv::IMREAD_GRAYSCALE));
  const Features f2 = extractor.Extract(cv::imread(dir_ + "/graf2.png", cv::IMREAD_GRAYSCALE));
  const Homography H = ReadHomography(dir_ + "/H_graf1_to_graf2.txt");
  const RatioOutcome at07 = MatchAt(f1, f2, H, 0.7), at05 = MatchAt(f1, f2, H, 0.5);
  RecordProperty("matches_0.7", at07.matches);
  RecordProperty("matches_0.5", at05.matches);
  EXPECT_GE(at07.precision, 0.95) << at07.matches << " matches";
  EXPECT_GE(at05.precision, 0.99) << at05.matches << " matches";
  EXPECT_GE(at05.matches, 150);
}

// The defaults (FeatureParams{}, the CLI's): the 400x320 images are upsampled (SurfParams::upsample_below_px).
TEST_F(SurfGrafTest, DefaultsReachThePrecisionTargetOnGraf1ToGraf2) {
  const FeatureExtractor extractor(FeatureParams{});
  const Features f1 = extractor.Extract(cv::imread(dir_ + "/graf1.png", cv::IMREAD_GRAYSCALE));
  const Features f2 = extractor.Extract(cv::imread(dir_ + "/graf2.png", cv::IMREAD_GRAYSCALE));
  const Homography H = ReadHomography(dir_ + "/H_graf1_to_graf2.txt");
  const RatioOutcome at07 = MatchAt(f1, f2, H, 0.7);
  RecordProperty("matches_0.7", at07.matches);
  EXPECT_GE(at07.precision, 0.95) << at07.matches << " matches";
  EXPECT_GE(at07.matches, 150);
}

// Without the upsampling (the paper's SURF on the image as it is) fewer, less precise matches survive.
TEST_F(SurfGrafTest, NativeResolutionStaysUseful) {
  FeatureParams fp;
  fp.surf_upsample_below_px = 0;
  const FeatureExtractor extractor(fp);
  const Features f1 = extractor.Extract(cv::imread(dir_ + "/graf1.png", cv::IMREAD_GRAYSCALE));
  const Features f2 = extractor.Extract(cv::imread(dir_ + "/graf2.png", cv::IMREAD_GRAYSCALE));
  const Homography H = ReadHomography(dir_ + "/H_graf1_to_graf2.txt");
  const RatioOutcome at07 = MatchAt(f1, f2, H, 0.7);
  EXPECT_GE(at07.precision, 0.9) << at07.matches << " matches";
  EXPECT_GE(at07.matches, 100);
}

}  // namespace
}  // namespace vsrrt
