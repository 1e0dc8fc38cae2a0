#pragma once
// Internal: the nearest-neighbour scan of FastRRTConnect's trees in SIMD lanes (Google Highway, run-time
// dispatch as the batch kernel). States are stored in float blocks of kNearestBlock, joint by joint.

#include <vector>

namespace vsrrt::internal {

/// States per block: a block holds [dim][kNearestBlock] floats (16: one AVX-512 vector per joint).
constexpr int kNearestBlock = 16;

/// States in float blocks for the scan; the unused slots of the last block hold a far value no query
/// ever comes nearer to.
class NearestBlocks {
 public:
  explicit NearestBlocks(int dim) : dim_(dim) {}
  void Add(const double* q);
  int size() const { return size_; }
  /// Index of the state nearest to q (squared L2 distance in float, each lane summing the joints in
  /// order with IEEE mul and add: the same on every SIMD target); ties: the lowest index. size() > 0.
  int Nearest(const double* q) const;

 private:
  int dim_;
  int size_ = 0;
  std::vector<float> blocks_;
  mutable std::vector<float> query_;
};

}  // namespace vsrrt::internal
