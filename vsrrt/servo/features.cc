#include "vsrrt/servo/features.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/servo/surf.h"

namespace vsrrt {
namespace {

constexpr int kOrbDefaultFeatures = 1000;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}


}  // namespace

void RetainStrongest(std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors, int n) {
  if (n <= 0 || int(keypoints.size()) <= n) return;
  std::vector<int> order(keypoints.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return keypoints[a].response > keypoints[b].response; });
  order.resize(n);
  std::vector<cv::KeyPoint> kept(n);
  for (int i = 0; i < n; ++i) kept[i] = keypoints[order[i]];
  keypoints = std::move(kept);
  if (descriptors.empty()) return;
  cv::Mat kept_desc(n, descriptors.cols, descriptors.type());
  for (int i = 0; i < n; ++i) descriptors.row(order[i]).copyTo(kept_desc.row(i));
  descriptors = kept_desc;
}

const std::vector<std::string>& DetectorNames() {
  static const std::vector<std::string> kNames = {"surf", "sift", "orb", "akaze", "brisk"};
  return kNames;
}

void FeatureParams::Validate() const {
  const std::string name = Lower(detector);
  const auto& names = DetectorNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    Throw("unknown detector '{}': valid are {}", detector, fmt::join(names, ", "));
  if (max_features < 0) Throw("max_features = {} must be >= 0 (0 = all)", max_features);
  if (!std::isfinite(surf_hessian_threshold) || surf_hessian_threshold < 0)
    Throw("surf_hessian_threshold = {} must be finite and >= 0", surf_hessian_threshold);
  if (surf_octaves < 1 || surf_octaves > 12) Throw("surf_octaves = {} must be in [1, 12]", surf_octaves);
  if (surf_octave_layers < 1 || surf_octave_layers > 16)
    Throw("surf_octave_layers = {} must be in [1, 16]", surf_octave_layers);
  if (surf_upsample_below_px < 0) Throw("surf_upsample_below_px = {} must be >= 0 (0 = never)", surf_upsample_below_px);
}

