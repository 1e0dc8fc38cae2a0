#include "vsrrt/common/file_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace vsrrt {
namespace fs = std::filesystem;

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  if (target.has_parent_path() && !fs::exists(target.parent_path()))
    Throw("cannot write '{}': folder '{}' does not exist", path, target.parent_path().string());
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) Throw("cannot open '{}' for writing", path);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    if (!out.flush()) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      Throw("cannot write '{}' (disk full?)", path);
    }
  }
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    Throw("cannot move the written file into place at '{}'", path);
  }
}

void WriteJson(const std::string& path, const nlohmann::json& value) { WriteFileAtomic(path, value.dump(2) + "\n"); }

std::string ReadTextFile(const std::string& path) {
  if (!fs::exists(path)) Throw("file '{}' does not exist", path);
  if (fs::is_directory(path)) Throw("'{}' is a folder, not a file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) Throw("cannot read '{}'", path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t FirstInvalidUtf8(const std::string& text) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    // The sequence's length and the range of its second byte (no overlong forms, no surrogates, <= U+10FFFF).
    std::size_t len = 1;
    unsigned lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n || b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (b[i + k] < 0x80 || b[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string::npos;
}

void CheckUtf8Text(const std::string& text, const std::string& source) {
  const std::size_t at = FirstInvalidUtf8(text);
  if (at == std::string::npos) return;
  const std::size_t line = 1 + std::size_t(std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
  Throw("'{}' is not UTF-8 text: an invalid byte 0x{:02X} on line {} (byte {})", source,
        unsigned(static_cast<unsigned char>(text[at])), line, at);
}

namespace {

// YAML 1.2 (5.1) allows no C0 control character but tab, line feed and carriage return, nor DEL; yaml-cpp
// does not refuse them and folds a NUL with the byte after it into another character (a fuzz finding).
void CheckYamlPrintable(const std::string& text, const std::string& path) {
  const auto bad = std::find_if(text.begin(), text.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return (c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F;
  });
  if (bad == text.end()) return;
  const std::size_t line = 1 + std::size_t(std::count(text.begin(), bad, '\n'));
  Throw("'{}' line {}: control character 0x{:02X} is not allowed in YAML (only tab, line feed and carriage return are)",
        path, line, unsigned(static_cast<unsigned char>(*bad)));
}

}  // namespace

YAML::Node LoadYamlFile(const std::string& path) {
  const std::string text = ReadTextFile(path);
  // YAML is Unicode; yaml-cpp reads UTF-16/32 from their byte-order marks and passes any other bytes
  // through, which a JSON record (run.json) of what was read cannot hold.
  const bool utf16_or_32 = text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') ||
                                                (text[0] == '\xFE' && text[1] == '\xFF') ||
                                                (text.size() >= 4 && text.compare(0, 4, std::string("\0\0\xFE\xFF", 4)) == 0));
  if (!utf16_or_32) {
    CheckUtf8Text(text, path);
    CheckYamlPrintable(text, path);
  }
  try {
    YAML::Node node = YAML::Load(text);
    if (!node || node.IsNull()) Throw("'{}' is empty", path);
    return node;
  } catch (const YAML::ParserException& e) {
    Throw("'{}' is not valid YAML (line {}, column {}): {}", path, e.mark.line + 1, e.mark.column + 1, e.msg);
  } catch (const YAML::Exception& e) {
    ThrowYamlError(path, e);
  }
}

nlohmann::json LoadJsonFile(const std::string& path) {
  const std::string text = ReadTextFile(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e400
    Throw("'{}' is not valid JSON: {}", path, e.what());
  }
}

void ThrowYamlError(const std::string& file, const YAML::Exception& e) {
  if (e.mark.is_null()) Throw("'{}': {}", file, e.msg);
  Throw("'{}' line {}, column {}: {}", file, e.mark.line + 1, e.mark.column + 1, e.msg);
}

void MakeDirectories(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec || !fs::is_directory(path)) Throw("cannot create output folder '{}': {}", path, ec.message());
}

std::string DataDir() {
  if (const char* env = std::getenv("VSRRT_DATA_DIR"); env && *env) return env;
  return VSRRT_DATA_DIR;
}

std::string ResolveDataPath(const std::string& path) {
  if (path.empty()) Throw("empty path");
  const fs::path p(path);
  if (p.is_absolute() || fs::exists(p)) return path;
  const fs::path under = fs::path(DataDir()) / p;
  if (fs::exists(under)) return under.string();
  return path;  // let the reader report it missing, under the name the user gave
}

Vector3 ReadVector3(const YAML::Node& node, const std::string& key, const std::string& context) {
  const YAML::Node child = node[key];
  if (!child) Throw("{}: missing field '{}'", context, key);
  if (!child.IsSequence() || child.size() != 3)
    Throw("{}: field '{}' must be a list of 3 numbers, got '{}'", context, key, YAML::Dump(child));
  Vector3 v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = child[i].as<double>();
    } catch (const YAML::Exception&) {
      Throw("{}: field '{}' must be a list of 3 numbers, got '{}'", context, key, YAML::Dump(child));
    }
    if (!std::isfinite(v[i])) Throw("{}: field '{}' has a non-finite value {}", context, key, v[i]);
  }
  return v;
}

nlohmann::json ToJson(const Vector3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position", ToJson(Vector3(X.translation()))},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"rpy", ToJson(RpyFromRotation(X.linear()))}};
}

YAML::Node OverlayYaml(const nlohmann::json& defaults, const YAML::Node& overrides, const std::string& context) {
  if (!overrides.IsMap()) Throw("{} must be a map", context);
  YAML::Node merged = YAML::Load(defaults.dump());  // JSON is YAML
  for (const auto& entry : overrides) {
    if (!entry.first.IsScalar()) Throw("{}: a field name must be text, got '{}'", context, YAML::Dump(entry.first));
    merged[entry.first.Scalar()] = entry.second;
  }
  return merged;
}

YAML::Node MergeYaml(const YAML::Node& base, const YAML::Node& overrides) {
  if (!overrides || overrides.IsNull()) return base ? YAML::Clone(base) : YAML::Node();
  if (!base || !base.IsMap() || !overrides.IsMap()) return YAML::Clone(overrides);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : overrides) {
    const std::string key = entry.first.as<std::string>();
    merged[key] = MergeYaml(merged[key], entry.second);
  }
  return merged;
}

void CheckFields(const YAML::Node& node, const std::set<std::string>& known, const std::string& context) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) Throw("{}: must be a map of fields, got '{}'", context, YAML::Dump(node));
  for (const auto& entry : node) {
    // A key that is a list or a map ("? [a]: 1") is no field's name.
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : YAML::Dump(entry.first);
    if (!entry.first.IsScalar() || !known.count(key)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      Throw("{}: unknown field '{}' (known: {})", context, key, list);
    }
  }
}

}  // namespace vsrrt
