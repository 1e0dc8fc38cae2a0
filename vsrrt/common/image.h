#pragma once
// Plain images (row-major, interleaved channels) and PNG I/O. No third-party types in this header.

#include <cstdint>
#include <string>
#include <vector>

#include "vsrrt/common/image_header.h"

namespace vsrrt {

/// A row-major image with interleaved channels; pixel (u, v) is column u, row v.
template <typename T>
struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<T> data;

  Image() = default;
  Image(int w, int h, int c, T fill = T{}) : width(w), height(h), channels(c), data(size_t(w) * h * c, fill) {}
  bool empty() const { return data.empty(); }
  T& at(int u, int v, int c = 0) { return data[(size_t(v) * width + u) * channels + c]; }
  const T& at(int u, int v, int c = 0) const { return data[(size_t(v) * width + u) * channels + c]; }
};

using ImageU8 = Image<std::uint8_t>;    ///< RGB (3 channels) or grey (1 channel).
using ImageU16 = Image<std::uint16_t>;  ///< e.g. metric depth in [mm].
using ImageF = Image<float>;            ///< e.g. metric depth in [m]; NaN where nothing was seen.

/// Writes an 8-bit grey/RGB/RGBA PNG; the file appears whole or not at all.
/// @throws vsrrt::Error when the image is empty or the file cannot be written.
void WritePng(const std::string& path, const ImageU8& image);

/// Writes a 16-bit single-channel PNG (e.g. depth in [mm]); atomic like the 8-bit version.
void WritePng(const std::string& path, const ImageU16& image);

/// Reads a PNG or JPEG as 8-bit RGB (channels = 3), or grey when `grey` is set. The size its header
/// declares is checked against `limits` (and against what the file can hold) before it is decoded.
/// @throws vsrrt::Error naming the file when it is missing, not a PNG or JPEG, over the limits or broken.
ImageU8 ReadImage(const std::string& path, bool grey = false, const ImageLimits& limits = {});

/// Reads a 16-bit single-channel PNG, its declared size checked as ReadImage's.
/// @throws vsrrt::Error naming the file.
ImageU16 ReadPng16(const std::string& path, const ImageLimits& limits = {});

/// Colour-maps a depth image [m] for people (near = warm, far = cool, NaN = black).
/// Range [min, max] in [m]; when min >= max the finite range of the image is used.
ImageU8 ColorizeDepth(const ImageF& depth_m, float min_m = 0, float max_m = 0);

/// Depth [m] to 16-bit [mm] (0 where not finite or out of range).
ImageU16 DepthToMillimetres(const ImageF& depth_m);

}  // namespace vsrrt
