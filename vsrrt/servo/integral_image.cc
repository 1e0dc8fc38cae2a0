#include "vsrrt/servo/integral_image.h"

#include <algorithm>

namespace vsrrt {

IntegralImage::IntegralImage(const std::uint8_t* pixels, int width, int height, int stride)
    : width_(width), height_(height), row_(width + 1), data_(std::size_t(width + 1) * (height + 1), 0u) {
  // Row by row: running sum along the row plus the entry above (unsigned, wrapping on purpose).
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* src = pixels + std::size_t(y) * stride;
    const std::uint32_t* above = data_.data() + std::size_t(y) * row_;
    std::uint32_t* out = data_.data() + std::size_t(y + 1) * row_;
    std::uint32_t row_sum = 0;
    for (int x = 0; x < width; ++x) {
      row_sum += src[x];
      out[x + 1] = above[x + 1] + row_sum;
    }
  }
}

std::int32_t IntegralImage::ClippedBoxSum(int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  if (x1 <= x0 || y1 <= y0) return 0;
  return BoxSum(x0, y0, x1, y1);
}

}  // namespace vsrrt
