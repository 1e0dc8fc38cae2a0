#pragma once
// Internal: discrete motion checks along a straight joint-space segment, for any state predicate.

#include <utility>
#include <vector>

namespace vsrrt::internal {

/// Checks the interior states k / n (k = 1..n-1) of a -> b in bisection order (a collision is found
/// early); `tmp` holds d doubles. Returns false at the first state `is_free` rejects.
template <typename IsFree>
bool InteriorFreeBisection(const double* a, const double* b, int d, int n, double* tmp, IsFree&& is_free) {
  if (n <= 1) return true;
  std::vector<std::pair<int, int>> queue;
  queue.reserve(n);
  queue.emplace_back(1, n - 1);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [lo, hi] = queue[head];
    const int mid = (lo + hi) / 2;
    const double t = static_cast<double>(mid) / n;
    for (int i = 0; i < d; ++i) tmp[i] = a[i] + t * (b[i] - a[i]);
    if (!is_free(tmp)) return false;
    if (lo < mid) queue.emplace_back(lo, mid - 1);
    if (mid < hi) queue.emplace_back(mid + 1, hi);
  }
  return true;
}

/// Walks the states k / n (k = 1..n) of a -> b in order; on the first rejected state returns false and
/// sets *last_valid to (k - 1) / n; else sets it to 1.
template <typename IsFree>
bool PrefixFree(const double* a, const double* b, int d, int n, double* tmp, double* last_valid, IsFree&& is_free) {
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    for (int i = 0; i < d; ++i) tmp[i] = a[i] + t * (b[i] - a[i]);
    if (!is_free(tmp)) {
      if (last_valid) *last_valid = static_cast<double>(k - 1) / n;
      return false;
    }
  }
  if (last_valid) *last_valid = 1.0;
  return true;
}

}  // namespace vsrrt::internal
