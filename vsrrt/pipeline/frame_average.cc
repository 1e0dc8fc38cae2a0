#include "vsrrt/pipeline/frame_average.h"

#include <cmath>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// Per-pixel mean of the finite values over `frames` equally long sequences, read through `at(frame, pixel)`.
template <typename Value, typename At, typename Write>
void MeanOfFinite(std::size_t frames, std::size_t pixels, At at, Write write) {
  for (std::size_t p = 0; p < pixels; ++p) {
    Value sum = Value::Zero();
    int count = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      const Value v = at(f, p);
      if (!v.allFinite()) continue;
      sum += v;
      ++count;
    }
    write(p, count > 0 ? Value(sum / float(count)) : Value::Constant(NAN));
  }
}

}  // namespace

PedestalFrame AverageDepthFrames(std::vector<PedestalFrame> frames) {
  if (frames.empty()) Throw("averaging pedestal frames: no frame given");
  if (frames.size() == 1) return std::move(frames.front());
  PedestalFrame& first = frames.front();
  const bool depth = !first.depth.empty();
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const PedestalFrame& other = frames[f];
    if (depth != !other.depth.empty())
      Throw("averaging pedestal frames: frame {} has {} where frame 0 has {}", f, depth ? "a cloud" : "a depth image",
            depth ? "a depth image" : "a cloud");
    if (depth ? other.depth.width != first.depth.width || other.depth.height != first.depth.height
              : other.cloud_C.size() != first.cloud_C.size())
      Throw("averaging pedestal frames: frame {} is {} where frame 0 is {}", f,
            depth ? fmt::format("{} x {}", other.depth.width, other.depth.height) : fmt::format("{} points", other.cloud_C.size()),
            depth ? fmt::format("{} x {}", first.depth.width, first.depth.height) : fmt::format("{} points", first.cloud_C.size()));
  }
  using Depth = Eigen::Matrix<float, 1, 1>;
  if (depth) {
    ImageF mean = first.depth;
    MeanOfFinite<Depth>(
        frames.size(), mean.data.size(), [&](std::size_t f, std::size_t p) { return Depth(frames[f].depth.data[p]); },
        [&](std::size_t p, const Depth& v) { mean.data[p] = v[0]; });
    first.depth = std::move(mean);
  } else {
    std::vector<Eigen::Vector3f> mean(first.cloud_C.size());
    MeanOfFinite<Eigen::Vector3f>(
        frames.size(), mean.size(), [&](std::size_t f, std::size_t p) { return frames[f].cloud_C.points[p]; },
        [&](std::size_t p, const Eigen::Vector3f& v) { mean[p] = v; });
    first.cloud_C.points = std::move(mean);
  }
  return std::move(first);
}

}  // namespace vsrrt
