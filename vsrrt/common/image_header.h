#pragma once
// The size an image file declares, read from its header (PNG IHDR, JPEG frame header) without decoding
// it, and the limits it is held to before a decoder allocates anything. No third-party types here.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vsrrt {

/// Image formats the project reads.
enum class ImageFormat { kPng, kJpeg };

/// "PNG" or "JPEG".
std::string to_string(ImageFormat format);

/// What an image file's header declares.
struct ImageHeader {
  ImageFormat format = ImageFormat::kPng;
  std::uint32_t width = 0;   ///< [px]
  std::uint32_t height = 0;  ///< [px]
  int channels = 0;          ///< Samples per pixel as stored (PNG palette: 1; JPEG: its components).
  int bit_depth = 0;         ///< Bits per sample.
};

/// Reads the header of a PNG or JPEG held in `bytes`; nullopt when the bytes start with neither
/// signature.
/// @throws vsrrt::Error naming `source` when the signature is there but the header is cut short or
/// malformed (no IHDR, no JPEG frame header before the first scan, a zero size).
std::optional<ImageHeader> ReadImageHeader(std::string_view bytes, const std::string& source);

/// Caps on a declared image size, checked before decoding.
struct ImageLimits {
  std::uint32_t max_side = 16384;              ///< Width and height at most this [px].
  std::uint64_t max_pixels = 1ull << 26;       ///< width x height at most this (67 Mpx).
  /// A file of N bytes may declare at most N x this many bytes of samples (width x height x channels x
  /// bit depth / 8): PNG's deflate packs at most 1032 bytes into one, and JPEG about as many at best (a
  /// flat 8x8 block in two bits), so a larger claim is a file that cannot hold its pixels (a decoder
  /// would still allocate them all, and libjpeg fills a cut-short scan with grey).
  std::uint64_t max_sample_bytes_per_file_byte = 1100;
};

/// Checks a header against the limits for a file of `file_bytes` bytes.
/// @throws vsrrt::Error naming `source`, the declared size and the limit it breaks.
void CheckImageLimits(const ImageHeader& header, std::uint64_t file_bytes, const ImageLimits& limits,
                      const std::string& source);

}  // namespace vsrrt
