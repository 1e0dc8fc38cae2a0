#pragma once
// Test helpers for the recorded data in ../shared/data (tests skip when it is missing): file paths and a
// ROS-style package folder for MoveIt's test Panda.

#include <filesystem>
#include <string>

namespace vsrrt::test {

/// A recorded file under ../shared/data, or "" when the shared data folder is missing.
inline std::string SharedData(const std::string& relative) {
  const std::string path = std::string(VSRRT_SHARED_DATA_DIR) + "/" + relative;
  return std::filesystem::exists(path) ? path : std::string();
}

/// A package search folder holding moveit_resources_panda_description as a link to the recorded Panda
/// (made once under the test's working folder), or "" when the shared data folder is missing.
inline std::string PandaPackagePath() {
  const std::string panda = SharedData("panda");
  if (panda.empty()) return "";
  const std::filesystem::path dir = std::filesystem::absolute("test_ros_packages");
  const std::filesystem::path link = dir / "moveit_resources_panda_description";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::exists(link)) std::filesystem::create_directory_symlink(panda, link, ec);
  return dir.string();
}

}  // namespace vsrrt::test
