#include "vsrrt/common/test/expect_error.h"
#include "vsrrt/pipeline/robot_config.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/test/shared_data.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;

using test::Thrown;

// A copy of configs/robots/baxter.yaml with one line replaced, in a folder of the test's own, its paths
// made absolute so that it still finds the URDF and scene.
std::string BaxterConfigWith(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadTextFile(DataDir() + "/configs/robots/baxter.yaml");
  const auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = text.find(a);
    if (at != std::string::npos) text.replace(at, a.size(), b);
  };
  replace("../../models", DataDir() + "/models");
  replace("../../models", DataDir() + "/models");
  replace("../../scenes", DataDir() + "/scenes");
  if (!from.empty()) replace(from, to);
  const fs::path dir = fs::absolute("robot_config_test");
  fs::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

TEST(RobotConfigTest, BaxterIsTheDefault) {
  const RobotConfig c = LoadRobotConfig(DefaultRobotConfigPath());
  EXPECT_EQ(c.name, "baxter");
  EXPECT_EQ(c.planning_group, "left_arm");
  EXPECT_EQ(c.wrist_camera.link, "left_hand_camera");
  EXPECT_EQ(c.wrist_camera.intrinsics.width, 640);
  EXPECT_TRUE(c.description.added_links.empty());
  const RobotDescription d = LoadRobotConfigDescription(c);
  EXPECT_TRUE(d.has_srdf());
  EXPECT_EQ(d.model->num_movable(), 14);
  // The default scene with the robot placed in it; seeds draw on it.
  const Scene scene = RobotDefaultScene(c);
  EXPECT_EQ(scene.robot.arm_chain_tip, "left_hand_camera");
  EXPECT_EQ(scene.name, "tabletop");
  EXPECT_EQ(scene.objects.size(), 5u);
  EXPECT_EQ(c.mission["perception"]["self_filter"]["arms"].size(), 2u);
  EXPECT_EQ(ToJson(c)["planning_group"], "left_arm");
}

TEST(RobotConfigTest, ThePandaWithAMountedCamera) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  const RobotConfig c = LoadRobotConfig(DataDir() + "/configs/robots/panda.yaml", {test::PandaPackagePath()});
  ASSERT_EQ(c.description.added_links.size(), 1u);
  EXPECT_EQ(c.description.added_links[0].parent, "panda_hand");
  const RobotDescription d = LoadRobotConfigDescription(c);
  const KinematicChain chain(*d.model, c.arm_base_link, c.wrist_camera.link);
  EXPECT_EQ(chain.num_joints(), 7);
  const Scene scene = RobotDefaultScene(c);
  EXPECT_EQ(scene.robot.urdf, c.description.urdf);
  ASSERT_FALSE(scene.robot.added_links.empty());
  EXPECT_NEAR(scene.table.top_z(), 0.0, 1e-12);
}

TEST(RobotConfigTest, BadFieldsAreNamedWithTheFile) {
  const auto error = [&](const std::string& name, const std::string& from, const std::string& to) {
    const std::string path = BaxterConfigWith(name, from, to);
    return Thrown([&] { LoadRobotConfigDescription(LoadRobotConfig(path)); });
  };
  const std::string camera = error("camera", "link: left_hand_camera", "link: left_eye");
  EXPECT_NE(camera.find("camera.yaml"), std::string::npos) << camera;
  EXPECT_NE(camera.find("wrist_camera.link"), std::string::npos) << camera;
  EXPECT_NE(camera.find("left_eye"), std::string::npos) << camera;
  const std::string group = error("group", "planning_group: left_arm", "planning_group: right_arm");
  EXPECT_NE(group.find("planning_group"), std::string::npos) << group;
  EXPECT_NE(group.find("left_s0"), std::string::npos) << group;  // right_arm does not move the left camera
  const std::string unknown_group = error("unknown_group", "planning_group: left_arm", "planning_group: legs");
  EXPECT_NE(unknown_group.find("legs"), std::string::npos) << unknown_group;
  const std::string arm = error("arm", "{base_link: base, tip_link: right_hand}", "{base_link: base, tip_link: right_claw}");
  EXPECT_NE(arm.find("right_claw"), std::string::npos) << arm;
  EXPECT_NE(arm.find("self_filter"), std::string::npos) << arm;
  const std::string typo = error("typo", "planning_group:", "planing_group:");
  EXPECT_NE(typo.find("planing_group"), std::string::npos) << typo;
  const std::string urdf = error("urdf", "models/baxter/baxter.urdf", "models/baxter/missing.urdf");
  EXPECT_NE(urdf.find("missing.urdf"), std::string::npos) << urdf;
  const std::string package = error("package", "urdf: " + DataDir() + "/models/baxter/baxter.urdf",
                                    "urdf: package://nowhere/baxter.urdf");
  EXPECT_NE(package.find("package://nowhere/baxter.urdf"), std::string::npos) << package;
  const std::string scene = Thrown([&] { RobotDefaultScene(LoadRobotConfig(BaxterConfigWith("scene", "tabletop.yaml", "none.yaml"))); });
  EXPECT_NE(scene.find("none.yaml"), std::string::npos) << scene;
  // Empty names (the fuzz finding: `planning_group: !!str` then a comment loaded as a config with no group).
  const std::string no_group = error("no_group", "planning_group: left_arm", "planning_group: !!str");
  EXPECT_NE(no_group.find("no_group.yaml: field 'planning_group' is empty"), std::string::npos) << no_group;
  const std::string no_link = error("no_link", "link: left_hand_camera", "link: ''");
  EXPECT_NE(no_link.find("wrist_camera: field 'link' is empty"), std::string::npos) << no_link;
}

}  // namespace
}  // namespace vsrrt
