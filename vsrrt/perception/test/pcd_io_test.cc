#include "vsrrt/perception/pcd_io.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("vsrrt_pcd_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

PointCloud MakeCloud() {
  PointCloud c;
  c.width = 4;
  c.height = 3;
  for (int i = 0; i < 12; ++i) {
    c.points.emplace_back(0.1f * i, -0.2f * i, 1.0f + 0.01f * i);
    c.rgb.push_back({std::uint8_t(10 * i), std::uint8_t(200 - i), std::uint8_t(i)});
    c.labels.push_back(std::uint32_t(i % 3 == 0 ? 1 : 20 + i));
  }
  c.points[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  c.sensor_origin = Vector3(0.5, 0.25, -1);
  return c;
}

void ExpectSame(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_TRUE(a.sensor_origin.isApprox(b.sensor_origin, 1e-6));
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(IsFinitePoint(a.points[i]), IsFinitePoint(b.points[i]));
    if (IsFinitePoint(a.points[i])) {
      EXPECT_TRUE(a.points[i].isApprox(b.points[i], 1e-6f)) << i;
    }
  }
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.labels, b.labels);
}

void ExpectErrorMentions(const std::string& path, const std::string& word, const PcdLimits& limits = {}) {
  try {
    LoadPcd(path, limits);
    FAIL() << "expected an error for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
  }
}

std::string WriteAndPath(const std::string& name, const std::string& contents) {
  const std::string path = TempDir() + "/" + name;
  WriteFileAtomic(path, contents);
  return path;
}

// Writes `contents` as TempDir()/`name` and expects loading it to fail with `word` in the message.
void ExpectFileError(const std::string& name, const std::string& contents, const std::string& word) {
  const std::string path = TempDir() + "/" + name;
  WriteFileAtomic(path, contents);
  ExpectErrorMentions(path, word);
}

TEST(PcdIoTest, RoundTripsEveryFormatWithColourLabelsAndNaN) {
  const PointCloud c = MakeCloud();
  for (PcdFormat f : {PcdFormat::kAscii, PcdFormat::kBinary, PcdFormat::kBinaryCompressed}) {
    const std::string path = TempDir() + "/cloud_" + std::to_string(int(f)) + ".pcd";
    SavePcd(path, c, f);
    ExpectSame(c, LoadPcd(path));
  }
}

TEST(PcdIoTest, UnorganizedWithoutColourLoads) {
  PointCloud c;
  c.width = 3;
  c.height = 1;
  c.points = {Eigen::Vector3f(1, 2, 3), Eigen::Vector3f(4, 5, 6), Eigen::Vector3f(7, 8, 9)};
  const std::string path = TempDir() + "/plain.pcd";
  SavePcd(path, c, PcdFormat::kBinary);
  const PointCloud d = LoadPcd(path);
  EXPECT_FALSE(d.organized());
  EXPECT_FALSE(d.has_rgb());
  EXPECT_FALSE(d.has_labels());
  ExpectSame(c, d);
}

TEST(PcdIoTest, TruncatedFilesAreErrorsNotCrashes) {
  const PointCloud c = MakeCloud();
  for (PcdFormat f : {PcdFormat::kAscii, PcdFormat::kBinary, PcdFormat::kBinaryCompressed}) {
    const std::string path = TempDir() + "/whole.pcd";
    SavePcd(path, c, f);
    const std::string text = ReadTextFile(path);
    const std::size_t body = text.find("\n", text.find("DATA ")) + 1;
    const std::string cut = TempDir() + "/cut_" + std::to_string(int(f)) + ".pcd";
    // Binary bodies are cut inside the data (PCL pads binary files to a page); ascii mid-line, then
    // by whole lines.
    WriteFileAtomic(cut, text.substr(0, f == PcdFormat::kAscii ? text.size() - 5 : body + 20));
    ExpectErrorMentions(cut, "truncated");
    if (f == PcdFormat::kAscii) {
      WriteFileAtomic(cut, text.substr(0, text.rfind("\n", text.size() - 2) + 1));
      ExpectErrorMentions(cut, "truncated");
    }
  }
}

