#pragma once
// Resource URIs of robot descriptions resolved the way ROS resolves them: `package://NAME/REST` is
// DIR/NAME/REST for the first DIR of a search path where that file exists (the paths given, then
// $ROS_PACKAGE_PATH); `file:///abs` is /abs; other relative paths are against the referring file's folder.

#include <optional>
#include <string>
#include <vector>

namespace vsrrt {

/// Where `package://` URIs are looked up: `paths` first, then $ROS_PACKAGE_PATH (colon-separated) when
/// `use_ros_package_path`.
struct PackageSearchPath {
  std::vector<std::string> paths;
  bool use_ros_package_path = true;
  /// The folders searched, in order.
  std::vector<std::string> Folders() const;
};

/// The file a URI names, or nullopt when none exists; `*tried` (when given) lists the candidates looked at.
/// @param base_dir folder of the file that holds the URI (for relative paths).
std::optional<std::string> ResolveResourceUri(const std::string& uri, const std::string& base_dir,
                                              const PackageSearchPath& search, std::vector<std::string>* tried = nullptr);

/// As ResolveResourceUri. @throws vsrrt::Error "`what`: cannot resolve 'package://...' (looked in: ...)"
/// when no file exists.
std::string ResolveResourceUriOrThrow(const std::string& uri, const std::string& base_dir,
                                      const PackageSearchPath& search, const std::string& what);

}  // namespace vsrrt
