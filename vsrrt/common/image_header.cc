#include "vsrrt/common/image_header.h"

#include <algorithm>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);

std::uint32_t BigEndian32(std::string_view b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) << 24 | std::uint32_t(std::uint8_t(b[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(b[at + 2])) << 8 | std::uint32_t(std::uint8_t(b[at + 3]));
}

std::uint32_t BigEndian16(std::string_view b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) << 8 | std::uint32_t(std::uint8_t(b[at + 1]));
}

// PNG: the signature, then the IHDR chunk (length 13): width, height, bit depth, colour type, ...
ImageHeader ReadPngHeader(std::string_view b, const std::string& source) {
  if (b.size() < 26 || b.substr(12, 4) != "IHDR")
    Throw("'{}': PNG file without an IHDR header (cut short or malformed)", source);
  ImageHeader h;
  h.format = ImageFormat::kPng;
  h.width = BigEndian32(b, 16);
  h.height = BigEndian32(b, 20);
  h.bit_depth = std::uint8_t(b[24]);
  switch (std::uint8_t(b[25])) {  // colour type
    case 0: h.channels = 1; break;  // grey
    case 2: h.channels = 3; break;  // RGB
    case 3: h.channels = 1; break;  // palette index
    case 4: h.channels = 2; break;  // grey + alpha
    case 6: h.channels = 4; break;  // RGBA
    default: Throw("'{}': PNG colour type {} is not one of 0, 2, 3, 4, 6", source, int(std::uint8_t(b[25])));
  }
  // Every chunk up to IEND must fit in the file: libpng allocates a chunk's declared length before it
  // reads it (a 65-byte file declaring a 1.9 GB zTXt chunk grew the process past 2 GB,
  // fuzz/findings/image/chunk_longer_than_file.png). A file that ends between chunks is left to libpng.
  for (std::size_t at = 8; at + 8 <= b.size();) {
    const std::uint64_t length = BigEndian32(b, at);
    const std::string_view type = b.substr(at + 4, 4);
    const bool letters = std::all_of(type.begin(), type.end(), [](char c) {
      return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z');
    });
    if (!letters) Throw("'{}': PNG chunk at byte {} has a type that is not 4 letters", source, at);
    if (length > 0x7FFFFFFFu || at + 12 + length > b.size())
      Throw("'{}': PNG chunk '{}' at byte {} declares {} bytes of data, more than the file's {} bytes hold", source,
            type, at, length, b.size());
    if (type == "IEND") break;
    at += 12 + std::size_t(length);
  }
  return h;
}

// JPEG frame markers SOF0-SOF15 except DHT (C4), JPG (C8) and DAC (CC).
bool IsFrameMarker(std::uint8_t code) {
  return code >= 0xC0 && code <= 0xCF && code != 0xC4 && code != 0xC8 && code != 0xCC;
}

// JPEG: SOI, then segments (FF code, 16-bit length) up to the frame header SOFn: precision, height,
// width, components.
ImageHeader ReadJpegHeader(std::string_view b, const std::string& source) {
  std::size_t at = 2;
  while (at + 1 < b.size()) {
    if (std::uint8_t(b[at]) != 0xFF) Throw("'{}': JPEG segment without a marker at byte {}", source, at);
    while (at + 1 < b.size() && std::uint8_t(b[at + 1]) == 0xFF) ++at;  // fill bytes
    if (at + 1 >= b.size()) break;
    const std::uint8_t code = std::uint8_t(b[at + 1]);
    if (code == 0x01 || (code >= 0xD0 && code <= 0xD7)) {  // markers without a length
      at += 2;
      continue;
    }
    if (code == 0xD9 || code == 0xDA) Throw("'{}': JPEG file without a frame header before its image data", source);
    if (at + 4 > b.size()) break;
    const std::uint32_t length = BigEndian16(b, at + 2);
    if (length < 2) Throw("'{}': JPEG segment of length {} at byte {}", source, length, at);
    if (IsFrameMarker(code)) {
      if (at + 10 > b.size()) break;
      ImageHeader h;
      h.format = ImageFormat::kJpeg;
      h.bit_depth = std::uint8_t(b[at + 4]);
      h.height = BigEndian16(b, at + 5);
      h.width = BigEndian16(b, at + 7);
      h.channels = std::uint8_t(b[at + 9]);
      return h;
    }
    at += 2 + length;
  }
  Throw("'{}': JPEG file cut short before its frame header", source);
}

}  // namespace

std::string to_string(ImageFormat format) { return format == ImageFormat::kPng ? "PNG" : "JPEG"; }

std::optional<ImageHeader> ReadImageHeader(std::string_view bytes, const std::string& source) {
  std::optional<ImageHeader> header;
  if (bytes.substr(0, kPngSignature.size()) == kPngSignature)
    header = ReadPngHeader(bytes, source);
  else if (bytes.size() >= 3 && bytes.substr(0, 3) == std::string_view("\xFF\xD8\xFF", 3))
    header = ReadJpegHeader(bytes, source);
  else
    return std::nullopt;
  if (header->width == 0 || header->height == 0)
    Throw("'{}': {} header declares a {} x {} image", source, to_string(header->format), header->width, header->height);
  return header;
}

void CheckImageLimits(const ImageHeader& h, std::uint64_t file_bytes, const ImageLimits& limits,
                      const std::string& source) {
  const std::string format = to_string(h.format);
  if (h.width > limits.max_side || h.height > limits.max_side)
    Throw("'{}': {} header declares {} x {} px, over the limit of {} px a side", source, format, h.width, h.height,
          limits.max_side);
  const std::uint64_t pixels = std::uint64_t(h.width) * h.height;  // < 2^64: both < 2^32
  if (pixels > limits.max_pixels)
    Throw("'{}': {} header declares {} x {} = {} px, over the limit of {} px", source, format, h.width, h.height,
          pixels, limits.max_pixels);
  std::uint64_t sample_bits = 0, holdable = 0;
  const bool too_large =
      __builtin_mul_overflow(pixels, std::uint64_t(h.channels) * std::uint64_t(h.bit_depth), &sample_bits);
  const std::uint64_t sample_bytes = sample_bits / 8 + (sample_bits % 8 != 0);
  if (too_large || (!__builtin_mul_overflow(file_bytes, limits.max_sample_bytes_per_file_byte, &holdable) &&
                    sample_bytes > holdable))
    Throw("'{}': {} header declares {} x {} px ({} bytes of samples), more than a file of {} bytes can hold", source,
          format, h.width, h.height, sample_bytes, file_bytes);
}

}  // namespace vsrrt
