#pragma once
// Feature extraction restricted to a mask of the image: the wrist camera sees the robot's own gripper
// at fixed pixels, and keypoints there would match themselves in every image.

#include <opencv2/features2d.hpp>

#include "vsrrt/common/image.h"
#include "vsrrt/servo/features.h"

namespace vsrrt {

/// Detects and describes features where a mask allows them, reusing one detector across images.
class MaskedFeatureExtractor {
 public:
  /// @throws vsrrt::Error on invalid parameters (e.g. an unknown detector name, listing the valid ones).
  explicit MaskedFeatureExtractor(const FeatureParams& params);

  /// Features of a grey (1 channel) or RGB (3 channel) image, detected only where `mask` is non-zero.
  /// An empty mask allows the whole image (same result as FeatureExtractor).
  /// @throws vsrrt::Error on an empty image, another channel count, inconsistent data size, or a mask
  /// that is not 1 channel of the image size.
  Features Extract(const ImageU8& image, const ImageU8& mask = {}) const;

  const FeatureParams& params() const { return params_; }  ///< The parameters in use (detector lower case).

 private:
  FeatureParams params_;
  cv::Ptr<cv::Feature2D> feature2d_;
};

/// A mask of the size of `excluded` (1 channel, 255 = allowed, 0 = excluded) that excludes the non-zero
/// pixels of `excluded` (1 channel) grown by `margin_px` [px] (a square dilation), so that descriptors
/// near the excluded region do not see it either. @throws vsrrt::Error on an empty or multi-channel
/// `excluded` or a negative margin.
ImageU8 MaskExcluding(const ImageU8& excluded, int margin_px);

}  // namespace vsrrt
