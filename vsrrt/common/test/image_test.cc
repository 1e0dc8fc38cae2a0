#include "vsrrt/common/image.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

TEST(ImageTest, PngRoundTripKeepsRgbOrderAnd16BitDepth) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  ImageU8 rgb(4, 3, 3);
  rgb.at(1, 2, 0) = 200;  // red
  rgb.at(1, 2, 2) = 10;   // blue
  WritePng(dir + "/vsrrt_rgb.png", rgb);
  const ImageU8 back = ReadImage(dir + "/vsrrt_rgb.png");
  ASSERT_EQ(back.width, 4);
  ASSERT_EQ(back.height, 3);
  EXPECT_EQ(back.at(1, 2, 0), 200);
  EXPECT_EQ(back.at(1, 2, 2), 10);

  ImageF depth(2, 2, 1, 1.2345f);
  depth.at(0, 0) = NAN;
  const ImageU16 mm = DepthToMillimetres(depth);
  EXPECT_EQ(mm.at(0, 0), 0);
  EXPECT_EQ(mm.at(1, 1), 1235);
  WritePng(dir + "/vsrrt_depth.png", mm);
  EXPECT_EQ(ReadPng16(dir + "/vsrrt_depth.png").at(1, 1), 1235);
  EXPECT_EQ(ColorizeDepth(depth).at(0, 0, 0), 0);
}

TEST(ImageTest, ReadingAMissingOrBrokenFileNamesIt) {
  EXPECT_THROW(ReadImage("/nonexistent.png"), Error);
  const std::string path = std::filesystem::temp_directory_path().string() + "/vsrrt_not_an_image.png";
  FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("not a png", f);
  std::fclose(f);
  EXPECT_THROW(ReadImage(path), Error);
  EXPECT_THROW(WritePng(path, ImageU8()), Error);
}

}  // namespace
}  // namespace vsrrt
