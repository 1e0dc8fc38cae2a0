#pragma once
// The reference of the visual servo: the wrist image taken at the goal in a calibration phase, the
// intrinsics of the camera that took it, its features, and optionally where features may be (a mask
// hiding the robot's own gripper) and the depth at the goal. Saved to and loaded from a folder.

#include <string>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/image.h"
#include "vsrrt/servo/features.h"

namespace vsrrt {

/// What the servo drives the live image towards.
struct ServoReference {
  ImageU8 image;                ///< The goal image, RGB (3 channels) or grey (1), intrinsics.width x height [px].
  CameraIntrinsics intrinsics;  ///< Of the camera that took it (the live images must fit them too).
  ImageU8 mask;                 ///< 1 channel, non-zero where features may be; empty = the whole image.
  ImageF depth;                 ///< Depth along the optical axis [m] at the goal (NaN = unknown); empty = none.
  FeatureParams feature_params; ///< How `features` were extracted.
  Features features;            ///< Keypoints [px] and descriptors of `image` within `mask`.
};

/// Checks that intrinsics can be used: positive size, finite positive focal lengths, a principal point
/// inside the image, finite distortion. @throws vsrrt::Error "`what`: ..." naming the value.
void CheckIntrinsics(const CameraIntrinsics& intrinsics, const std::string& what);

/// Checks that an image is non-empty, 1 or 3 channels, of the intrinsics' size and with consistent data.
/// @throws vsrrt::Error "`what`: ..." naming the sizes.
void CheckImageFits(const ImageU8& image, const CameraIntrinsics& intrinsics, const std::string& what);

/// Builds a reference and extracts its features within `mask`.
/// @throws vsrrt::Error when the intrinsics are invalid, the image does not fit them, the mask is not 1
/// channel of the image size, the depth image (when given) has another size, or the parameters are invalid.
ServoReference MakeServoReference(ImageU8 image, const CameraIntrinsics& intrinsics, const FeatureParams& params,
                                  ImageU8 mask = {}, ImageF depth = {});

/// Writes reference.png, reference.json (intrinsics, feature parameters, counts), features.yml
/// (keypoints, descriptors; OpenCV FileStorage), and mask.png / depth_mm.png (16-bit [mm], 0 = unknown)
/// when present into `dir` (created if missing); each file appears whole or not at all.
/// @throws vsrrt::Error naming the file that cannot be written.
void SaveServoReference(const ServoReference& reference, const std::string& dir);

/// Reads a folder written by SaveServoReference and checks it (as MakeServoReference does).
/// @throws vsrrt::Error naming the folder and the missing or inconsistent file or field.
ServoReference LoadServoReference(const std::string& dir);

}  // namespace vsrrt
