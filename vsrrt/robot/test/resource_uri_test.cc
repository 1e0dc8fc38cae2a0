#include "vsrrt/robot/resource_uri.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/scratch_dir.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;

// Two package folders, both holding package "pkg"; only the second has meshes/b.stl.
class ResourceUriTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest runs them in parallel processes.
    root_ = vsrrt::test::ScratchDir();
    for (const char* dir : {"first/pkg/meshes", "second/pkg/meshes", "robot/meshes"}) fs::create_directories(root_ / dir);
    Touch("first/pkg/meshes/a.stl");
    Touch("second/pkg/meshes/a.stl");
    Touch("second/pkg/meshes/b.stl");
    Touch("robot/meshes/c.stl");
    unsetenv("ROS_PACKAGE_PATH");
  }
  void Touch(const std::string& relative) { std::ofstream(root_ / relative) << "x"; }
  fs::path root_;
};

TEST_F(ResourceUriTest, PackageUrisTakeTheFirstFolderWhereTheFileIs) {
  PackageSearchPath search;
  search.paths = {(root_ / "first").string(), (root_ / "second").string()};
  EXPECT_EQ(ResolveResourceUri("package://pkg/meshes/a.stl", "", search), (root_ / "first/pkg/meshes/a.stl").string());
  EXPECT_EQ(ResolveResourceUri("package://pkg/meshes/b.stl", "", search), (root_ / "second/pkg/meshes/b.stl").string());
  std::vector<std::string> tried;
  EXPECT_FALSE(ResolveResourceUri("package://pkg/meshes/z.stl", "", search, &tried));
  EXPECT_EQ(tried.size(), 2u);
  EXPECT_FALSE(ResolveResourceUri("package://pkg", "", search));
}

TEST_F(ResourceUriTest, RosPackagePathComesAfterTheGivenFolders) {
  setenv("ROS_PACKAGE_PATH", (root_ / "second").string().c_str(), 1);
  PackageSearchPath search;
  EXPECT_EQ(ResolveResourceUri("package://pkg/meshes/b.stl", "", search), (root_ / "second/pkg/meshes/b.stl").string());
  search.use_ros_package_path = false;
  EXPECT_FALSE(ResolveResourceUri("package://pkg/meshes/b.stl", "", search));
  unsetenv("ROS_PACKAGE_PATH");
}

TEST_F(ResourceUriTest, RelativePathsAreAgainstTheReferringFile) {
  const PackageSearchPath none;
  EXPECT_EQ(ResolveResourceUri("meshes/c.stl", (root_ / "robot").string(), none), (root_ / "robot/meshes/c.stl").string());
  EXPECT_EQ(ResolveResourceUri("file://" + (root_ / "robot/meshes/c.stl").string(), "/elsewhere", none),
            (root_ / "robot/meshes/c.stl").string());
  EXPECT_FALSE(ResolveResourceUri("meshes/c.stl", (root_ / "first").string(), none));
}

TEST_F(ResourceUriTest, UnresolvedUrisNameTheUriAndWhereTheyWereLookedFor) {
  PackageSearchPath search;
  search.paths = {(root_ / "first").string()};
  try {
    ResolveResourceUriOrThrow("package://pkg/meshes/z.stl", "", search, "link 'hand'");
    FAIL();
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link 'hand'"), std::string::npos) << what;
    EXPECT_NE(what.find("package://pkg/meshes/z.stl"), std::string::npos) << what;
    EXPECT_NE(what.find("first/pkg/meshes/z.stl"), std::string::npos) << what;
  }
  try {
    ResolveResourceUriOrThrow("package://pkg/meshes/a.stl", "", PackageSearchPath{{}, false}, "link 'hand'");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--package-path"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
