// vsrrt match: keypoints of two images, kNN + ratio test (+ options), and their correctness under a homography.
#include <cmath>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "apps/vsrrt/command.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/image.h"
#include "vsrrt/servo/features.h"
#include "vsrrt/servo/matcher.h"

namespace vsrrt::app {
namespace {

struct MatchOptions {
  std::string img1, img2, homography, config, out;
  std::string detector = "surf";
  std::string matcher = "bf";
  double ratio = 0.7;
  int max_matches = 0;
  bool ransac = false;
  double ransac_px = 3.0;
  bool cross_check = false;
  int max_features = 0;
  double surf_threshold = 100;
  int surf_octaves = 4;
  bool surf_upsample = false;
  int surf_upsample_below = 640;
  bool surf_upright = false;
  bool surf_extended = false;
  double tolerance_px = 3.0;
};

cv::Mat ToMat(const ImageU8& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data())).clone();
}

// The two images side by side (RGB), keypoints as small grey circles, matches as lines: green when H
// confirms them, red when it does not, yellow without H.
ImageU8 DrawMatches(const ImageU8& a, const ImageU8& b, const Features& fa, const Features& fb,
                    const MatchResult& result, const std::optional<HomographyCheck>& check) {
  const cv::Mat ma = ToMat(a), mb = ToMat(b);
  cv::Mat canvas(std::max(ma.rows, mb.rows), ma.cols + mb.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  ma.copyTo(canvas(cv::Rect(0, 0, ma.cols, ma.rows)));
  mb.copyTo(canvas(cv::Rect(ma.cols, 0, mb.cols, mb.rows)));
  const cv::Point2f offset(float(ma.cols), 0);
  for (const Keypoint& k : fa.keypoints) cv::circle(canvas, cv::Point2f(k.x, k.y), 2, cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  for (const Keypoint& k : fb.keypoints)
    cv::circle(canvas, cv::Point2f(k.x, k.y) + offset, 2, cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
  // Correct ones first, wrong ones on top so that they show.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < result.matches.size(); ++i) {
      const bool correct = check ? bool(check->correct[i]) : true;
      if ((pass == 0) != correct) continue;
      const FeatureMatch& m = result.matches[i];
      const cv::Point2f p(fa.keypoints[m.query_idx].x, fa.keypoints[m.query_idx].y);
      const cv::Point2f q = cv::Point2f(fb.keypoints[m.train_idx].x, fb.keypoints[m.train_idx].y) + offset;
      const cv::Scalar colour = !check ? cv::Scalar(240, 220, 0) : correct ? cv::Scalar(0, 220, 0) : cv::Scalar(255, 0, 0);
      cv::line(canvas, p, q, colour, 1, cv::LINE_AA);
      cv::circle(canvas, p, 3, colour, 1, cv::LINE_AA);
      cv::circle(canvas, q, 3, colour, 1, cv::LINE_AA);
    }
  ImageU8 out(canvas.cols, canvas.rows, 3);
  for (int v = 0; v < canvas.rows; ++v)
    std::copy(canvas.ptr<std::uint8_t>(v), canvas.ptr<std::uint8_t>(v) + canvas.cols * 3,
              out.data.begin() + std::size_t(v) * canvas.cols * 3);
  return out;
}

int RunMatch(const MatchOptions& o, const CLI::App& sub) {
  // Parameters: the config file (if any), then the flags given on the command line.
  FeatureParams fp;
  MatchParams mp;
  if (!o.config.empty()) {
    const YAML::Node root = LoadYamlFile(o.config);
    fp = FeatureParams::FromYaml(root["features"], o.config + ": features");
    mp = MatchParams::FromYaml(root["matching"], o.config + ": matching");
  }
  auto given = [&](const char* name) { return sub.get_option(name)->count() > 0; };
  if (given("--detector") || o.config.empty()) fp.detector = o.detector;
  if (given("--max-features")) fp.max_features = o.max_features;
  if (given("--surf-threshold")) fp.surf_hessian_threshold = o.surf_threshold;
  if (given("--surf-octaves")) fp.surf_octaves = o.surf_octaves;
  if (given("--surf-upsample")) fp.surf_upsample = o.surf_upsample;
  if (given("--surf-upsample-below")) fp.surf_upsample_below_px = o.surf_upsample_below;
  if (given("--surf-upright")) fp.surf_upright = o.surf_upright;
  if (given("--surf-extended")) fp.surf_extended = o.surf_extended;
  if (given("--matcher") || o.config.empty()) mp.matcher = o.matcher;
  if (given("--ratio") || o.config.empty()) mp.ratio = o.ratio;
  if (given("--max-matches")) mp.max_matches = o.max_matches;
  if (given("--ransac")) mp.ransac_homography = o.ransac;
  if (given("--ransac-px")) mp.ransac_reprojection_px = o.ransac_px;
  if (given("--cross-check")) mp.cross_check = o.cross_check;
  WithErrorContext("invalid parameter", [&] {
    fp.Validate();
    mp.Validate();
  });
  if (!std::isfinite(o.tolerance_px) || o.tolerance_px <= 0) Throw("--tolerance = {} must be > 0 [px]", o.tolerance_px);

  // Inputs, all read before anything is computed or written.
  const ImageU8 image1 = ReadImage(o.img1), image2 = ReadImage(o.img2);
  std::optional<Homography> H;
  if (!o.homography.empty()) H = ReadHomography(o.homography);

  // Features, matches and their check.
  const FeatureExtractor extractor(fp);
  const Features f1 = extractor.Extract(image1), f2 = extractor.Extract(image2);
  const MatchResult result = MatchFeatures(f1, f2, mp);
  std::optional<HomographyCheck> check;
  if (H) check = CheckWithHomography(result.matches, f1, f2, *H, o.tolerance_px);

  nlohmann::json json = {{"img1", o.img1},
                         {"img2", o.img2},
                         {"detector", fp.ToJson()["detector"]},
                         {"ratio", mp.ratio},
                         {"params", {{"features", fp.ToJson()}, {"matching", mp.ToJson()}}},
                         {"status", to_string(result.status)},
                         {"counts", result.ToJson()["counts"]},
                         {"keypoints1", ToJson(f1.keypoints)},
                         {"keypoints2", ToJson(f2.keypoints)}};
  nlohmann::json matches = result.ToJson()["matches"];
  if (result.has_homography) json["ransac_homography"] = result.homography;
  if (check) {
    for (std::size_t i = 0; i < matches.size(); ++i) matches[i]["correct"] = bool(check->correct[i]);
    json["homography"] = *H;
    json["homography_file"] = o.homography;
    json["tolerance_px"] = o.tolerance_px;
    json["correct"] = check->num_correct;
    json["precision"] = check->precision;
  }
  json["matches"] = matches;
  const ImageU8 picture = DrawMatches(image1, image2, f1, f2, result, check);

  // Outputs, each written whole.
  MakeDirectories(o.out);
  WritePng(o.out + "/matches.png", picture);
  WriteJson(o.out + "/matches.json", json);

  std::string summary = fmt::format("{}: {} / {} keypoints, {} matches at ratio {}", fp.ToJson()["detector"].get<std::string>(),
                                    f1.keypoints.size(), f2.keypoints.size(), result.matches.size(), mp.ratio);
  if (check) summary += fmt::format(", {} correct, precision {:.3f}", check->num_correct, check->precision);
  fmt::print("{} [{}]\n", summary, to_string(result.status));
  return result.ok() ? kExitOk : kExitFailure;
}

const int kMatchRegistered = RegisterCommand({
    "match",
    "Match keypoints of two images (SURF, SIFT, ORB, AKAZE, BRISK; kNN + Lowe ratio), check them with a homography",
    50,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<MatchOptions>();
      sub.add_option("--img1", o->img1, "First (query) image, PNG or JPEG")->required();
      sub.add_option("--img2", o->img2, "Second (train) image")->required();
      sub.add_option("--homography", o->homography,
                     "Ground truth: 3x3 row-major text file mapping img1 pixels to img2 pixels");
      sub.add_option("--config", o->config, "YAML file with 'features:' and 'matching:' parameter maps");
      sub.add_option("--detector", o->detector, "surf, sift, orb, akaze or brisk")->capture_default_str();
      sub.add_option("--matcher", o->matcher, "bf (brute force) or flann")->capture_default_str();
      sub.add_option("--ratio", o->ratio, "Lowe ratio threshold in (0, 1]; 1 keeps every nearest neighbour")
          ->capture_default_str();
      sub.add_option("--max-matches", o->max_matches, "Keep the N best matches by distance (0 = all)");
      sub.add_flag("--ransac", o->ransac, "Keep only the inliers of a RANSAC homography");
      sub.add_option("--ransac-px", o->ransac_px, "RANSAC inlier threshold [px]")->capture_default_str();
      sub.add_flag("--cross-check", o->cross_check, "Keep only mutual nearest neighbours");
      sub.add_option("--max-features", o->max_features, "Keep the N strongest keypoints per image (0 = all)");
      sub.add_option("--surf-threshold", o->surf_threshold, "SURF Hessian threshold")->capture_default_str();
      sub.add_option("--surf-octaves", o->surf_octaves, "SURF octaves")->capture_default_str();
      sub.add_flag("--surf-upsample", o->surf_upsample, "SURF on the image upsampled 2x, whatever its size");
      sub.add_option("--surf-upsample-below", o->surf_upsample_below,
                     "SURF upsamples 2x images whose longer side is below this [px] (0: never; the paper's "
                     "SURF works on the image as it is)")
          ->capture_default_str();
      sub.add_flag("--surf-upright", o->surf_upright, "U-SURF: no orientation");
      sub.add_flag("--surf-extended", o->surf_extended, "SURF 128-value descriptor");
      sub.add_option("--tolerance", o->tolerance_px, "A match is correct within this distance under H [px]")
          ->capture_default_str();
      sub.add_option("--out", o->out, "Output folder for matches.png and matches.json")->required();
      return [o, &sub] { return RunMatch(*o, sub); };
    },
});

}  // namespace
}  // namespace vsrrt::app
