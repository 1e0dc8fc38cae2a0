#include "vsrrt/servo/servo_reference.h"

#include <cmath>
#include <filesystem>

#include <opencv2/core/persistence.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/servo/masked_feature_extractor.h"

namespace vsrrt {
namespace {

constexpr const char* kImageFile = "reference.png";
constexpr const char* kJsonFile = "reference.json";
constexpr const char* kFeaturesFile = "features.yml";
constexpr const char* kMaskFile = "mask.png";
constexpr const char* kDepthFile = "depth_mm.png";

nlohmann::json IntrinsicsJson(const CameraIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
          {"distortion", {k.k1, k.k2, k.p1, k.p2, k.k3}}};
}

CameraIntrinsics IntrinsicsFromJson(const nlohmann::json& j, const std::string& context) {
  try {
    CameraIntrinsics k;
    k.width = j.at("width").get<int>();
    k.height = j.at("height").get<int>();
    k.fx = j.at("fx").get<double>();
    k.fy = j.at("fy").get<double>();
    k.cx = j.at("cx").get<double>();
    k.cy = j.at("cy").get<double>();
    const auto d = j.at("distortion").get<std::vector<double>>();
    if (d.size() != 5) Throw("{}: 'intrinsics.distortion' has {} values, expected 5", context, d.size());
    k.k1 = d[0], k.k2 = d[1], k.p1 = d[2], k.p2 = d[3], k.k3 = d[4];
    return k;
  } catch (const nlohmann::json::exception& e) {
    Throw("{}: field 'intrinsics' is invalid: {}", context, e.what());
  }
}

// A YAML node holding the fields of a flat JSON object of scalars (for the parameter loaders).
YAML::Node ScalarsToYaml(const nlohmann::json& j) {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& [key, value] : j.items()) {
    if (value.is_boolean()) node[key] = value.get<bool>();
    else if (value.is_number_integer()) node[key] = value.get<long long>();
    else if (value.is_number()) node[key] = value.get<double>();
    else if (value.is_string()) node[key] = value.get<std::string>();
  }
  return node;
}

void CheckMaskAndDepth(const ServoReference& r, const std::string& what) {
  if (!r.mask.empty() && (r.mask.channels != 1 || r.mask.width != r.image.width || r.mask.height != r.image.height ||
                          r.mask.data.size() != std::size_t(r.mask.width) * r.mask.height))
    Throw("{}: mask is {}x{}x{}, expected {}x{}x1", what, r.mask.width, r.mask.height, r.mask.channels,
          r.image.width, r.image.height);
  if (!r.depth.empty() && (r.depth.channels != 1 || r.depth.width != r.image.width ||
                           r.depth.height != r.image.height ||
                           r.depth.data.size() != std::size_t(r.depth.width) * r.depth.height))
    Throw("{}: depth image is {}x{}x{}, expected {}x{}x1", what, r.depth.width, r.depth.height, r.depth.channels,
          r.image.width, r.image.height);
}

}  // namespace

void CheckIntrinsics(const CameraIntrinsics& k, const std::string& what) {
  if (k.width <= 0 || k.height <= 0) Throw("{}: intrinsics size {}x{} must be positive", what, k.width, k.height);
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || k.fx <= 0 || k.fy <= 0)
    Throw("{}: focal lengths fx = {}, fy = {} must be finite and > 0 [px]", what, k.fx, k.fy);
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy) || k.cx < -0.5 || k.cx > k.width - 0.5 || k.cy < -0.5 ||
      k.cy > k.height - 0.5)
    Throw("{}: principal point ({}, {}) is not inside the {}x{} image [px]", what, k.cx, k.cy, k.width, k.height);
  for (double d : {k.k1, k.k2, k.p1, k.p2, k.k3})
    if (!std::isfinite(d)) Throw("{}: distortion coefficient {} is not finite", what, d);
}

void CheckImageFits(const ImageU8& image, const CameraIntrinsics& k, const std::string& what) {
  if (image.empty() || image.width <= 0 || image.height <= 0) Throw("{}: the image is empty", what);
  if (image.channels != 1 && image.channels != 3)
    Throw("{}: image has {} channels, expected 1 (grey) or 3 (RGB)", what, image.channels);
  if (image.data.size() != std::size_t(image.width) * image.height * image.channels)
    Throw("{}: image data has {} values, expected {}x{}x{}", what, image.data.size(), image.width, image.height,
          image.channels);
  if (image.width != k.width || image.height != k.height)
    Throw("{}: image is {}x{} px but the camera intrinsics are {}x{}", what, image.width, image.height, k.width,
          k.height);
}

