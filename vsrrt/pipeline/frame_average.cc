#include "vsrrt/pipeline/frame_average.h"

#include <cmath>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// The kind and size of a frame's depth, for the messages.
std::string DepthShape(const PedestalFrame& f) {
  return f.depth.empty() ? fmt::format("a cloud of {} points", f.cloud_C.size())
                         : fmt::format("{} x {}", f.depth.width, f.depth.height);
}

}  // namespace

PedestalFrame AverageDepthFrames(std::vector<PedestalFrame> frames) {
  if (frames.empty()) Throw("averaging pedestal frames: no frame given");
  PedestalFrame& first = frames.front();
  for (std::size_t f = 1; f < frames.size(); ++f)
    if (DepthShape(frames[f]) != DepthShape(first))
      Throw("averaging pedestal frames: frame {} is {} where frame 0 is {}", f, DepthShape(frames[f]), DepthShape(first));
  if (frames.size() == 1) return std::move(first);
  const bool depth = !first.depth.empty();
  const std::size_t pixels = depth ? first.depth.data.size() : first.cloud_C.size();
  for (std::size_t p = 0; p < pixels; ++p) {
    Eigen::Vector3f sum = Eigen::Vector3f::Zero();  // a depth in x, a point in x, y, z
    int seen = 0;
    for (const PedestalFrame& f : frames) {
      const Eigen::Vector3f v = depth ? Eigen::Vector3f(f.depth.data[p], 0, 0) : f.cloud_C.points[p];
      if (v.allFinite()) sum += v, ++seen;
    }
    const Eigen::Vector3f mean = seen > 0 ? Eigen::Vector3f(sum / float(seen)) : Eigen::Vector3f::Constant(NAN);
    if (depth)
      first.depth.data[p] = mean.x();
    else
      first.cloud_C.points[p] = mean;
  }
  return std::move(first);
}

}  // namespace vsrrt
