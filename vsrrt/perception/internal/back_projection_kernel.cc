// The back-projection and crop kernel, compiled once per SIMD target (Google Highway's foreach_target) and
// dispatched at run time. Each lane runs the scalar tail's operations (mul, add, compares; this file is
// compiled with -ffp-contract=off), so the points do not depend on the vector width.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vsrrt/perception/internal/back_projection_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cmath>
#include <limits>

#include "vsrrt/perception/internal/back_projection_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace vsrrt::internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// One pixel, the reference every lane reproduces.
HWY_INLINE void OnePixel(const BackProjection& in, std::size_t i, float* points, std::uint8_t* labels,
                         std::int32_t* candidates, BackProjectionCounts* counts) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float z = in.depth[i];
  float* p = points + 3 * i;
  labels[i] = in.invalid_label;
  if (!(z > 0 && z < kInf)) {
    p[0] = p[1] = p[2] = std::numeric_limits<float>::quiet_NaN();
    return;
  }
  const float x = in.rays[2 * i] * z, y = in.rays[2 * i + 1] * z;
  const float* R = in.R_WC;
  for (int r = 0; r < 3; ++r) p[r] = R[3 * r] * x + R[3 * r + 1] * y + R[3 * r + 2] * z + in.p_WC[r];
  if (!(std::abs(p[0]) < kInf && std::abs(p[1]) < kInf && std::abs(p[2]) < kInf)) return;  // a huge depth
  ++counts->finite;
  const bool inside = p[0] >= in.lo[0] && p[0] <= in.hi[0] && p[1] >= in.lo[1] && p[1] <= in.hi[1] &&
                      p[2] >= in.lo[2] && p[2] <= in.hi[2];
  if (inside)
    candidates[counts->candidates++] = std::int32_t(i);
  else
    labels[i] = in.cropped_label;
}

BackProjectionCounts BackProjectPixelsImpl(const BackProjection& in, std::size_t begin, std::size_t end,
                                           float* points, std::uint8_t* labels, std::int32_t* candidates) {
  using D = hn::ScalableTag<float>;
  const D d;
  const hn::RebindToSigned<D> di;
  const hn::Rebind<std::uint8_t, D> d8;
  const std::size_t N = hn::Lanes(d);
  const auto zero = hn::Zero(d), inf = hn::Set(d, std::numeric_limits<float>::infinity());
  const auto nan = hn::Set(d, std::numeric_limits<float>::quiet_NaN());
  hn::Vec<D> R[9], t[3], lo[3], hi[3];
  for (int k = 0; k < 9; ++k) R[k] = hn::Set(d, in.R_WC[k]);
  for (int k = 0; k < 3; ++k) {
    t[k] = hn::Set(d, in.p_WC[k]);
    lo[k] = hn::Set(d, in.lo[k]);
    hi[k] = hn::Set(d, in.hi[k]);
  }
  const auto invalid = hn::Set(di, in.invalid_label), cropped = hn::Set(di, in.cropped_label);
  BackProjectionCounts counts;
  std::size_t i = begin;
  for (; i + N <= end; i += N) {
    const auto z = hn::LoadU(d, in.depth + i);
    hn::Vec<D> rx, ry;
    hn::LoadInterleaved2(d, in.rays + 2 * i, rx, ry);
    const auto valid = hn::And(hn::Gt(z, zero), hn::Lt(z, inf));
    const auto x = hn::Mul(rx, z), y = hn::Mul(ry, z);
    hn::Vec<D> p[3];
    for (int r = 0; r < 3; ++r) {
      const auto row = hn::Add(hn::Add(hn::Mul(R[3 * r], x), hn::Mul(R[3 * r + 1], y)), hn::Mul(R[3 * r + 2], z));
      p[r] = hn::IfThenElse(valid, hn::Add(row, t[r]), nan);
    }
    hn::StoreInterleaved3(p[0], p[1], p[2], d, points + 3 * i);
    // NaN fails every comparison: finite and inside need no separate validity test.
    auto finite = hn::Lt(hn::Abs(p[0]), inf);
    for (int r = 1; r < 3; ++r) finite = hn::And(finite, hn::Lt(hn::Abs(p[r]), inf));
    auto inside = finite;
    for (int r = 0; r < 3; ++r) inside = hn::And(inside, hn::And(hn::Ge(p[r], lo[r]), hn::Le(p[r], hi[r])));
    const auto outside = hn::AndNot(inside, finite);
    hn::StoreU(hn::DemoteTo(d8, hn::IfThenElse(hn::RebindMask(di, outside), cropped, invalid)), d8, labels + i);
    counts.finite += int(hn::CountTrue(d, finite));
    const auto index = hn::Add(hn::Iota(di, 0), hn::Set(di, std::int32_t(i)));
    counts.candidates +=
        int(hn::CompressBlendedStore(index, hn::RebindMask(di, inside), di, candidates + counts.candidates));
  }
  for (; i < end; ++i) OnePixel(in, i, points, labels, candidates, &counts);
  return counts;
}

const char* BackProjectionTargetNameImpl() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vsrrt::internal
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsrrt::internal {

HWY_EXPORT(BackProjectPixelsImpl);
HWY_EXPORT(BackProjectionTargetNameImpl);

BackProjectionCounts BackProjectPixels(const BackProjection& in, std::size_t begin, std::size_t end, float* points,
                                       std::uint8_t* labels, std::int32_t* candidates) {
  return HWY_DYNAMIC_DISPATCH(BackProjectPixelsImpl)(in, begin, end, points, labels, candidates);
}
const char* BackProjectionTargetName() { return HWY_DYNAMIC_DISPATCH(BackProjectionTargetNameImpl)(); }

}  // namespace vsrrt::internal
#endif
