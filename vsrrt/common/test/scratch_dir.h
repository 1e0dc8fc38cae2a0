#pragma once
// A fresh folder for the running test, under the system's temporary directory (never the source or build tree).

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace vsrrt::test {

/// $TMPDIR/vsrrt_<suite>_<test>_<pid>, emptied and created: one per test, since ctest runs tests in parallel processes.
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("vsrrt_") + info->test_suite_name() + "_" + info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace vsrrt::test
