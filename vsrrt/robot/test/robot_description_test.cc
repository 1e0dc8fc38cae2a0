#include "vsrrt/common/test/expect_error.h"
#include "vsrrt/robot/robot_description.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/scratch_dir.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;

using test::Thrown;

RobotDescriptionSource Panda() {
  RobotDescriptionSource s;
  s.urdf = "package://moveit_resources_panda_description/panda.urdf";
  s.srdf = "package://moveit_resources_panda_description/panda.srdf";
  s.package_path.paths = {test::PandaPackagePath()};
  s.package_path.use_ros_package_path = false;
  return s;
}

TEST(RobotDescriptionTest, PandaFromPackageUris) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  const RobotDescription d = LoadRobotDescription(Panda());
  const RobotModel& m = *d.model;
  EXPECT_EQ(m.name(), "panda");
  EXPECT_EQ(m.num_movable(), 9);  // 7 arm joints and the two prismatic fingers
  EXPECT_EQ(m.joints()[m.JointIndex("panda_finger_joint1")].type, JointType::kPrismatic);
  EXPECT_EQ(m.joints()[m.JointIndex("panda_finger_joint2")].mimic_joint, "panda_finger_joint1");
  int meshes = 0;
  for (const Link& link : m.links()) {
    for (const Shape& s : link.collision) {
      ASSERT_EQ(s.type, ShapeType::kMesh) << link.name;
      ASSERT_TRUE(s.mesh) << link.name;
      EXPECT_FALSE(s.mesh->triangles.empty()) << link.name;
      EXPECT_TRUE(fs::exists(s.mesh_file)) << s.mesh_file;
      EXPECT_EQ(s.mesh_uri.rfind("package://moveit_resources_panda_description/meshes/collision/", 0), 0u) << s.mesh_uri;
      ++meshes;
    }
    // The visual DAE files are not in the recorded data: recorded, unresolved, not loaded.
    for (const Shape& v : link.visual) {
      EXPECT_EQ(v.type, ShapeType::kMesh);
      EXPECT_FALSE(v.mesh);
      EXPECT_TRUE(v.mesh_file.empty()) << v.mesh_file;
    }
  }
  EXPECT_EQ(meshes, 11);
  EXPECT_TRUE(d.has_srdf());
  // A prismatic joint translates its child along the axis.
  VectorX q = VectorX::Zero(m.num_movable());
  const Vector3 closed = m.LinkPose(q, "panda_leftfinger").translation();
  q[m.movable_index(m.JointIndex("panda_finger_joint1"))] = 0.03;
  const Pose X_hand = m.LinkPose(q, "panda_hand");
  EXPECT_NEAR((m.LinkPose(q, "panda_leftfinger").translation() - closed - X_hand.linear() * Vector3(0, 0.03, 0)).norm(),
              0.0, 1e-12);
  EXPECT_TRUE(m.LinkPoses(q)[m.LinkIndex("panda_leftfinger")].isApprox(m.LinkPose(q, "panda_leftfinger"), 1e-12));
  // Chains hold revolute joints only.
  EXPECT_NE(Thrown([&] { KinematicChain(m, "panda_link0", "panda_leftfinger"); }).find("prismatic"), std::string::npos);
}

