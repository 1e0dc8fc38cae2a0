#pragma once
// Reading and writing PCD files (PCL's format) into the plain PointCloud. PCL stays in pcd_io.cc.

#include <cstdint>
#include <string>

#include "vsrrt/perception/point_cloud.h"

namespace vsrrt {

/// On-disk encodings of the PCD body.
enum class PcdFormat { kAscii, kBinary, kBinaryCompressed };

/// Caps on what a PCD header may declare, checked before anything is allocated.
struct PcdLimits {
  std::uint64_t max_points = 50'000'000;        ///< POINTS (= WIDTH x HEIGHT); a Kinect frame has 307,200.
  std::uint64_t max_body_bytes = 1ull << 30;    ///< POINTS x bytes per point (what PCL allocates) [bytes].
};

/// Reads a PCD file (ascii, binary or binary_compressed; organized or not; fields x y z required,
/// rgb/rgba and label optional, any numeric type). The header and the body size are checked before
/// PCL reads it, so a truncated or malformed file is an error, not a crash, and a header that declares
/// more points than the file can hold (or than `limits` allow) is an error before any buffer is
/// allocated. Points stay in the file's frame; VIEWPOINT's translation becomes sensor_origin (its
/// rotation is ignored). A file with POINTS 0 (and WIDTH x HEIGHT 0) gives an empty cloud (not an error).
/// @throws vsrrt::Error naming the file and what is wrong (missing, unreadable, bad header field,
/// no x/y/z, a size over the limits or more than the body holds, truncated body, PCL read failure).
PointCloud LoadPcd(const std::string& path, const PcdLimits& limits = {});

/// Writes a cloud as PCD (x y z, plus rgb and label when present); the file appears whole or not at all.
/// @throws vsrrt::Error naming the path when it cannot be written.
void SavePcd(const std::string& path, const PointCloud& cloud, PcdFormat format = PcdFormat::kBinaryCompressed);

}  // namespace vsrrt
