// PCD input/output through PCL, behind a header check of our own (PCL crashes on some malformed
// headers and on short bodies in places, so we verify the header and the body size first).
#include "vsrrt/perception/pcd_io.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {
namespace fs = std::filesystem;

// What our own pass over the header found.
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  long long width = -1, height = 1, points = -1;
  std::string data;
  std::size_t data_offset = 0;  // first byte of the body
  std::size_t point_step = 0;
  std::size_t body_bytes = 0;   // points x point_step: what PCL allocates for the points
};

// PCL keeps WIDTH and HEIGHT (and so POINTS) as 32-bit unsigned numbers.
constexpr long long kMaxPclDimension = 4294967295LL;
// COUNT of one field (PCL's largest descriptors have a few hundred values per point).
constexpr long long kMaxFieldCount = 1 << 20;
// LZF (binary_compressed) turns at most 3 compressed bytes into 264: a body that claims to unpack to
// more than this many times its compressed size cannot be a valid one.
constexpr std::uint64_t kMaxLzfExpansion = 88;

std::vector<std::string> Split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A non-negative integer of at most `max`.
long long ParseInt(const std::string& path, const std::string& key, const std::string& word, long long max) {
  long long value = -1;
  try {
    std::size_t used = 0;
    value = std::stoll(word, &used);
    if (used != word.size() || value < 0) throw std::invalid_argument(word);
  } catch (const std::exception&) {
    Throw("PCD file '{}': header field {} has an invalid value '{}'", path, key, word);
  }
  if (value > max) Throw("PCD file '{}': header field {} = {} is larger than {}", path, key, value, max);
  return value;
}

