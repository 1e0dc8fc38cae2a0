#pragma once
// Internal: the box fitting's passes over a cluster's points as SIMD kernels (Google Highway with
// run-time dispatch, a scalar target included): the points' coordinates along up to three directions
// (gathered by index), and the extents of 2-D points along an axis and its normal.

#include <cstddef>
#include <cstdint>

namespace vsrrt::internal {

/// For k in [0, n) and each direction d < num_dirs (1 to 3):
/// out[d][k] = (dirs[d][0] p.x + dirs[d][1] p.y) + dirs[d][2] p.z - offsets[d], p = points[3 indices[k] ..].
/// The same float operations, in that order, on every target (no fused multiply-add).
void ProjectPoints(const float* points, const std::int32_t* indices, std::size_t n, int num_dirs,
                   const float (*dirs)[3], const float* offsets, float* const* out);

struct Extents2 {
  float umin, umax;  ///< Of a = u0 x + u1 y.
  float wmin, wmax;  ///< Of b = u0 y - u1 x (along the normal (-u1, u0)).
};

/// Extents of (x[k], y[k]), k in [0, n), n >= 1, along (u0, u1) and its normal. Finite input. With `a` and `b`
/// given, the coordinates a, b of every point are written there too.
Extents2 ExtentsAlong(const float* x, const float* y, std::size_t n, float u0, float u1, float* a = nullptr,
                      float* b = nullptr);

/// The smallest and largest of v[0, n), n >= 1. Finite input.
void MinMaxOf(const float* v, std::size_t n, float* min, float* max);

/// The SIMD target these run on (e.g. "AVX3", "AVX2", "EMU128").
const char* PlaneProjectionTargetName();

}  // namespace vsrrt::internal
