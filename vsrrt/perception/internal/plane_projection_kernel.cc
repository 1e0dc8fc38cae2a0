// The box fitting's kernels, compiled once per SIMD target (Google Highway's foreach_target) and dispatched
// at run time. Each lane runs the scalar tail's operations (this file is compiled with -ffp-contract=off);
// minima and maxima do not depend on the order they are taken in.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vsrrt/perception/internal/plane_projection_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <limits>

#include "vsrrt/perception/internal/plane_projection_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace vsrrt::internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void ProjectPointsImpl(const float* points, const std::int32_t* indices, std::size_t n, int num_dirs,
                       const float (*dirs)[3], const float* offsets, float* const* out) {
  using D = hn::ScalableTag<float>;
  const D d;
  const hn::RebindToSigned<D> di;
  const std::size_t N = hn::Lanes(d);
  const auto three = hn::Set(di, 3);
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    const auto base = hn::Mul(hn::LoadU(di, indices + k), three);
    const auto x = hn::GatherIndex(d, points, base);
    const auto y = hn::GatherIndex(d, points + 1, base);
    const auto z = hn::GatherIndex(d, points + 2, base);
    for (int j = 0; j < num_dirs; ++j) {
      const auto v = hn::Add(hn::Add(hn::Mul(hn::Set(d, dirs[j][0]), x), hn::Mul(hn::Set(d, dirs[j][1]), y)),
                             hn::Mul(hn::Set(d, dirs[j][2]), z));
      hn::StoreU(hn::Sub(v, hn::Set(d, offsets[j])), d, out[j] + k);
    }
  }
  for (; k < n; ++k) {
    const float* p = points + 3 * std::size_t(indices[k]);
    for (int j = 0; j < num_dirs; ++j)
      out[j][k] = (dirs[j][0] * p[0] + dirs[j][1] * p[1]) + dirs[j][2] * p[2] - offsets[j];
  }
}

Extents2 ExtentsAlongImpl(const float* x, const float* y, std::size_t n, float u0, float u1, float* a_out,
                          float* b_out) {
  using D = hn::ScalableTag<float>;
  const D d;
  const std::size_t N = hn::Lanes(d);
  const auto vu0 = hn::Set(d, u0), vu1 = hn::Set(d, u1);
  const float inf = std::numeric_limits<float>::infinity();
  auto amin = hn::Set(d, inf), amax = hn::Set(d, -inf), bmin = amin, bmax = amax;
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    const auto vx = hn::LoadU(d, x + k), vy = hn::LoadU(d, y + k);
    const auto a = hn::Add(hn::Mul(vu0, vx), hn::Mul(vu1, vy));
    const auto b = hn::Sub(hn::Mul(vu0, vy), hn::Mul(vu1, vx));
    amin = hn::Min(amin, a);
    amax = hn::Max(amax, a);
    bmin = hn::Min(bmin, b);
    bmax = hn::Max(bmax, b);
    if (a_out) {
      hn::StoreU(a, d, a_out + k);
      hn::StoreU(b, d, b_out + k);
    }
  }
  Extents2 e{hn::GetLane(hn::MinOfLanes(d, amin)), hn::GetLane(hn::MaxOfLanes(d, amax)),
             hn::GetLane(hn::MinOfLanes(d, bmin)), hn::GetLane(hn::MaxOfLanes(d, bmax))};
  for (; k < n; ++k) {
    const float a = u0 * x[k] + u1 * y[k], b = u0 * y[k] - u1 * x[k];
    e.umin = std::min(e.umin, a);
    e.umax = std::max(e.umax, a);
    e.wmin = std::min(e.wmin, b);
    e.wmax = std::max(e.wmax, b);
    if (a_out) {
      a_out[k] = a;
      b_out[k] = b;
    }
  }
  return e;
}

void MinMaxOfImpl(const float* v, std::size_t n, float* min, float* max) {
  using D = hn::ScalableTag<float>;
  const D d;
  const std::size_t N = hn::Lanes(d);
  const float inf = std::numeric_limits<float>::infinity();
  auto lo = hn::Set(d, inf), hi = hn::Set(d, -inf);
  std::size_t k = 0;
  for (; k + N <= n; k += N) {
    const auto x = hn::LoadU(d, v + k);
    lo = hn::Min(lo, x);
    hi = hn::Max(hi, x);
  }
  *min = hn::GetLane(hn::MinOfLanes(d, lo));
  *max = hn::GetLane(hn::MaxOfLanes(d, hi));
  for (; k < n; ++k) {
    *min = std::min(*min, v[k]);
    *max = std::max(*max, v[k]);
  }
}

const char* PlaneProjectionTargetNameImpl() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vsrrt::internal
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsrrt::internal {

HWY_EXPORT(ProjectPointsImpl);
HWY_EXPORT(ExtentsAlongImpl);
HWY_EXPORT(MinMaxOfImpl);
HWY_EXPORT(PlaneProjectionTargetNameImpl);

void ProjectPoints(const float* points, const std::int32_t* indices, std::size_t n, int num_dirs,
                   const float (*dirs)[3], const float* offsets, float* const* out) {
  HWY_DYNAMIC_DISPATCH(ProjectPointsImpl)(points, indices, n, num_dirs, dirs, offsets, out);
}
Extents2 ExtentsAlong(const float* x, const float* y, std::size_t n, float u0, float u1, float* a, float* b) {
  return HWY_DYNAMIC_DISPATCH(ExtentsAlongImpl)(x, y, n, u0, u1, a, b);
}
void MinMaxOf(const float* v, std::size_t n, float* min, float* max) {
  HWY_DYNAMIC_DISPATCH(MinMaxOfImpl)(v, n, min, max);
}
const char* PlaneProjectionTargetName() { return HWY_DYNAMIC_DISPATCH(PlaneProjectionTargetNameImpl)(); }

}  // namespace vsrrt::internal
#endif
