#pragma once
// Keypoint detectors and descriptors selected by name: SURF (written here) and OpenCV's SIFT, ORB,
// AKAZE and BRISK, run on plain vsrrt images.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/image.h"

namespace vsrrt {

/// Which detector to run and how; plain data with documented defaults, loadable from YAML.
struct FeatureParams {
  std::string detector = "surf";  ///< "surf", "sift", "orb", "akaze" or "brisk" (case-insensitive).
  int max_features = 0;           ///< Keep the N strongest keypoints; 0 = all (ORB then uses 1000).
  double surf_hessian_threshold = 100;  ///< SURF determinant threshold (see SurfParams).
  int surf_octaves = 4;                 ///< SURF octaves.
  int surf_octave_layers = 2;           ///< SURF scales per octave.
  bool surf_extended = false;           ///< SURF 128-value descriptor.
  bool surf_upright = false;            ///< U-SURF (no orientation).
  bool surf_upsample = false;           ///< SURF on the image upsampled 2x (finer scales for small images).
  int surf_upsample_below_px = 640;     ///< SURF upsamples images whose longer side is below this [px]; 0 = never (see SurfParams).

  /// Checks the values. @throws vsrrt::Error naming the field and value (unknown detector: lists the valid).
  void Validate() const;
  /// Reads the fields present in `node` (others keep their defaults); `context` names the file in errors.
  /// @throws vsrrt::Error on a field of the wrong type or an invalid value.
  static FeatureParams FromYaml(const YAML::Node& node, const std::string& context);
  /// All fields, for run records.
  nlohmann::json ToJson() const;
};

/// Keeps the n strongest keypoints (by response) and their descriptor rows, stable on ties; n <= 0 or
/// fewer keypoints keeps all. `descriptors` may be empty (keypoints not described yet, as in SURF's
/// detector); otherwise it has one row per keypoint. For detectors without a keypoint budget of their own.
void RetainStrongest(std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors, int n);

/// Names accepted by FeatureParams::detector, lower case.
const std::vector<std::string>& DetectorNames();

/// One keypoint in plain data. Pixel centres are at integers.
struct Keypoint {
  float x = 0, y = 0;       ///< Position [px].
  float size = 0;           ///< Diameter of the neighbourhood [px] as the detector reports it.
  float angle = -1;         ///< Orientation [deg] in [0, 360), from +x towards +y; -1 when none.
  float response = 0;       ///< Detector strength.
  int octave = 0;           ///< Pyramid octave as the detector reports it.
  int laplacian_sign = 0;   ///< SURF: sign of the Laplacian (+1 / -1); 0 for other detectors.
};

/// Keypoints and their descriptors (one row each: CV_32F for SURF / SIFT, CV_8U binary otherwise).
struct Features {
  std::string detector;             ///< Lower-case detector name.
  int image_width = 0, image_height = 0;  ///< [px]
  std::vector<Keypoint> keypoints;  ///< In detection order.
  cv::Mat descriptors;              ///< One row per keypoint.
  bool empty() const { return keypoints.empty(); }  ///< No keypoints.
  /// True when the descriptors are binary (compared with the Hamming distance).
  bool binary() const { return descriptors.depth() == CV_8U; }
};

/// Creates the OpenCV feature object for the parameters. @throws vsrrt::Error on invalid parameters.
cv::Ptr<cv::Feature2D> CreateFeature2D(const FeatureParams& params);

/// Detects and describes features, reusing one detector object across images.
class FeatureExtractor {
 public:
  /// @throws vsrrt::Error on invalid parameters (e.g. an unknown detector name, listing the valid ones).
  explicit FeatureExtractor(const FeatureParams& params);
  /// Features of a grey (1 channel) or RGB (3 channel) image. @throws vsrrt::Error on an empty image or
  /// another channel count.
  Features Extract(const ImageU8& image) const;
  /// Features of a cv::Mat (CV_8UC1 grey or CV_8UC3 BGR, as OpenCV reads it). @throws vsrrt::Error.
  Features Extract(const cv::Mat& image) const;
  const FeatureParams& params() const { return params_; }  ///< The parameters in use.

 private:
  FeatureParams params_;
  cv::Ptr<cv::Feature2D> feature2d_;
};

/// Converts to OpenCV keypoints (laplacian_sign goes to class_id).
std::vector<cv::KeyPoint> ToCvKeypoints(const std::vector<Keypoint>& keypoints);

/// Converts from OpenCV keypoints; class_id becomes laplacian_sign when `has_laplacian` (SURF).
std::vector<Keypoint> FromCvKeypoints(const std::vector<cv::KeyPoint>& keypoints, bool has_laplacian);

/// JSON array of {x, y, size, angle, response, octave, laplacian_sign}.
nlohmann::json ToJson(const std::vector<Keypoint>& keypoints);

}  // namespace vsrrt