ServoReference MakeServoReference(ImageU8 image, const CameraIntrinsics& intrinsics, const FeatureParams& params,
                                  ImageU8 mask, ImageF depth) {
  CheckIntrinsics(intrinsics, "reference");
  CheckImageFits(image, intrinsics, "reference");
  ServoReference r;
  r.image = std::move(image);
  r.intrinsics = intrinsics;
  r.mask = std::move(mask);
  r.depth = std::move(depth);
  CheckMaskAndDepth(r, "reference");
  const MaskedFeatureExtractor extractor(params);
  r.feature_params = extractor.params();
  r.features = extractor.Extract(r.image, r.mask);
  return r;
}

void SaveServoReference(const ServoReference& r, const std::string& dir) {
  CheckIntrinsics(r.intrinsics, "reference");
  CheckImageFits(r.image, r.intrinsics, "reference");
  CheckMaskAndDepth(r, "reference");
  // Features through OpenCV's FileStorage, in memory first so that the file is written atomically.
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const std::vector<cv::KeyPoint> keypoints = ToCvKeypoints(r.features.keypoints);
  cv::write(fs, "keypoints", keypoints);
  fs << "descriptors" << r.features.descriptors;
  const std::string features_text = fs.releaseAndGetString();

  nlohmann::json json = {{"intrinsics", IntrinsicsJson(r.intrinsics)},
                         {"feature_params", r.feature_params.ToJson()},
                         {"detector", r.features.detector},
                         {"keypoints", r.features.keypoints.size()},
                         {"image", kImageFile},
                         {"features", kFeaturesFile},
                         {"mask", r.mask.empty() ? nlohmann::json() : nlohmann::json(kMaskFile)},
                         {"depth_mm", r.depth.empty() ? nlohmann::json() : nlohmann::json(kDepthFile)}};
  MakeDirectories(dir);
  WritePng(dir + "/" + kImageFile, r.image);
  if (!r.mask.empty()) WritePng(dir + "/" + kMaskFile, r.mask);
  if (!r.depth.empty()) WritePng(dir + "/" + kDepthFile, DepthToMillimetres(r.depth));
  WriteFileAtomic(dir + "/" + kFeaturesFile, features_text);
  WriteJson(dir + "/" + kJsonFile, json);  // last: a folder with reference.json is complete
}

ServoReference LoadServoReference(const std::string& dir) {
  const std::string json_path = dir + "/" + kJsonFile;
  if (!std::filesystem::exists(json_path)) Throw("reference folder '{}' has no {}", dir, kJsonFile);
  const nlohmann::json json = LoadJsonFile(json_path);
  if (!json.contains("intrinsics") || !json.contains("feature_params"))
    Throw("{}: missing field 'intrinsics' or 'feature_params'", json_path);
  ServoReference r;
  r.intrinsics = IntrinsicsFromJson(json["intrinsics"], json_path);
  CheckIntrinsics(r.intrinsics, json_path);
  r.feature_params = FeatureParams::FromYaml(ScalarsToYaml(json["feature_params"]), json_path + ": feature_params");
  r.image = ReadImage(dir + "/" + kImageFile);
  CheckImageFits(r.image, r.intrinsics, dir + "/" + kImageFile);
  if (json.value("mask", nlohmann::json()).is_string()) r.mask = ReadImage(dir + "/" + kMaskFile, /*grey=*/true);
  if (json.value("depth_mm", nlohmann::json()).is_string()) {
    const ImageU16 mm = ReadPng16(dir + "/" + kDepthFile);
    r.depth = ImageF(mm.width, mm.height, 1);
    for (std::size_t i = 0; i < mm.data.size(); ++i)
      r.depth.data[i] = mm.data[i] > 0 ? float(mm.data[i]) * 1e-3f : NAN;
  }
  CheckMaskAndDepth(r, dir);

  const std::string features_path = dir + "/" + kFeaturesFile;
  const std::string text = ReadTextFile(features_path);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  try {
    cv::FileStorage fs(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    cv::read(fs["keypoints"], keypoints);
    fs["descriptors"] >> descriptors;
  } catch (const cv::Exception& e) {
    Throw("{}: not a features file: {}", features_path, e.what());
  }
  if (int(keypoints.size()) != descriptors.rows)
    Throw("{}: {} keypoints but {} descriptor rows", features_path, keypoints.size(), descriptors.rows);
  const FeatureParams lower = MaskedFeatureExtractor(r.feature_params).params();
  r.feature_params = lower;
  r.features.detector = lower.detector;
  r.features.image_width = r.image.width;
  r.features.image_height = r.image.height;
  r.features.keypoints = FromCvKeypoints(keypoints, lower.detector == "surf");
  r.features.descriptors = descriptors;
  return r;
}

}  // namespace vsrrt
