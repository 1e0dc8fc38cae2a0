#pragma once
// Files, YAML and JSON with errors that name the file and field, and atomic writes.

#include <set>
#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/geometry.h"

namespace vsrrt {

/// Writes `contents` to `path` through a temporary file and a rename: whole or not at all.
/// @throws vsrrt::Error naming the path when it cannot be written.
void WriteFileAtomic(const std::string& path, const std::string& contents);

/// Writes JSON (indented by 2) atomically.
void WriteJson(const std::string& path, const nlohmann::json& value);

/// Reads a whole text file. @throws vsrrt::Error naming the file when it is missing or unreadable.
std::string ReadTextFile(const std::string& path);

/// The offset of the first byte of `text` that does not belong to a well-formed UTF-8 sequence
/// (overlong forms and surrogates included), or std::string::npos when it is all UTF-8.
std::size_t FirstInvalidUtf8(const std::string& text);

/// @throws vsrrt::Error "'`source`' is not UTF-8 text: an invalid byte 0x.. on line L (byte N)".
void CheckUtf8Text(const std::string& text, const std::string& source);

/// Parses a YAML file. @throws vsrrt::Error naming the file (and line) when it is missing, malformed or
/// not UTF-8 (without a UTF-16/32 byte-order mark), or holds a control character YAML forbids.
YAML::Node LoadYamlFile(const std::string& path);

/// Parses a JSON file. @throws vsrrt::Error naming the file when it is missing or not valid JSON (a
/// syntax error, or a number too large for a double).
nlohmann::json LoadJsonFile(const std::string& path);

/// Runs `read`, a reader of the YAML of `file`; a yaml-cpp exception it lets through (a scalar subscripted,
/// a map converted to a number, ...) is thrown again as vsrrt::Error naming the file and the line and
/// column of the node: bad input is never an internal error. Readers name the field themselves where they
/// can; this is the net under them.
template <typename F>
auto WithYamlErrors(const std::string& file, F&& read) -> decltype(read());

/// Throws vsrrt::Error "'FILE' line L, column C: what yaml-cpp said" for a yaml-cpp exception met while
/// reading `file` (WithYamlErrors, or a reader's own catch).
[[noreturn]] void ThrowYamlError(const std::string& file, const YAML::Exception& e);

/// Creates a folder (and its parents). @throws vsrrt::Error naming it when that fails.
void MakeDirectories(const std::string& path);

/// Where models/ and scenes/ live: $VSRRT_DATA_DIR if set, else the source tree this was built from.
std::string DataDir();

/// Resolves a path: absolute or existing relative to the working folder as is, else under DataDir().
std::string ResolveDataPath(const std::string& path);

/// Reads `node[key]` as T; `context` names the file and parent field in the error message.
/// @throws vsrrt::Error "FILE: field 'a.b' ..." when missing or of the wrong type, or when `node` is not a map.
template <typename T>
T ReadField(const YAML::Node& node, const std::string& key, const std::string& context);

/// As ReadField, but returns `fallback` when the key is absent (or `node` is absent or null).
template <typename F>
auto WithYamlErrors(const std::string& file, F&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    ThrowYamlError(file, e);
  }
}

template <typename T>
T ReadFieldOr(const YAML::Node& node, const std::string& key, const std::string& context, const T& fallback);

/// Checks that `node` (absent or null: nothing to check) is a map whose keys are all in `known`: a typo
/// must not silently keep a default.
/// @throws vsrrt::Error "`context`: unknown field 'x' (known: a, b, c)" or "`context`: must be a map of fields".
void CheckFields(const YAML::Node& node, const std::set<std::string>& known, const std::string& context);

/// A parameter section read over defaults: `defaults` (a JSON object, e.g. a params struct's ToJson)
/// as YAML with the fields of `overrides` put on top, so fields the file does not give keep the
/// defaults of the caller rather than those of the struct.
/// @throws vsrrt::Error "`context` must be a map" when overrides is not a map.
YAML::Node OverlayYaml(const nlohmann::json& defaults, const YAML::Node& overrides, const std::string& context);

/// `overrides` merged into a copy of `base`, map keys recursively; any other value (a list, a scalar)
/// of overrides replaces base's. Either may be null or absent.
YAML::Node MergeYaml(const YAML::Node& base, const YAML::Node& overrides);

/// Reads a 3-vector from a YAML sequence of 3 finite numbers.
Vector3 ReadVector3(const YAML::Node& node, const std::string& key, const std::string& context);

/// JSON [x, y, z].
nlohmann::json ToJson(const Vector3& v);

/// JSON {"position": [..], "quaternion_wxyz": [..], "rpy": [..]} of a pose.
nlohmann::json ToJson(const Pose& X);

// ---- implementation of the templates ----
template <typename T>
T ReadField(const YAML::Node& node, const std::string& key, const std::string& context) {
  if (!node.IsMap()) throw Error(context + ": expected a map with field '" + key + "', got '" + YAML::Dump(node) + "'");
  const YAML::Node child = node[key];
  if (!child) throw Error(context + ": missing field '" + key + "'");
  try {
    return child.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(context + ": field '" + key + "' has an invalid value '" + YAML::Dump(child) + "'");
  }
}

template <typename T>
T ReadFieldOr(const YAML::Node& node, const std::string& key, const std::string& context, const T& fallback) {
  if (!node || node.IsNull()) return fallback;
  if (node.IsMap() && !node[key]) return fallback;
  return ReadField<T>(node, key, context);
}

}  // namespace vsrrt