TEST(PcdIoTest, MissingGarbageAndBadHeadersNameTheProblem) {
  ExpectErrorMentions("/nonexistent/cloud.pcd", "does not exist");
  ExpectFileError("garbage.pcd", "garbage\n", "garbage");
  ExpectFileError("nodata.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n", "DATA");
  ExpectFileError("noz.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n", "'z'");
  ExpectFileError("count.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n",
                  "POINTS 3");
  ExpectFileError("sizes.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "SIZE");
  ExpectFileError("type.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F Q\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n", "TYPE");
  ExpectFileError("data.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA zip\n1 2 3\n", "zip");
  // A repeated header line, and field names that are not identifiers: refused before PCL's reader sees
  // them (a FIELDS line twice made it read freed memory: fuzz/findings/pcd/fields_twice_use_after_free.pcd).
  ExpectFileError("twice.pcd", "FIELDS x y z\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
                  "header line FIELDS appears twice");
  ExpectFileError("columns.pcd", "FIELDS x y z\nCOLUMNS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
                  "header line FIELDS appears twice");
  // PCL reads header lines after DATA too (fuzz/findings/pcd/header_line_after_data.pcd: a 97 TB request).
  ExpectFileError("after.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n# c\nCOLUMNS> x\n1 2 3\n",
                  "a header line (COLUMNS) after the DATA line");
  // A blank header line ends PCL's header before DATA (fuzz/findings/pcd/blank_header_line.pcd: a null
  // dereference in PCL); an empty one is skipped by both.
  ExpectFileError("blank.pcd", "FIELDS x y z\n \r\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
                  "header line 2 is blank but not empty");
  EXPECT_EQ(LoadPcd(WriteAndPath("empty_line.pcd", "FIELDS x y z\n\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n")).size(), 1u);
  ExpectFileError("name.pcd", "FIELDS x y z l\xFF\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n",
                  "field name 'l\xFF' is not letters, digits and '_'");
}

TEST(PcdIoTest, LabelsOutsideUint32AreUnlabelled) {
  // A float label field (fuzz/findings/pcd/label_out_of_range.pcd: 3.3e12, an undefined conversion).
  const std::string path = TempDir() + "/float_labels.pcd";
  WriteFileAtomic(path, "FIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 4\nHEIGHT 1\nPOINTS 4\nDATA ascii\n"
                        "0 0 1 3.3e12\n0 0 1 -2\n0 0 1 nan\n0 0 1 7\n");
  const PointCloud cloud = LoadPcd(path);
  ASSERT_EQ(cloud.labels.size(), 4u);
  EXPECT_EQ(cloud.labels, (std::vector<std::uint32_t>{0, 0, 0, 7}));
}

TEST(PcdIoTest, ZeroPointsGiveAnEmptyCloud) {
  const std::string path = TempDir() + "/empty.pcd";
  WriteFileAtomic(path, "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  EXPECT_TRUE(LoadPcd(path).empty());
}

// A header for `points` points of x y z rgb (16 bytes each) in `data` encoding.
std::string Header(long long width, long long height, long long points, const std::string& data) {
  return "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(width) +
         "\nHEIGHT " + std::to_string(height) + "\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

// binary_compressed's size record: compressed, then uncompressed bytes (little-endian).
std::string SizeRecord(std::uint32_t compressed, std::uint32_t uncompressed) {
  std::string r(8, '\0');
  std::memcpy(r.data(), &compressed, 4);
  std::memcpy(r.data() + 4, &uncompressed, 4);
  return r;
}

TEST(PcdIoTest, DeclaredSizesAreCheckedBeforeAnythingIsAllocated) {
  // Issue 11: 268,435,455 points claimed by a file of a few hundred bytes (PCL would allocate 4 GB).
  ExpectFileError("claims.pcd",
                  Header(268435455, 1, 268435455, "binary_compressed") + SizeRecord(1, 268435455u * 16) +
                      std::string(1, '\0'),
                  "POINTS = 268435455 is over the limit of 50000000 points");
  // Under the point limit, the body still cannot unpack to what the header declares (LZF: at most 88x).
  ExpectFileError("lzf.pcd",
                  Header(100000, 1, 100000, "binary_compressed") + SizeRecord(1000, 1600000) + std::string(1000, '\0'),
                  "cannot unpack to the 1600000 bytes");
  // Issue 11: WIDTH x HEIGHT = 2^64 wrapped to 0 = POINTS and loaded as an empty cloud.
  ExpectFileError("wrap.pcd", Header(4294967296LL, 4294967296LL, 0, "ascii"),
                  "WIDTH = 4294967296 is larger than 4294967295");
  ExpectFileError("wrap2.pcd", Header(65536, 65536, 0, "ascii"), "WIDTH 65536 x HEIGHT 65536 != POINTS 0");
  // A SIZE past 2^32 must not wrap to a valid 4.
  ExpectFileError("size.pcd", "FIELDS x y z\nSIZE 4294967300 4 4\nTYPE F F F\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3\n",
                  "SIZE = 4294967300 is larger than 8");
  // A DATA line that ends the file: the body is empty, not somewhere past the end.
  ExpectFileError("eof.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 2\nDATA binary", "truncated");
}

TEST(PcdIoTest, TheLimitsAreTheCallers) {
  const std::string path = TempDir() + "/twelve.pcd";
  SavePcd(path, MakeCloud(), PcdFormat::kBinary);
  EXPECT_EQ(LoadPcd(path).size(), 12u);
  PcdLimits limits;
  limits.max_points = 11;
  ExpectErrorMentions(path, "POINTS = 12 is over the limit of 11 points", limits);
  limits = PcdLimits{};
  limits.max_body_bytes = 12 * 20 - 1;  // x y z rgb label: 20 bytes a point
  ExpectErrorMentions(path, "POINTS 12 x 20 bytes per point is over the limit of 239 bytes", limits);
}

TEST(PcdIoTest, WritingIntoAMissingFolderThrows) {
  EXPECT_THROW(SavePcd("/nonexistent/folder/x.pcd", MakeCloud()), Error);
}

TEST(PcdIoTest, RecordedMugCloudLoads) {
  const std::string path = std::string(VSRRT_SHARED_DATA_DIR) + "/pcl/table_scene_mug_stereo_textured.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "recorded data not found: " << path;
  const PointCloud c = LoadPcd(path);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_TRUE(c.organized());
  EXPECT_TRUE(c.has_rgb());
  EXPECT_FALSE(c.has_labels());
  const std::size_t finite = CountFinite(c);
  EXPECT_GT(finite, 100000u);
  EXPECT_LT(finite, c.size());  // stereo holes are NaN
}

}  // namespace
}  // namespace vsrrt