// Reads the header up to and including the DATA line; checks every field we rely on.
PcdHeader ReadHeader(const std::string& path, std::istream& in, std::uintmax_t file_size, const PcdLimits& limits) {
  PcdHeader h;
  std::string line;
  std::vector<std::string> seen;
  bool have_data = false;
  for (int line_no = 0; line_no < 100 && std::getline(in, line); ++line_no) {
    // PCL's reader skips an empty line but ends its header at a blank one (spaces, a carriage return),
    // and then reads no DATA line at all (a null dereference in PCL, found by fuzz/pcd_fuzzer.cc).
    if (line.empty()) continue;
    if (Split(line).empty())
      Throw("PCD file '{}': header line {} is blank but not empty (spaces or a carriage return)", path, line_no + 1);
    if (line.back() == '\r') line.pop_back();
    const std::vector<std::string> w = Split(line);
    if (w[0][0] == '#') continue;
    const std::string& key = w[0];
    const std::vector<std::string> values(w.begin() + 1, w.end());
    // Each header line once (PCL's reader, which reads the body after this check, mishandles a
    // repeated FIELDS line: a heap use-after-free found by fuzz/pcd_fuzzer.cc).
    const std::string line_key = key == "COLUMNS" ? "FIELDS" : key;
    if (std::find(seen.begin(), seen.end(), line_key) != seen.end())
      Throw("PCD file '{}': header line {} appears twice", path, line_key);
    seen.push_back(line_key);
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      for (const std::string& name : values)
        if (!std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }))
          Throw("PCD file '{}': field name '{}' is not letters, digits and '_'", path, name.substr(0, 40));
      h.fields = values;
    } else if (key == "SIZE") {
      for (const auto& v : values) h.sizes.push_back(int(ParseInt(path, key, v, 8)));
    } else if (key == "TYPE") {
      for (const auto& v : values) {
        if (v.size() != 1 || (v[0] != 'F' && v[0] != 'I' && v[0] != 'U'))
          Throw("PCD file '{}': header field TYPE has an invalid value '{}' (expected F, I or U)", path, v);
        h.types.push_back(v[0]);
      }
    } else if (key == "COUNT") {
      for (const auto& v : values) h.counts.push_back(int(ParseInt(path, key, v, kMaxFieldCount)));
    } else if (key == "WIDTH" && values.size() == 1) {
      h.width = ParseInt(path, key, values[0], kMaxPclDimension);
    } else if (key == "HEIGHT" && values.size() == 1) {
      h.height = ParseInt(path, key, values[0], kMaxPclDimension);
    } else if (key == "POINTS" && values.size() == 1) {
      h.points = ParseInt(path, key, values[0], kMaxPclDimension);
    } else if (key == "DATA" && values.size() == 1) {
      h.data = values[0];
      have_data = true;
      break;
    } else {
      Throw("PCD file '{}': unexpected header line '{}'", path, line.substr(0, 80));
    }
  }
  if (!have_data) Throw("PCD file '{}': no DATA line in the header (not a PCD file?)", path);
  const std::streamoff offset = in.tellg();  // -1 when the DATA line ends the file without a newline
  h.data_offset = offset < 0 ? static_cast<std::size_t>(file_size) : static_cast<std::size_t>(offset);
  // PCL's reader goes on reading header lines after DATA (it skips empty and '#' lines, takes a line
  // whose first word starts with a header keyword, and stops at any other), so a body that starts like
  // a header is read as one: refused (fuzz findings: a use-after-free and a 97 TB allocation in PCL).
  if (offset >= 0) {
    for (int k = 0; k < 100 && std::getline(in, line); ++k) {
      const std::vector<std::string> w = Split(line);
      if (w.empty() || w[0][0] == '#') continue;
      for (const char* keyword : {"VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT",
                                  "VIEWPOINT", "POINTS", "DATA"})
        if (w[0].rfind(keyword, 0) == 0)
          Throw("PCD file '{}': a header line ({}) after the DATA line", path, keyword);
      break;
    }
    in.clear();
    in.seekg(offset);
  }
  if (h.fields.empty()) Throw("PCD file '{}': header has no FIELDS", path);
  if (h.counts.empty()) h.counts.assign(h.fields.size(), 1);
  if (h.sizes.size() != h.fields.size() || h.types.size() != h.fields.size() || h.counts.size() != h.fields.size())
    Throw("PCD file '{}': header lists {} FIELDS but {} SIZE, {} TYPE and {} COUNT entries", path, h.fields.size(),
          h.sizes.size(), h.types.size(), h.counts.size());
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int s = h.sizes[i];
    if (s != 1 && s != 2 && s != 4 && s != 8)
      Throw("PCD file '{}': field '{}' has SIZE {} (expected 1, 2, 4 or 8)", path, h.fields[i], s);
    if (h.types[i] == 'F' && s != 4 && s != 8)
      Throw("PCD file '{}': float field '{}' has SIZE {} (expected 4 or 8)", path, h.fields[i], s);
    if (h.counts[i] < 1) Throw("PCD file '{}': field '{}' has COUNT {}", path, h.fields[i], h.counts[i]);
    h.point_step += std::size_t(s) * h.counts[i];
  }
  if (h.width < 0) Throw("PCD file '{}': header has no WIDTH", path);
  // Both are at most 2^32 - 1, so the product fits in 64 bits.
  const std::uint64_t cells = std::uint64_t(h.width) * std::uint64_t(h.height);
  if (h.points < 0) {
    if (cells > std::uint64_t(kMaxPclDimension))
      Throw("PCD file '{}': WIDTH {} x HEIGHT {} is larger than {} points", path, h.width, h.height, kMaxPclDimension);
    h.points = static_cast<long long>(cells);
  }
  if (cells != std::uint64_t(h.points))
    Throw("PCD file '{}': WIDTH {} x HEIGHT {} != POINTS {}", path, h.width, h.height, h.points);
  if (std::uint64_t(h.points) > limits.max_points)
    Throw("PCD file '{}': header field POINTS = {} is over the limit of {} points", path, h.points, limits.max_points);
  // point_step <= 8 x 2^20 x (number of fields), and POINTS <= 2^32: checked multiplication all the same.
  std::uint64_t body = 0;
  if (__builtin_mul_overflow(std::uint64_t(h.points), std::uint64_t(h.point_step), &body) ||
      body > limits.max_body_bytes)
    Throw("PCD file '{}': POINTS {} x {} bytes per point is over the limit of {} bytes", path, h.points,
          h.point_step, limits.max_body_bytes);
  h.body_bytes = static_cast<std::size_t>(body);
  for (const char* axis : {"x", "y", "z"})
    if (std::find(h.fields.begin(), h.fields.end(), axis) == h.fields.end())
      Throw("PCD file '{}': no '{}' field (FIELDS are: {})", path, axis, fmt::join(h.fields, " "));
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    Throw("PCD file '{}': DATA '{}' is not ascii, binary or binary_compressed", path, h.data);
  return h;
}

