#include "vsrrt/common/image_header.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/image.h"

namespace vsrrt {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vsrrt_image_header_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string Encode(const std::string& extension, const cv::Mat& mat) {
  std::vector<uchar> buffer;
  EXPECT_TRUE(cv::imencode(extension, mat, buffer));
  return std::string(buffer.begin(), buffer.end());
}

std::string WriteBytes(const std::string& name, const std::string& bytes) {
  const std::string path = TempPath(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

// Big-endian 16/32-bit numbers written into a header at `at`.
void Put16(std::string& b, std::size_t at, std::uint32_t v) {
  b[at] = char(v >> 8);
  b[at + 1] = char(v);
}
void Put32(std::string& b, std::size_t at, std::uint32_t v) {
  Put16(b, at, v >> 16);
  Put16(b, at + 2, v & 0xffff);
}

// Offset of the JPEG frame header's height field (after FF C0 and the length and precision bytes).
std::size_t JpegHeightOffset(const std::string& jpeg) {
  const std::size_t sof = jpeg.find("\xFF\xC0");
  EXPECT_NE(sof, std::string::npos);
  return sof + 5;
}

void ExpectHeader(const std::string& bytes, ImageFormat format, std::uint32_t width, std::uint32_t height,
                  int channels, int bit_depth) {
  const std::optional<ImageHeader> h = ReadImageHeader(bytes, "image");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->format, format);
  EXPECT_EQ(h->width, width);
  EXPECT_EQ(h->height, height);
  EXPECT_EQ(h->channels, channels);
  EXPECT_EQ(h->bit_depth, bit_depth);
}

TEST(ImageHeaderTest, ReadsWhatOpenCvWrote) {
  ExpectHeader(Encode(".png", cv::Mat(21, 37, CV_8UC3, cv::Scalar(1, 2, 3))), ImageFormat::kPng, 37, 21, 3, 8);
  ExpectHeader(Encode(".png", cv::Mat(5, 9, CV_16UC1, cv::Scalar(1000))), ImageFormat::kPng, 9, 5, 1, 16);
  const std::string jpeg = Encode(".jpg", cv::Mat(23, 41, CV_8UC3, cv::Scalar(9, 90, 200)));
  ExpectHeader(jpeg, ImageFormat::kJpeg, 41, 23, 3, 8);
  // ... and the reader decodes it at that size.
  const ImageU8 image = ReadImage(WriteBytes("a.jpg", jpeg));
  EXPECT_EQ(image.width, 41);
  EXPECT_EQ(image.height, 23);
}

TEST(ImageHeaderTest, OtherFormatsAreNotRecognizedAndCutHeadersAreErrors) {
  EXPECT_FALSE(ReadImageHeader("GIF89a\x01\x00\x01\x00", "a.gif"));
  EXPECT_FALSE(ReadImageHeader("", "empty"));
  const std::string png = Encode(".png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  for (const std::string& cut : {png.substr(0, 20), std::string("\xFF\xD8\xFF\xD9", 4), std::string("\xFF\xD8\xFF", 3)}) {
    try {
      ReadImageHeader(cut, "cut.img");
      FAIL() << "no error for a header of " << cut.size() << " bytes";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("cut.img"), std::string::npos) << e.what();
    }
  }
}

TEST(ImageHeaderTest, DeclaredSizesOverTheLimitsOrTheFileAreRejectedBeforeDecoding) {
  // A 4 x 4 PNG that claims 100000 x 100000 px (its checksum is not checked before the limits).
  std::string png = Encode(".png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(0)));
  Put32(png, 16, 100000);
  Put32(png, 20, 100000);
  const std::string big_png = WriteBytes("big.png", png);
  try {
    ReadImage(big_png);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit of 16384 px a side"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(big_png), std::string::npos) << e.what();
  }
  // A small JPEG claiming 8000 x 8000 px: within the size limits, but not what its bytes can hold.
  std::string jpeg = Encode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(0)));
  Put16(jpeg, JpegHeightOffset(jpeg), 8000);
  Put16(jpeg, JpegHeightOffset(jpeg) + 2, 8000);
  try {
    ReadImage(WriteBytes("big.jpg", jpeg));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than a file of " + std::to_string(jpeg.size()) + " bytes can hold"),
              std::string::npos)
        << e.what();
  }
  // The limits are the caller's: the same 37 x 21 image passes the defaults, not a 16 px side.
  const std::string small = WriteBytes("small.png", Encode(".png", cv::Mat(21, 37, CV_8UC1, cv::Scalar(7))));
  EXPECT_EQ(ReadImage(small, /*grey=*/true).width, 37);
  ImageLimits tight;
  tight.max_side = 16;
  EXPECT_THROW(ReadImage(small, true, tight), Error);
  tight = ImageLimits{};
  tight.max_pixels = 37 * 21 - 1;
  EXPECT_THROW(ReadImage(small, true, tight), Error);
}

TEST(ImageHeaderTest, PngChunksLongerThanTheFileAreRejectedBeforeDecoding) {
  // The fuzz finding (fuzz/findings/image/chunk_longer_than_file.png): 65 bytes, a 5 x 3 IHDR, then a zTXt
  // chunk declaring 1,933,723,988 bytes; libpng's reading of it grew the process past 2 GB.
  std::string png = Encode(".png", cv::Mat(3, 5, CV_16UC1, cv::Scalar(0)));
  const std::size_t after_ihdr = 8 + 12 + 13;
  Put32(png, after_ihdr, 1933723988u);
  png.replace(after_ihdr + 4, 4, "zTXt");
  try {
    ReadImageHeader(png, "long_chunk.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'long_chunk.png': PNG chunk 'zTXt' at byte 33 declares 1933723988 bytes"),
              std::string::npos)
        << e.what();
  }
  png.replace(after_ihdr + 4, 4, "zT\x01t");
  EXPECT_THROW(ReadImageHeader(png, "bad_type.png"), Error);
}

TEST(ImageHeaderTest, ReadPng16TakesOnlyPng) {
  const std::string jpeg = WriteBytes("grey.jpg", Encode(".jpg", cv::Mat(8, 8, CV_8UC1, cv::Scalar(0))));
  try {
    ReadPng16(jpeg);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a PNG image"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
