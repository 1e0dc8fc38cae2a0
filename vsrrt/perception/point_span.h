#pragma once
// Read-only points for the perception stage's steps: a PointCloud's vector, or a caller's buffer of packed
// x, y, z floats read in place (a numpy array from Python), so that segmenting a borrowed cloud copies nothing.
// C++17 (no std::span): the ROS layer, built as C++17, includes the perception headers.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace vsrrt {

/// Points [m], read in place (not owned: the vector or buffer must outlive the span); a
/// std::vector<Eigen::Vector3f> converts to it.
class PointSpan {
 public:
  PointSpan() = default;
  PointSpan(const Eigen::Vector3f* data, std::size_t size) : data_(data), size_(size) {}
  PointSpan(const std::vector<Eigen::Vector3f>& points)  // NOLINT(google-explicit-constructor): read in place
      : data_(points.data()), size_(points.size()) {}

  const Eigen::Vector3f& operator[](std::size_t i) const { return data_[i]; }
  const Eigen::Vector3f* data() const { return data_; }
  const Eigen::Vector3f* begin() const { return data_; }
  const Eigen::Vector3f* end() const { return data_ + size_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  const Eigen::Vector3f* data_ = nullptr;
  std::size_t size_ = 0;
};

// Eigen::Vector3f is three packed floats with a float's alignment (not a vectorized type), so a buffer of
// 3 n floats is n points.
static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float) && alignof(Eigen::Vector3f) == alignof(float));

/// The n points of a packed buffer x0, y0, z0, x1, ... (3 n floats, float-aligned), without a copy.
inline PointSpan PointsOfFloats(const float* xyz, std::size_t n) {
  return {reinterpret_cast<const Eigen::Vector3f*>(xyz), n};
}

}  // namespace vsrrt
