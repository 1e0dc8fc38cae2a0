#include "vsrrt/robot/resource_uri.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace fs = std::filesystem;

namespace {

bool IsFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

std::vector<std::string> PackageSearchPath::Folders() const {
  std::vector<std::string> folders = paths;
  if (use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::stringstream ss(env);
      for (std::string item; std::getline(ss, item, ':');)
        if (!item.empty()) folders.push_back(item);
    }
  }
  return folders;
}

std::optional<std::string> ResolveResourceUri(const std::string& uri, const std::string& base_dir,
                                              const PackageSearchPath& search, std::vector<std::string>* tried) {
  const auto note = [&](const fs::path& p) {
    if (tried) tried->push_back(p.string());
  };
  static const std::string kPackage = "package://", kFile = "file://";
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const auto slash = rest.find('/');
    if (slash == 0 || slash == std::string::npos || slash + 1 == rest.size()) return std::nullopt;
    for (const std::string& folder : search.Folders()) {
      const fs::path candidate = fs::path(folder) / rest;
      note(candidate);
      if (IsFile(candidate)) return candidate.lexically_normal().string();
    }
    return std::nullopt;
  }
  std::string path = uri;
  if (path.rfind(kFile, 0) == 0) path = path.substr(kFile.size());
  if (path.empty()) return std::nullopt;
  fs::path p(path);
  if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
  note(p);
  if (IsFile(p)) return p.lexically_normal().string();
  return std::nullopt;
}

std::string ResolveResourceUriOrThrow(const std::string& uri, const std::string& base_dir,
                                      const PackageSearchPath& search, const std::string& what) {
  std::vector<std::string> tried;
  if (auto path = ResolveResourceUri(uri, base_dir, search, &tried)) return *path;
  std::string looked;
  for (const std::string& t : tried) looked += (looked.empty() ? "" : ", ") + t;
  if (uri.rfind("package://", 0) == 0 && tried.empty())
    Throw("{}: cannot resolve '{}': no package search path (give --package-path DIR or set ROS_PACKAGE_PATH)", what,
          uri);
  Throw("{}: cannot resolve '{}' (looked for: {})", what, uri, looked.empty() ? "nothing" : looked);
}

}  // namespace vsrrt
