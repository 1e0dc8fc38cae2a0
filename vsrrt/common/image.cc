#include "vsrrt/common/image.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

// Encodes in memory, then writes through the atomic file helper.
void WriteMat(const std::string& path, const cv::Mat& mat) {
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", mat, buffer)) Throw("cannot encode PNG for '{}'", path);
  WriteFileAtomic(path, std::string(buffer.begin(), buffer.end()));
}

// The file's bytes decoded by OpenCV once its header has been checked against the limits (the decoders
// allocate what the header declares before they read the pixels); `png_only` refuses JPEG.
cv::Mat DecodeImageFile(const std::string& path, int flags, bool png_only, const ImageLimits& limits) {
  if (!std::filesystem::exists(path)) Throw("image file '{}' does not exist", path);
  const std::string bytes = ReadTextFile(path);
  if (bytes.size() > std::size_t(std::numeric_limits<int>::max())) Throw("image file '{}' is over 2 GB", path);
  const std::optional<ImageHeader> header = ReadImageHeader(bytes, path);
  if (!header || (png_only && header->format != ImageFormat::kPng))
    Throw("'{}' is not a {} image", path, png_only ? "PNG" : "PNG or JPEG");
  CheckImageLimits(*header, bytes.size(), limits, path);
  cv::Mat mat;
  try {
    mat = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())), flags);
  } catch (const cv::Exception& e) {
    Throw("'{}' is not a readable {} image: {}", path, to_string(header->format), e.what());
  }
  if (mat.empty()) Throw("'{}' is not a readable {} image", path, to_string(header->format));
  return mat;
}

}  // namespace

void WritePng(const std::string& path, const ImageU8& image) {
  if (image.empty() || image.channels < 1 || image.channels > 4 || image.channels == 2)
    Throw("cannot write '{}': image is empty or has {} channels", path, image.channels);
  cv::Mat mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat out;
  if (image.channels == 3)
    cv::cvtColor(mat, out, cv::COLOR_RGB2BGR);
  else if (image.channels == 4)
    cv::cvtColor(mat, out, cv::COLOR_RGBA2BGRA);
  else
    out = mat;
  WriteMat(path, out);
}

void WritePng(const std::string& path, const ImageU16& image) {
  if (image.empty() || image.channels != 1) Throw("cannot write '{}': 16-bit image must be non-empty, 1 channel", path);
  cv::Mat mat(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.data.data()));
  WriteMat(path, mat);
}


ImageU8 ReadImage(const std::string& path, bool grey, const ImageLimits& limits) {
  cv::Mat mat = DecodeImageFile(path, grey ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR, false, limits);
  if (!grey) cv::cvtColor(mat, mat, cv::COLOR_BGR2RGB);
  ImageU8 image(mat.cols, mat.rows, grey ? 1 : 3);
  for (int v = 0; v < mat.rows; ++v)
    std::copy(mat.ptr<std::uint8_t>(v), mat.ptr<std::uint8_t>(v) + mat.cols * image.channels,
              image.data.begin() + size_t(v) * mat.cols * image.channels);
  return image;
}

ImageU16 ReadPng16(const std::string& path, const ImageLimits& limits) {
  const cv::Mat mat = DecodeImageFile(path, cv::IMREAD_ANYDEPTH, true, limits);
  if (mat.type() != CV_16UC1) Throw("'{}' is not a 16-bit single-channel PNG", path);
  ImageU16 image(mat.cols, mat.rows, 1);
  for (int v = 0; v < mat.rows; ++v)
    std::copy(mat.ptr<std::uint16_t>(v), mat.ptr<std::uint16_t>(v) + mat.cols,
              image.data.begin() + size_t(v) * mat.cols);
  return image;
}

ImageU8 ColorizeDepth(const ImageF& depth_m, float min_m, float max_m) {
  if (!(min_m < max_m)) {
    min_m = INFINITY;
    max_m = -INFINITY;
    for (float d : depth_m.data)
      if (std::isfinite(d) && d > 0) min_m = std::min(min_m, d), max_m = std::max(max_m, d);
    if (!(min_m < max_m)) max_m = min_m + 1;
  }
  cv::Mat grey(depth_m.height, depth_m.width, CV_8UC1);
  cv::Mat invalid(depth_m.height, depth_m.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < depth_m.height; ++v)
    for (int u = 0; u < depth_m.width; ++u) {
      const float d = depth_m.at(u, v);
      if (!std::isfinite(d) || d <= 0) {
        grey.at<uchar>(v, u) = 0;
        invalid.at<uchar>(v, u) = 1;
        continue;
      }
      const float t = std::clamp((d - min_m) / (max_m - min_m), 0.f, 1.f);
      grey.at<uchar>(v, u) = static_cast<uchar>(255.f * (1.f - t));
    }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), invalid);
  cv::cvtColor(colour, colour, cv::COLOR_BGR2RGB);
  ImageU8 out(depth_m.width, depth_m.height, 3);
  std::copy(colour.data, colour.data + out.data.size(), out.data.begin());
  return out;
}

ImageU16 DepthToMillimetres(const ImageF& depth_m) {
  ImageU16 out(depth_m.width, depth_m.height, 1);
  for (size_t i = 0; i < depth_m.data.size(); ++i) {
    const float d = depth_m.data[i] * 1000.f;
    out.data[i] = (std::isfinite(d) && d > 0 && d < 65535.f) ? static_cast<std::uint16_t>(std::lround(d)) : 0;
  }
  return out;
}

}  // namespace vsrrt