// Checks that the body holds all the points the header announces.
void CheckBody(const std::string& path, std::istream& in, const PcdHeader& h, std::uintmax_t file_size) {
  const std::size_t expected = h.body_bytes;
  if (h.data == "binary") {
    if (file_size < h.data_offset + expected)
      Throw("PCD file '{}' is truncated: DATA binary needs {} bytes after the header ({} points x {} bytes), "
            "the file has {}", path, expected, h.points, h.point_step, file_size - h.data_offset);
  } else if (h.data == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    in.seekg(std::streamoff(h.data_offset));
    if (file_size < h.data_offset + 8 || !in.read(reinterpret_cast<char*>(sizes), 8))
      Throw("PCD file '{}' is truncated: DATA binary_compressed has no size record after the header", path);
    if (sizes[1] != expected)
      Throw("PCD file '{}': binary_compressed body unpacks to {} bytes, but the header needs {} ({} points x {} bytes)",
            path, sizes[1], expected, h.points, h.point_step);
    if (file_size < h.data_offset + 8 + sizes[0])
      Throw("PCD file '{}' is truncated: the compressed body has {} bytes, the file holds {}", path, sizes[0],
            file_size - h.data_offset - 8);
    if (std::uint64_t(sizes[1]) > kMaxLzfExpansion * std::uint64_t(sizes[0]))
      Throw("PCD file '{}': the binary_compressed body of {} bytes cannot unpack to the {} bytes the header "
            "declares ({} points x {} bytes; LZF expands at most {} times)",
            path, sizes[0], sizes[1], h.points, h.point_step, kMaxLzfExpansion);
  } else {
    long long lines = 0;
    std::size_t values_per_point = 0;
    for (int c : h.counts) values_per_point += std::size_t(c);
    in.clear();
    in.seekg(std::streamoff(h.data_offset));
    for (std::string line; lines < h.points && std::getline(in, line);) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      ++lines;
      const std::size_t values = Split(line).size();
      if (values != values_per_point)
        Throw("PCD file '{}': DATA ascii point {} has {} values, the header needs {} (truncated or malformed)", path,
              lines, values, values_per_point);
    }
    if (lines < h.points)
      Throw("PCD file '{}' is truncated: DATA ascii announces {} points, the file holds {} lines", path, h.points,
            lines);
  }
}

// Value of one numeric field of point i as double.
double ReadValue(const std::uint8_t* p, const pcl::PCLPointField& f) {
  switch (f.datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// Silences PCL's console while we call it (our errors say the same, naming the file).
class QuietPcl {
 public:
  QuietPcl() : level_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(level_); }
 private:
  pcl::console::VERBOSITY_LEVEL level_;
};

}  // namespace

PointCloud LoadPcd(const std::string& path, const PcdLimits& limits) {
  if (!fs::exists(path)) Throw("PCD file '{}' does not exist", path);
  if (fs::is_directory(path)) Throw("'{}' is a folder, not a PCD file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Throw("cannot read PCD file '{}'", path);
  const std::uintmax_t file_size = fs::file_size(path);
  const PcdHeader header = ReadHeader(path, in, file_size, limits);
  PointCloud out;
  if (header.points == 0) return out;
  CheckBody(path, in, header, file_size);

  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin = Eigen::Vector4f::Zero();
  Eigen::Quaternionf orientation = Eigen::Quaternionf::Identity();
  int rc = -1;
  {
    QuietPcl quiet;
    rc = pcl::io::loadPCDFile(path, cloud, origin, orientation);
  }
  if (rc < 0) Throw("PCL could not read PCD file '{}' (code {})", path, rc);
  const std::size_t n = std::size_t(cloud.width) * cloud.height;
  if (n != std::size_t(header.points) || cloud.data.size() < n * cloud.point_step)
    Throw("PCD file '{}': PCL read {} points ({} bytes), the header announces {}", path, n, cloud.data.size(),
          header.points);

  const pcl::PCLPointField* fx = FindField(cloud, "x");
  const pcl::PCLPointField* fy = FindField(cloud, "y");
  const pcl::PCLPointField* fz = FindField(cloud, "z");
  const pcl::PCLPointField* frgb = FindField(cloud, "rgb");
  if (!frgb) frgb = FindField(cloud, "rgba");
  const pcl::PCLPointField* flabel = FindField(cloud, "label");
  if (!fx || !fy || !fz) Throw("PCD file '{}': PCL found no x/y/z fields", path);

  out.width = int(cloud.width);
  out.height = int(cloud.height);
  out.sensor_origin = origin.head<3>().cast<double>();
  out.points.resize(n);
  if (frgb && frgb->datatype != pcl::PCLPointField::FLOAT32 && frgb->datatype != pcl::PCLPointField::UINT32 &&
      frgb->datatype != pcl::PCLPointField::INT32)
    frgb = nullptr;  // colour packed some other way: ignore it
  if (frgb) out.rgb.resize(n);
  if (flabel) out.labels.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3f q(float(ReadValue(p + fx->offset, *fx)), float(ReadValue(p + fy->offset, *fy)),
                      float(ReadValue(p + fz->offset, *fz)));
    out.points[i] = IsFinitePoint(q) ? q : Eigen::Vector3f::Constant(nan);
    if (frgb) {
      std::uint32_t packed;  // 0xAARRGGBB, little-endian B, G, R, A
      std::memcpy(&packed, p + frgb->offset, 4);
      out.rgb[i] = {std::uint8_t((packed >> 16) & 0xff), std::uint8_t((packed >> 8) & 0xff), std::uint8_t(packed & 0xff)};
    }
    if (flabel) {
      const double v = ReadValue(p + flabel->offset, *flabel);
      // A label outside 0 .. 2^32 - 1 (or NaN) is unlabelled, as PCL's uint32 labels cannot hold it.
      out.labels[i] = v >= 0 && v <= 4294967295.0 ? std::uint32_t(v) : 0;
    }
  }
  return out;
}

