#pragma once
// Summed-area table of an 8-bit grey image: any axis-aligned box sum in four look-ups.

#include <cstdint>
#include <vector>

namespace vsrrt {

/// Integral image I(x, y) = sum of the pixels in columns [0, x) and rows [0, y), size (w + 1) x (h + 1).
/// Entries are 32-bit unsigned and may wrap around: a box sum is exact modulo 2^32, hence exact
/// for any box whose true sum is below 2^32 (every box of 8-bit pixels up to 16.8 Mpx), at any image size.
class IntegralImage {
 public:
  IntegralImage() = default;
  /// Builds the table from `height` rows of `width` grey pixels, `stride` bytes apart.
  /// @pre width, height >= 0 and stride >= width.
  IntegralImage(const std::uint8_t* pixels, int width, int height, int stride);

  int width() const { return width_; }    ///< Image width [px].
  int height() const { return height_; }  ///< Image height [px].
  bool empty() const { return width_ == 0 || height_ == 0; }  ///< True for a 0 x 0 (or 0-wide) image.

  /// Entry I(x, y) for x in [0, width], y in [0, height].
  std::uint32_t at(int x, int y) const { return data_[std::size_t(y) * row_ + x]; }
  /// Pointer to the table (row-major, `row_stride()` entries per row) for fast inner loops.
  const std::uint32_t* data() const { return data_.data(); }
  /// Entries per row of the table (= width + 1).
  int row_stride() const { return row_; }

  /// Sum of the pixels in columns [x0, x1) and rows [y0, y1). @pre 0 <= x0 <= x1 <= width, same for y.
  std::int32_t BoxSum(int x0, int y0, int x1, int y1) const {
    return static_cast<std::int32_t>(at(x1, y1) - at(x1, y0) - at(x0, y1) + at(x0, y0));
  }

  /// Sum over the box intersected with the image (0 when they do not overlap).
  std::int32_t ClippedBoxSum(int x0, int y0, int x1, int y1) const;

 private:
  int width_ = 0;
  int height_ = 0;
  int row_ = 1;
  std::vector<std::uint32_t> data_;
};

}  // namespace vsrrt
