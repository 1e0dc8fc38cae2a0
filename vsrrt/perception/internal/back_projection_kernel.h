#pragma once
// Internal: the depth image's back-projection and crop in one pass, a SIMD kernel (Google Highway with
// run-time dispatch, a scalar target included) used by Segmenter::SegmentDepth.

#include <cstddef>
#include <cstdint>

namespace vsrrt::internal {

/// What the pass reads. Rotation row-major, all float.
struct BackProjection {
  const float* depth = nullptr;  ///< [m] per pixel; valid in (0, inf), anything else (0, NaN, inf) is no return.
  const float* rays = nullptr;   ///< Per pixel the normalized ray (x, y) at z = 1, interleaved.
  float R_WC[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float p_WC[3] = {0, 0, 0};
  float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  ///< The crop box (world); +-inf for no crop.
  std::uint8_t invalid_label = 0, cropped_label = 0;
};

struct BackProjectionCounts {
  int finite = 0;      ///< Pixels whose point is finite.
  int candidates = 0;  ///< Of those, inside the crop box (their indices written).
};

/// Pixels [begin, end): points[3i .. 3i+2] = R_WC (x z, y z, z) + p_WC where the depth is valid, NaN elsewhere;
/// labels[i] = cropped_label for a finite point outside the box, invalid_label otherwise; the indices of the
/// finite points inside the box, in increasing order, to candidates[0 ..) (room for end - begin). Every target
/// runs the same float operations in the same order (no fused multiply-add): the same bits on each.
BackProjectionCounts BackProjectPixels(const BackProjection& in, std::size_t begin, std::size_t end, float* points,
                                       std::uint8_t* labels, std::int32_t* candidates);

/// The SIMD target BackProjectPixels runs on (e.g. "AVX3", "AVX2", "EMU128").
const char* BackProjectionTargetName();

}  // namespace vsrrt::internal
