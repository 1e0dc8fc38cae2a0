// The nearest-neighbour scan, compiled once per SIMD target (Google Highway's foreach_target) and
// dispatched at run time. Each lane computes its states' distances with the same float operations on every
// target (no fused multiply-add: -ffp-contract=off), so the index found does not depend on the width.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vsrrt/planning/internal/nearest_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <limits>

#include "vsrrt/planning/internal/nearest_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace vsrrt::internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

int NearestImpl(const float* blocks, int num_blocks, int dim, const float* q) {
  const hn::ScalableTag<float> d;
  using V = hn::Vec<decltype(d)>;
  const int n = static_cast<int>(hn::Lanes(d));
  // Lane j of the sub-vector v of a block holds the state block * kNearestBlock + v * n + j; its index is
  // kept as a float (exact below 2^24 states).
  V best = hn::Set(d, std::numeric_limits<float>::infinity());
  V best_index = hn::Zero(d);
  const V step = hn::Set(d, static_cast<float>(n));
  V index = hn::Iota(d, 0.0f);
  for (int b = 0; b < num_blocks; ++b) {
    const float* block = blocks + static_cast<std::size_t>(b) * dim * kNearestBlock;
    for (int v = 0; v < kNearestBlock; v += n) {
      V d2 = hn::Zero(d);
      for (int k = 0; k < dim; ++k) {
        const V e = hn::Sub(hn::LoadU(d, block + k * kNearestBlock + v), hn::Set(d, q[k]));
        d2 = hn::Add(d2, hn::Mul(e, e));
      }
      const auto nearer = hn::Lt(d2, best);  // strict: a lane keeps its earliest state among equals
      best = hn::IfThenElse(nearer, d2, best);
      best_index = hn::IfThenElse(nearer, index, best_index);
      index = hn::Add(index, step);
    }
  }
  // The lanes' nearest, ties to the lowest index, in the vector (a scalar loop over the lanes mispredicted).
  const auto nearest = hn::Eq(best, hn::MinOfLanes(d, best));
  const V candidates = hn::IfThenElse(nearest, best_index, hn::Set(d, std::numeric_limits<float>::infinity()));
  return static_cast<int>(hn::GetLane(hn::MinOfLanes(d, candidates)));
}

}  // namespace HWY_NAMESPACE
}  // namespace vsrrt::internal
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsrrt::internal {

HWY_EXPORT(NearestImpl);

void NearestBlocks::Add(const double* q) {
  const int slot = size_ % kNearestBlock;
  if (slot == 0) blocks_.resize(blocks_.size() + static_cast<std::size_t>(dim_) * kNearestBlock, 1e30f);
  float* block = blocks_.data() + blocks_.size() - static_cast<std::size_t>(dim_) * kNearestBlock;
  for (int k = 0; k < dim_; ++k) block[k * kNearestBlock + slot] = static_cast<float>(q[k]);
  ++size_;
}

int NearestBlocks::Nearest(const double* q) const {
  query_.resize(dim_);
  for (int k = 0; k < dim_; ++k) query_[k] = static_cast<float>(q[k]);
  const int num_blocks = (size_ + kNearestBlock - 1) / kNearestBlock;
  return HWY_DYNAMIC_DISPATCH(NearestImpl)(blocks_.data(), num_blocks, dim_, query_.data());
}

}  // namespace vsrrt::internal
#endif