TEST(RobotDescriptionTest, AddedLinksAndTheUrdfRoundTrip) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  RobotDescriptionSource s = Panda();
  s.added_links.push_back({"camera", "panda_hand", MakePose(Vector3(0.07, 0, 0.06), Vector3(0, 0, 0.3))});
  const RobotDescription d = LoadRobotDescription(s);
  const RobotModel& m = *d.model;
  const VectorX q = VectorX::Constant(m.num_movable(), 0.02);
  EXPECT_TRUE(m.LinkPose(q, "camera").isApprox(m.LinkPose(q, "panda_hand") * s.added_links[0].X_PL, 1e-12));
  const KinematicChain chain(m, "panda_link0", "camera");
  EXPECT_EQ(chain.num_joints(), 7);
  // ToUrdf writes meshes by their resolved files: the text loads back to the same model.
  const RobotModel again = RobotModel::FromUrdfString(m.ToUrdf(), "regenerated");
  ASSERT_EQ(again.links().size(), m.links().size());
  for (std::size_t l = 0; l < m.links().size(); ++l) {
    ASSERT_EQ(again.links()[l].collision.size(), m.links()[l].collision.size());
    for (std::size_t i = 0; i < m.links()[l].collision.size(); ++i)
      EXPECT_EQ(again.links()[l].collision[i].mesh->vertices.size(), m.links()[l].collision[i].mesh->vertices.size());
  }
  EXPECT_TRUE(again.LinkPose(q, "camera").isApprox(m.LinkPose(q, "camera"), 1e-12));
  EXPECT_EQ(again.joints()[again.JointIndex("panda_finger_joint2")].mimic_joint, "panda_finger_joint1");
  s.added_links.push_back({"camera", "panda_hand", Pose::Identity()});
  EXPECT_NE(Thrown([&] { LoadRobotDescription(s); }).find("camera"), std::string::npos);
}

TEST(RobotDescriptionTest, MissingMeshesAndPackagesAreNamed) {
  const fs::path dir = vsrrt::test::ScratchDir();
  const auto urdf = [&](const std::string& name, const std::string& mesh) {
    std::ofstream(dir / name) << R"(<robot name="r"><link name="base"><collision><geometry><mesh filename=")" << mesh
                              << R"("/></geometry></collision></link></robot>)";
    return (dir / name).string();
  };
  const std::string missing = Thrown([&] { RobotModel::FromUrdfFile(urdf("missing.urdf", "meshes/none.stl")); });
  EXPECT_NE(missing.find("missing.urdf"), std::string::npos) << missing;
  EXPECT_NE(missing.find("link 'base'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("meshes/none.stl"), std::string::npos) << missing;
  const std::string package = Thrown([&] {
    UrdfOptions o;
    o.package_path.use_ros_package_path = false;
    RobotModel::FromUrdfFile(urdf("package.urdf", "package://nowhere/m.stl"), o);
  });
  EXPECT_NE(package.find("package://nowhere/m.stl"), std::string::npos) << package;
  EXPECT_NE(package.find("--package-path"), std::string::npos) << package;
  std::ofstream(dir / "empty.obj") << "v 0 0 0\n";
  const std::string empty = Thrown([&] { RobotModel::FromUrdfFile(urdf("empty.urdf", "empty.obj")); });
  EXPECT_NE(empty.find("empty.obj"), std::string::npos) << empty;
  EXPECT_NE(empty.find("link 'base'"), std::string::npos) << empty;
  // A visual mesh that is not there is no error: only rendering would use it.
  std::ofstream(dir / "visual.urdf")
      << R"(<robot name="r"><link name="base"><visual><geometry><mesh filename="gone.dae"/></geometry></visual></link></robot>)";
  const RobotModel visual = RobotModel::FromUrdfFile((dir / "visual.urdf").string());
  ASSERT_EQ(visual.links()[0].visual.size(), 1u);
  EXPECT_TRUE(visual.links()[0].visual[0].mesh_file.empty());
  EXPECT_EQ(visual.links()[0].visual[0].mesh_uri, "gone.dae");
}

TEST(RobotDescriptionTest, SrdfNamingWhatTheUrdfLacksIsBadInput) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  const fs::path dir = vsrrt::test::ScratchDir();
  std::ofstream(dir / "bad.srdf") << R"(<robot name="panda"><group name="arm"><chain base_link="panda_link0" tip_link="tool0"/></group></robot>)";
  RobotDescriptionSource s = Panda();
  s.srdf = (dir / "bad.srdf").string();
  const std::string what = Thrown([&] { LoadRobotDescription(s); });
  EXPECT_NE(what.find("bad.srdf"), std::string::npos) << what;
  EXPECT_NE(what.find("tool0"), std::string::npos) << what;
}

}  // namespace
}  // namespace vsrrt
