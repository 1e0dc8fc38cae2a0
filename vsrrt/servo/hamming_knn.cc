#include "vsrrt/servo/hamming_knn.h"

#include <cstdint>
#include <cstring>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// Rows copied into zero-padded 64-bit words so the inner loop is popcounts only.
std::vector<std::uint64_t> Pack(const cv::Mat& m, int words) {
  std::vector<std::uint64_t> packed(std::size_t(m.rows) * words, 0);
  for (int r = 0; r < m.rows; ++r) std::memcpy(&packed[std::size_t(r) * words], m.ptr<std::uint8_t>(r), m.cols);
  return packed;
}

// The search itself, compiled twice: with the CPU's popcount instruction, and portable.
template <bool kUnused>
inline void Search(const std::uint64_t* q, const std::uint64_t* t, int rows_q, int rows_t, int words,
                   std::vector<std::vector<cv::DMatch>>& result) {
  for (int i = 0; i < rows_q; ++i) {
    const std::uint64_t* qi = &q[std::size_t(i) * words];
    int best = std::numeric_limits<int>::max(), second = best, best_j = -1, second_j = -1;
    for (int j = 0; j < rows_t; ++j) {
      const std::uint64_t* tj = &t[std::size_t(j) * words];
      int d = 0;
      for (int w = 0; w < words; ++w) d += __builtin_popcountll(qi[w] ^ tj[w]);
      if (d < best) {
        second = best, second_j = best_j;
        best = d, best_j = j;
      } else if (d < second) {
        second = d, second_j = j;
      }
    }
    if (best_j >= 0) result[i].emplace_back(i, best_j, float(best));
    if (second_j >= 0) result[i].emplace_back(i, second_j, float(second));
  }
}

#if defined(__x86_64__)
__attribute__((target("popcnt"))) void SearchPopcnt(const std::uint64_t* q, const std::uint64_t* t, int rows_q,
                                                    int rows_t, int words,
                                                    std::vector<std::vector<cv::DMatch>>& result) {
  Search<true>(q, t, rows_q, rows_t, words, result);
}
#endif

}  // namespace

std::vector<std::vector<cv::DMatch>> HammingKnn2(const cv::Mat& query, const cv::Mat& train) {
  if (query.type() != CV_8U || train.type() != CV_8U || query.cols != train.cols)
    Throw("HammingKnn2: descriptors must both be CV_8U of equal width (got types {} and {}, widths {} and {})",
          query.type(), train.type(), query.cols, train.cols);
  const int words = (query.cols + 7) / 8;
  const std::vector<std::uint64_t> q = Pack(query, words), t = Pack(train, words);
  std::vector<std::vector<cv::DMatch>> result(query.rows);
#if defined(__x86_64__)
  if (__builtin_cpu_supports("popcnt")) {
    SearchPopcnt(q.data(), t.data(), query.rows, train.rows, words, result);
    return result;
  }
#endif
  Search<false>(q.data(), t.data(), query.rows, train.rows, words, result);
  return result;
}

}  // namespace vsrrt