FeatureParams FeatureParams::FromYaml(const YAML::Node& node, const std::string& context) {
  FeatureParams p;
  CheckFields(node,
              {"detector", "max_features", "surf_hessian_threshold", "surf_octaves", "surf_octave_layers",
               "surf_extended", "surf_upright", "surf_upsample", "surf_upsample_below_px"},
              context);
  p.detector = ReadFieldOr<std::string>(node, "detector", context, p.detector);
  p.max_features = ReadFieldOr<int>(node, "max_features", context, p.max_features);
  p.surf_hessian_threshold = ReadFieldOr<double>(node, "surf_hessian_threshold", context, p.surf_hessian_threshold);
  p.surf_octaves = ReadFieldOr<int>(node, "surf_octaves", context, p.surf_octaves);
  p.surf_octave_layers = ReadFieldOr<int>(node, "surf_octave_layers", context, p.surf_octave_layers);
  p.surf_extended = ReadFieldOr<bool>(node, "surf_extended", context, p.surf_extended);
  p.surf_upright = ReadFieldOr<bool>(node, "surf_upright", context, p.surf_upright);
  p.surf_upsample = ReadFieldOr<bool>(node, "surf_upsample", context, p.surf_upsample);
  p.surf_upsample_below_px = ReadFieldOr<int>(node, "surf_upsample_below_px", context, p.surf_upsample_below_px);
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

nlohmann::json FeatureParams::ToJson() const {
  return {{"detector", Lower(detector)},
          {"max_features", max_features},
          {"surf_hessian_threshold", surf_hessian_threshold},
          {"surf_octaves", surf_octaves},
          {"surf_octave_layers", surf_octave_layers},
          {"surf_extended", surf_extended},
          {"surf_upright", surf_upright},
          {"surf_upsample", surf_upsample},
          {"surf_upsample_below_px", surf_upsample_below_px}};
}

cv::Ptr<cv::Feature2D> CreateFeature2D(const FeatureParams& params) {
  params.Validate();
  const std::string name = Lower(params.detector);
  if (name == "surf") {
    SurfParams p;
    p.hessian_threshold = params.surf_hessian_threshold;
    p.n_octaves = params.surf_octaves;
    p.n_octave_layers = params.surf_octave_layers;
    p.extended = params.surf_extended;
    p.upright = params.surf_upright;
    p.max_features = params.max_features;
    p.upsample = params.surf_upsample;
    p.upsample_below_px = params.surf_upsample_below_px;
    return Surf::create(p);
  }
  if (name == "sift") return cv::SIFT::create(params.max_features);
  if (name == "orb") return cv::ORB::create(params.max_features > 0 ? params.max_features : kOrbDefaultFeatures);
  if (name == "akaze") return cv::AKAZE::create();
  return cv::BRISK::create();  // "brisk": Validate() admitted nothing else
}

FeatureExtractor::FeatureExtractor(const FeatureParams& params) : params_(params) {
  feature2d_ = CreateFeature2D(params_);
  params_.detector = Lower(params_.detector);
}

Features FeatureExtractor::Extract(const ImageU8& image) const {
  if (image.empty() || image.width <= 0 || image.height <= 0)
    Throw("feature extraction: the image is empty");
  if (image.channels != 1 && image.channels != 3)
    Throw("feature extraction: image has {} channels, expected 1 (grey) or 3 (RGB)", image.channels);
  if (image.data.size() != std::size_t(image.width) * image.height * image.channels)
    Throw("feature extraction: image data has {} values, expected {}x{}x{}", image.data.size(), image.width,
          image.height, image.channels);
  const cv::Mat view(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat grey;
  if (image.channels == 3)
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  else
    grey = view;
  return Extract(grey);
}

Features FeatureExtractor::Extract(const cv::Mat& image) const {
  if (image.empty()) Throw("feature extraction: the image is empty");
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3)
    Throw("feature extraction: image type {} is not CV_8UC1 or CV_8UC3", cv::typeToString(image.type()));
  cv::Mat grey;
  if (image.type() == CV_8UC3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  feature2d_->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  // SURF and SIFT honour max_features themselves; AKAZE and BRISK have no budget: keep the strongest.
  if (params_.detector == "akaze" || params_.detector == "brisk")
    RetainStrongest(keypoints, descriptors, params_.max_features);
  Features features;
  features.detector = params_.detector;
  features.image_width = image.cols;
  features.image_height = image.rows;
  features.keypoints = FromCvKeypoints(keypoints, params_.detector == "surf");
  features.descriptors = descriptors;
  return features;
}

std::vector<cv::KeyPoint> ToCvKeypoints(const std::vector<Keypoint>& keypoints) {
  std::vector<cv::KeyPoint> out;
  out.reserve(keypoints.size());
  for (const Keypoint& k : keypoints)
    out.emplace_back(cv::Point2f(k.x, k.y), k.size, k.angle, k.response, k.octave,
                     k.laplacian_sign != 0 ? k.laplacian_sign : -1);
  return out;
}

std::vector<Keypoint> FromCvKeypoints(const std::vector<cv::KeyPoint>& keypoints, bool has_laplacian) {
  std::vector<Keypoint> out;
  out.reserve(keypoints.size());
  for (const cv::KeyPoint& k : keypoints) {
    Keypoint p;
    p.x = k.pt.x;
    p.y = k.pt.y;
    p.size = k.size;
    p.angle = k.angle;
    p.response = k.response;
    p.octave = k.octave;
    p.laplacian_sign = has_laplacian ? (k.class_id >= 0 ? 1 : -1) : 0;
    out.push_back(p);
  }
  return out;
}

nlohmann::json ToJson(const std::vector<Keypoint>& keypoints) {
  nlohmann::json out = nlohmann::json::array();
  for (const Keypoint& k : keypoints)
    out.push_back({{"x", k.x}, {"y", k.y}, {"size", k.size}, {"angle", k.angle}, {"response", k.response},
                   {"octave", k.octave}, {"laplacian_sign", k.laplacian_sign}});
  return out;
}

}  // namespace vsrrt
