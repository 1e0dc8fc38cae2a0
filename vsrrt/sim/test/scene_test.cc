#include "vsrrt/sim/scene.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  WriteFileAtomic(path, text);
  return path;
}

// The message must name the file, the field and the value.
void ExpectErrorNaming(const std::string& yaml, const std::vector<std::string>& words) {
  const std::string path = WriteTemp("vsrrt_scene_bad.yaml", yaml);
  try {
    LoadScene(path);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vsrrt_scene_bad.yaml"), std::string::npos) << what;
    for (const auto& w : words) EXPECT_NE(what.find(w), std::string::npos) << "'" << w << "' not in: " << what;
  }
}

TEST(SceneTest, DefaultSceneLoadsWithThePapersSetup) {
  const Scene scene = LoadScene(DefaultScenePath());
  EXPECT_EQ(scene.name, "tabletop");
  EXPECT_GE(scene.objects.size(), 3u);
  EXPECT_EQ(scene.target, "target_box");
  EXPECT_NEAR(scene.table.top_z(), -0.19, 1e-12);
  EXPECT_EQ(scene.depth_camera.intrinsics.width, 640);
  EXPECT_EQ(scene.depth_camera.intrinsics.height, 480);
  EXPECT_NEAR(scene.depth_camera.intrinsics.horizontal_fov() * 180 / M_PI, 58, 1e-9);
  EXPECT_EQ(scene.wrist_camera.intrinsics.width, 640);
  EXPECT_EQ(scene.wrist_camera.intrinsics.height, 400);
  EXPECT_NEAR(scene.wrist_camera.intrinsics.fx, 404, 1e-12);
  EXPECT_EQ(scene.robot.initial_q.size(), 14u);
  // Objects stand on the table.
  for (const auto& o : scene.objects)
    EXPECT_NEAR(o.X_WO.translation().z() - o.size.z() / 2, scene.table.top_z(), 1e-12) << o.name;
  // The depth camera looks at the table: its optical axis points down towards it.
  const Vector3 z = scene.depth_camera.X_WC.linear().col(2);
  EXPECT_LT(z.z(), -0.2);
  EXPECT_TRUE(IsValidPose(scene.depth_camera.X_WC));
  // The goal camera looks straight down at the target from 0.30 m above its top.
  const auto& target = scene.objects[1];
  ASSERT_EQ(target.name, "target_box");
  EXPECT_NEAR(scene.goal_X_WC.translation().z(), scene.table.top_z() + target.size.z() + 0.30, 1e-12);
  EXPECT_TRUE(scene.goal_X_WC.linear().col(2).isApprox(Vector3(0, 0, -1), 1e-12));
}

TEST(SceneTest, MissingFileIsNamed) {
  try {
    LoadScene("/no/such/scene.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/scene.yaml"), std::string::npos);
  }
}

TEST(SceneTest, BadFieldsAreNamedWithTheirValues) {
  ExpectErrorNaming("objects:\n  - {name: a, shape: pyramid, position: [0.7, 0]}\n", {"objects[0]", "shape", "pyramid"});
  ExpectErrorNaming("objects:\n  - {name: a, shape: box, size: [0.1, -2, 0.1], position: [0.7, 0]}\n",
                    {"objects[0]", "size", "-2"});
  ExpectErrorNaming("tabel: {}\n", {"tabel"});
  ExpectErrorNaming("depth_camera: {hfov_deg: 400}\n", {"hfov_deg", "400"});
  ExpectErrorNaming("objects:\n  - {name: a, size: [0.1, 0.1, 0.1], position: [0.7, 0]}\ntarget: b\n", {"target", "b"});
  ExpectErrorNaming("objects:\n  - {name: a, size: [0.1, 0.1, 0.1], position: [0.7, .nan]}\n", {"position"});
  ExpectErrorNaming("robot: {initial_q: {left_s0: abc}}\n", {"left_s0", "abc"});
  ExpectErrorNaming("depth_camera: {position: [1, 0, 0.5], look_at: [1, 0, 0.5]}\n", {"look_at", "coincide"});
  ExpectErrorNaming("a: [1, 2\n", {"line"});
}

TEST(SceneTest, ExplicitGoalAndCalibrationErrorAreRead) {
  const std::string path = WriteTemp("vsrrt_scene_ok.yaml",
                                     "goal: {position: [0.6, 0.2, 0.1], rpy_deg: [180, 0, 90]}\n"
                                     "depth_camera: {calibration_error: {translation_mm: [5, 0, 0]}}\n");
  const Scene scene = LoadScene(path);
  EXPECT_TRUE(scene.goal_X_WC.translation().isApprox(Vector3(0.6, 0.2, 0.1)));
  EXPECT_NEAR(scene.depth_camera.calibration_error.translation().x(), 0.005, 1e-12);
  EXPECT_TRUE(scene.objects.empty());
}

}  // namespace
}  // namespace vsrrt