void SavePcd(const std::string& path, const PointCloud& cloud, PcdFormat format) {
  pcl::PCLPointCloud2 c;
  c.width = cloud.organized() ? std::uint32_t(cloud.width) : std::uint32_t(cloud.size());
  c.height = cloud.organized() ? std::uint32_t(cloud.height) : 1;
  c.is_dense = false;
  auto add_field = [&](const std::string& name, std::uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = c.point_step;
    f.datatype = type;
    f.count = 1;
    c.fields.push_back(f);
    c.point_step += 4;
  };
  add_field("x", pcl::PCLPointField::FLOAT32);
  add_field("y", pcl::PCLPointField::FLOAT32);
  add_field("z", pcl::PCLPointField::FLOAT32);
  if (cloud.has_rgb()) add_field("rgb", pcl::PCLPointField::FLOAT32);
  if (cloud.has_labels()) add_field("label", pcl::PCLPointField::UINT32);
  c.row_step = c.point_step * c.width;
  c.data.resize(std::size_t(c.point_step) * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* p = c.data.data() + i * c.point_step;
    std::memcpy(p, cloud.points[i].data(), 12);
    std::size_t offset = 12;
    if (cloud.has_rgb()) {
      const auto& rgb = cloud.rgb[i];
      const std::uint32_t packed = (0xffu << 24) | (std::uint32_t(rgb[0]) << 16) | (std::uint32_t(rgb[1]) << 8) | rgb[2];
      std::memcpy(p + offset, &packed, 4);
      offset += 4;
    }
    if (cloud.has_labels()) std::memcpy(p + offset, &cloud.labels[i], 4);
  }
  const fs::path target(path);
  if (target.has_parent_path() && !fs::exists(target.parent_path()))
    Throw("cannot write '{}': folder '{}' does not exist", path, target.parent_path().string());
  const std::string temp = path + ".tmp." + std::to_string(::getpid()) + ".pcd";
  const Eigen::Vector4f origin(float(cloud.sensor_origin.x()), float(cloud.sensor_origin.y()),
                               float(cloud.sensor_origin.z()), 0.f);
  pcl::PCDWriter writer;
  int rc = -1;
  {
    QuietPcl quiet;
    switch (format) {
      case PcdFormat::kAscii: rc = writer.writeASCII(temp, c, origin); break;
      case PcdFormat::kBinary: rc = writer.writeBinary(temp, c, origin); break;
      case PcdFormat::kBinaryCompressed: rc = writer.writeBinaryCompressed(temp, c, origin); break;
    }
  }
  std::error_code ec;
  if (rc < 0) {
    fs::remove(temp, ec);
    Throw("cannot write PCD file '{}' (PCL code {})", path, rc);
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    Throw("cannot move the written PCD file into place at '{}'", path);
  }
}

}  // namespace vsrrt
