#include "vsrrt/servo/masked_feature_extractor.h"

#include <algorithm>
#include <cctype>

#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
MaskedFeatureExtractor::MaskedFeatureExtractor(const FeatureParams& params) : params_(params) {
  feature2d_ = CreateFeature2D(params_);
  std::transform(params_.detector.begin(), params_.detector.end(), params_.detector.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
}

Features MaskedFeatureExtractor::Extract(const ImageU8& image, const ImageU8& mask) const {
  if (image.empty() || image.width <= 0 || image.height <= 0) Throw("feature extraction: the image is empty");
  if (image.channels != 1 && image.channels != 3)
    Throw("feature extraction: image has {} channels, expected 1 (grey) or 3 (RGB)", image.channels);
  if (image.data.size() != std::size_t(image.width) * image.height * image.channels)
    Throw("feature extraction: image data has {} values, expected {}x{}x{}", image.data.size(), image.width,
          image.height, image.channels);
  if (!mask.empty()) {
    if (mask.channels != 1 || mask.width != image.width || mask.height != image.height ||
        mask.data.size() != std::size_t(mask.width) * mask.height)
      Throw("feature extraction: mask is {}x{}x{}, expected {}x{}x1 (the image size, one channel)", mask.width,
            mask.height, mask.channels, image.width, image.height);
  }
  const cv::Mat view(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat grey;
  if (image.channels == 3)
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  else
    grey = view;
  cv::Mat cv_mask;
  if (!mask.empty()) cv_mask = cv::Mat(mask.height, mask.width, CV_8UC1, const_cast<std::uint8_t*>(mask.data.data()));

  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  feature2d_->detectAndCompute(grey, cv_mask.empty() ? cv::noArray() : cv::InputArray(cv_mask), keypoints, descriptors);
  if (params_.detector == "akaze" || params_.detector == "brisk")
    RetainStrongest(keypoints, descriptors, params_.max_features);
  Features features;
  features.detector = params_.detector;
  features.image_width = image.width;
  features.image_height = image.height;
  features.keypoints = FromCvKeypoints(keypoints, params_.detector == "surf");
  features.descriptors = descriptors;
  return features;
}

ImageU8 MaskExcluding(const ImageU8& excluded, int margin_px) {
  if (excluded.empty() || excluded.channels != 1 ||
      excluded.data.size() != std::size_t(excluded.width) * excluded.height)
    Throw("mask: the excluded region must be a non-empty 1-channel image (got {}x{}x{})", excluded.width,
          excluded.height, excluded.channels);
  if (margin_px < 0) Throw("mask: margin_px = {} must be >= 0", margin_px);
  const cv::Mat in(excluded.height, excluded.width, CV_8UC1, const_cast<std::uint8_t*>(excluded.data.data()));
  cv::Mat grown = in != 0;
  if (margin_px > 0)
    cv::dilate(grown, grown, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin_px + 1, 2 * margin_px + 1)));
  ImageU8 out(excluded.width, excluded.height, 1);
  for (int v = 0; v < grown.rows; ++v) {
    const std::uint8_t* row = grown.ptr<std::uint8_t>(v);
    for (int u = 0; u < grown.cols; ++u) out.at(u, v) = row[u] ? 0 : 255;
  }
  return out;
}

}  // namespace vsrrt
