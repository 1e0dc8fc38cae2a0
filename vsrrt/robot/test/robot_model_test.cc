#include "vsrrt/robot/robot_model.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

using test::Baxter;

Pose FromUrdf(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).toRotationMatrix();
  X.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return X;
}

std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

const char* kArmJoints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};

TEST(RobotModelTest, BaxterHasFourteenArmJointsAndTheNamedFrames) {
  const RobotModel& model = Baxter();
  EXPECT_EQ(model.name(), "baxter");
  EXPECT_EQ(model.links()[0].name, "base");
  ASSERT_EQ(model.num_movable(), 14);
  std::vector<std::string> expected;
  for (const char* side : {"left", "right"})
    for (const char* j : kArmJoints) expected.push_back(std::string(side) + "_" + j);
  EXPECT_EQ(model.movable_joint_names(), expected);
  for (const char* link : {"torso", "pedestal", "head", "screen", "display", "left_hand", "right_hand",
                           "left_hand_camera", "right_hand_camera", "left_gripper", "right_gripper",
                           "left_gripper_base", "l_gripper_l_finger", "r_gripper_r_finger",
                           "left_upper_elbow_visual", "right_upper_forearm_visual"})
    EXPECT_TRUE(model.FindLink(link).has_value()) << link;
  EXPECT_EQ(model.joints()[model.JointIndex("head_pan")].type, JointType::kFixed);
  // Each link's parent joint and child joints point back at it.
  for (int l = 1; l < static_cast<int>(model.links().size()); ++l) {
    const int j = model.links()[l].parent_joint;
    ASSERT_GE(j, 0) << model.links()[l].name;
    EXPECT_EQ(model.joints()[j].child_link, l);
  }
}

TEST(RobotModelTest, EveryLinkWithGeometryHasMatchingVisualsAndAnInertial) {
  for (const Link& link : Baxter().links()) {
    EXPECT_EQ(link.collision.size(), link.visual.size()) << link.name;
    if (link.collision.empty()) continue;
    EXPECT_GT(link.mass, 0) << link.name;
    EXPECT_TRUE((link.inertia_diag.array() > 0).all()) << link.name;
    for (size_t i = 0; i < link.collision.size(); ++i) {
      EXPECT_EQ(link.collision[i].type, link.visual[i].type) << link.name;
      EXPECT_TRUE(link.collision[i].size.isApprox(link.visual[i].size)) << link.name;
      EXPECT_TRUE((link.collision[i].size.array() >= 0).all()) << link.name;
      EXPECT_LT(link.visual[i].rgba.head<3>().sum(), 2.5) << link.name << " has its material colour";
    }
  }
  // The arm is Baxter red; the reference's cylinders are kept.
  const Link& shoulder = Baxter().links()[Baxter().LinkIndex("left_upper_shoulder")];
  ASSERT_EQ(shoulder.collision.size(), 1u);
  EXPECT_EQ(shoulder.collision[0].type, ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(shoulder.collision[0].size.x(), 0.06);
  EXPECT_DOUBLE_EQ(shoulder.collision[0].size.y(), 0.2722);
  EXPECT_GT(shoulder.visual[0].rgba[0], 2 * shoulder.visual[0].rgba[1]);
}

TEST(RobotModelTest, PedestalReachesTheFloorAndTheTorsoStandsAboveTheBase) {
  const RobotModel& model = Baxter();
  const std::vector<Pose> poses = model.LinkPoses(VectorX::Zero(14));
  double lowest = 1e9;
  for (const Shape& s : model.links()[model.LinkIndex("pedestal")].collision) {
    const double z = (poses[model.LinkIndex("pedestal")] * s.X_LS).translation().z();
    const double half = s.type == ShapeType::kBox ? s.size.z() / 2 : s.size.y() / 2;
    lowest = std::min(lowest, z - half);
  }
  EXPECT_NEAR(lowest, -0.93, 1e-12);
  const Shape& torso = model.links()[model.LinkIndex("torso")].collision.at(0);
  EXPECT_EQ(torso.type, ShapeType::kBox);
  EXPECT_NEAR(torso.X_LS.translation().x(), 0, 1e-12);
  EXPECT_NEAR(torso.X_LS.translation().y(), 0, 1e-12);
  EXPECT_GT(torso.X_LS.translation().z(), 0);
  const Shape& head = model.links()[model.LinkIndex("head")].collision.at(0);
  EXPECT_EQ(head.type, ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(head.size.x(), 0.22);
}

TEST(RobotModelTest, HandCameraIsTheOpticalFrameOnTheHand) {
  const RobotModel& model = Baxter();
  for (const char* side : {"left", "right"}) {
    const Joint& joint = model.joints()[model.JointIndex(std::string(side) + "_hand_camera")];
    EXPECT_EQ(model.links()[joint.parent_link].name, std::string(side) + "_hand");
    EXPECT_TRUE(joint.origin.translation().isApprox(Vector3(0.03825, 0.012, 0.015355), 1e-12));
    const Eigen::Matrix3d R = joint.origin.linear();  // columns: camera axes in the hand frame
    EXPECT_TRUE(R.col(2).isApprox(Vector3::UnitZ(), 1e-12)) << "z forward along the hand's z";
    EXPECT_TRUE(R.col(0).isApprox(-Vector3::UnitY(), 1e-12));
    EXPECT_TRUE(R.col(1).isApprox(Vector3::UnitX(), 1e-12));
  }
}

TEST(RobotModelTest, JointsMatchTheReferenceUrdf) {
  const std::string path = test::ReferenceUrdfPath();
  if (path.empty()) GTEST_SKIP() << "reference URDF not found under " << VSRRT_SHARED_DATA_DIR << "/baxter";
  const urdf::ModelInterfaceSharedPtr reference = urdf::parseURDFFile(path);
  ASSERT_TRUE(reference) << path;
  const RobotModel& model = Baxter();
  int revolute = 0;
  for (const auto& [name, ref] : reference->joints_) {
    // The reference's gripper finger chain is restructured here; everything else must be there.
    if (name.rfind("l_gripper", 0) == 0 || name.rfind("r_gripper", 0) == 0 || name.find("collision") != std::string::npos ||
        name == "pedestal_2_joint")
      continue;
    const auto j = model.FindJoint(name);
    ASSERT_TRUE(j.has_value()) << name;
    const Joint& joint = model.joints()[*j];
    EXPECT_EQ(model.links()[joint.parent_link].name, ref->parent_link_name) << name;
    EXPECT_EQ(model.links()[joint.child_link].name, ref->child_link_name) << name;
    EXPECT_TRUE(joint.origin.isApprox(FromUrdf(ref->parent_to_joint_origin_transform), 1e-12)) << name;
    if (ref->type != urdf::Joint::REVOLUTE) {
      EXPECT_EQ(joint.type, JointType::kFixed) << name;
      continue;
    }
    ++revolute;
    ASSERT_EQ(joint.type, JointType::kRevolute) << name;
    EXPECT_TRUE(joint.axis.isApprox(Vector3(ref->axis.x, ref->axis.y, ref->axis.z))) << name;
    EXPECT_EQ(joint.lower, ref->limits->lower) << name;
    EXPECT_EQ(joint.upper, ref->limits->upper) << name;
    EXPECT_EQ(joint.velocity, ref->limits->velocity) << name;
    EXPECT_EQ(joint.effort, ref->limits->effort) << name;
  }
  EXPECT_EQ(revolute, 14);
  // A few by value, as a person reads them in the reference.
  const Joint& e1 = model.joints()[model.JointIndex("left_e1")];
  EXPECT_EQ(e1.lower, -0.05);
  EXPECT_EQ(e1.upper, 2.618);
  const Joint& s0 = model.joints()[model.JointIndex("right_s0")];
  EXPECT_EQ(s0.upper, 1.70167993878);
  EXPECT_EQ(s0.velocity, 1.5);
  EXPECT_EQ(model.joints()[model.JointIndex("left_w2")].effort, 15.0);

  // The arm links' collision cylinders and masses are the reference's.
  for (const char* side : {"left", "right"}) {
    for (const char* part : {"upper_shoulder", "lower_shoulder", "upper_elbow", "upper_elbow_visual", "lower_elbow",
                             "upper_forearm", "upper_forearm_visual", "lower_forearm", "wrist", "hand"}) {
      const std::string name = std::string(side) + "_" + part;
      const urdf::LinkConstSharedPtr ref = reference->getLink(name);
      ASSERT_TRUE(ref) << name;
      const Link& link = model.links()[model.LinkIndex(name)];
      ASSERT_EQ(link.collision.size(), 1u) << name;
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*ref->collision->geometry);
      EXPECT_EQ(link.collision[0].size.x(), cylinder.radius) << name;
      EXPECT_EQ(link.collision[0].size.y(), cylinder.length) << name;
      EXPECT_TRUE(link.collision[0].X_LS.isApprox(FromUrdf(ref->collision->origin), 1e-12)) << name;
      EXPECT_EQ(link.mass, ref->inertial->mass) << name;
    }
  }
}

TEST(RobotModelTest, LinkPosesAgreeWithLinkPoseAndChains) {
  const RobotModel& model = Baxter();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  VectorX q(14);
  for (int i = 0; i < 14; ++i) q[i] = u(rng);
  const std::vector<Pose> poses = model.LinkPoses(q);
  ASSERT_EQ(poses.size(), model.links().size());
  EXPECT_TRUE(poses[0].isApprox(Pose::Identity()));
  for (const char* link : {"left_hand_camera", "right_gripper", "display", "pedestal"})
    EXPECT_TRUE(poses[model.LinkIndex(link)].isApprox(model.LinkPose(q, link), 1e-12)) << link;
  const KinematicChain right(model, "base", "right_hand_camera");
  EXPECT_TRUE(poses[model.LinkIndex("right_hand_camera")].isApprox(right.ForwardKinematics(right.FromModelPositions(q)),
                                                                   1e-12));
  EXPECT_NE(ThrownMessage([&] { model.LinkPoses(VectorX::Zero(7)); }).find("14"), std::string::npos);
}

TEST(RobotModelTest, PositionsFromMapPlacesValuesByName) {
  const VectorX q = Baxter().PositionsFromMap({{"left_e1", 0.5}, {"right_w2", -1}}, 0.25);
  EXPECT_EQ(q[3], 0.5);
  EXPECT_EQ(q[13], -1);
  EXPECT_EQ(q[0], 0.25);
  EXPECT_NE(ThrownMessage([] { Baxter().PositionsFromMap({{"head_pan", 0}}); }).find("'head_pan'"), std::string::npos);
}

TEST(RobotModelTest, ToUrdfLoadsBackToTheSameModel) {
  const RobotModel& model = Baxter();
  const RobotModel copy = RobotModel::FromUrdfString(model.ToUrdf(), "regenerated");
  ASSERT_EQ(copy.joints().size(), model.joints().size());
  ASSERT_EQ(copy.links().size(), model.links().size());
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const Joint& a = model.joints()[j];
    const Joint& b = copy.joints()[j];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.type, b.type);
    EXPECT_TRUE(a.origin.isApprox(b.origin, 1e-14)) << a.name;
    EXPECT_EQ(a.lower, b.lower);
    EXPECT_EQ(a.upper, b.upper);
  }
  for (size_t l = 0; l < model.links().size(); ++l) {
    const Link& a = model.links()[l];
    const Link& b = copy.links()[l];
    EXPECT_EQ(a.name, b.name);
    ASSERT_EQ(a.collision.size(), b.collision.size());
    ASSERT_EQ(a.visual.size(), b.visual.size());
    for (size_t i = 0; i < a.visual.size(); ++i) {
      EXPECT_TRUE(a.visual[i].X_LS.isApprox(b.visual[i].X_LS, 1e-14)) << a.name;
      EXPECT_EQ(a.visual[i].rgba, b.visual[i].rgba) << a.name;
    }
    EXPECT_EQ(a.mass, b.mass);
  }
}

// Found by fuzz/urdf_fuzzer.cc: names with XML's special characters were written back unescaped.
TEST(RobotModelTest, ToUrdfEscapesNames) {
  const RobotModel model = RobotModel::FromUrdfString(
      R"(<robot name="r&quot;1"><link name="a&amp;b"><visual><geometry><sphere radius="1"/></geometry></visual></link>)"
      R"(<link name="c&lt;"/><joint name="j'" type="fixed"><parent link="a&amp;b"/><child link="c&lt;"/></joint></robot>)",
      "entities.urdf");
  const RobotModel copy = RobotModel::FromUrdfString(model.ToUrdf(), "regenerated");
  EXPECT_EQ(copy.name(), "r\"1");
  ASSERT_EQ(copy.links().size(), 2u);
  EXPECT_EQ(copy.links()[0].name, "a&b");
  EXPECT_EQ(copy.links()[1].name, "c<");
  ASSERT_EQ(copy.joints().size(), 1u);
  EXPECT_EQ(copy.joints()[0].name, "j'");
}

// Found by fuzz/urdf_fuzzer.cc (fuzz/findings/urdf/name_not_utf8.urdf): a joint named with a UTF-8 lead byte
// and no continuation loaded, and its ToUrdf() did not (tinyxml took the closing quote into the sequence).
TEST(RobotModelTest, UrdfThatIsNotUtf8IsBadInput) {
  const std::string urdf = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n"
                           "<joint name=\"j\xEEn\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
  try {
    RobotModel::FromUrdfString(urdf, "latin.urdf");
    FAIL() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'latin.urdf' is not UTF-8 text: an invalid byte 0xEE on line 2"), std::string::npos)
        << e.what();
  }
  const RobotModel model = RobotModel::FromUrdfString(
      "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\xC3\xA9\" type=\"fixed\"><parent "
      "link=\"a\"/><child link=\"b\"/></joint></robot>",
      "utf8.urdf");
  EXPECT_EQ(RobotModel::FromUrdfString(model.ToUrdf(), "again").joints()[0].name, "j\xC3\xA9");
  // A character reference above U+007F (tinyxml made it the single byte 0x82).
  try {
    RobotModel::FromUrdfString("<robot name=\"p&#x82;l\"><link name=\"a\"/></robot>", "ref.urdf");
    FAIL() << "loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'ref.urdf' line 1: the character reference '&#x82;' is above U+007F"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(RobotModel::FromUrdfString("<robot name=\"p&#65;l\"><link name=\"a\"/></robot>", "ascii.urdf").name(), "pAl");
}

// Found by fuzz/urdf_fuzzer.cc under LeakSanitizer: urdfdom leaks the links of a joint cycle before it
// refuses it (fuzz/findings/urdf/joint_cycle_leak.urdf); the model refuses cycles and two parents first.
TEST(RobotModelTest, JointsMustFormATree) {
  const std::string links = R"(<link name="a"/><link name="b"/><link name="c"/>)";
  const auto joint = [](const char* name, const char* parent, const char* child) {
    return fmt::format(R"(<joint name="{}" type="fixed"><parent link="{}"/><child link="{}"/></joint>)", name, parent,
                       child);
  };
  EXPECT_NE(ThrownMessage([&] {
              RobotModel::FromUrdfString("<robot name='r'>" + links + joint("j1", "a", "b") + joint("j2", "b", "c") +
                                             joint("j3", "c", "b") + "</robot>",
                                         "cycle.urdf");
            }).find("'cycle.urdf' is not a valid URDF: link 'b' is the child of two joints"),
            std::string::npos);
  const std::string cycle = ThrownMessage([&] {
    RobotModel::FromUrdfString("<robot name='r'>" + links + joint("j1", "b", "c") + joint("j2", "c", "b") + "</robot>",
                               "cycle.urdf");
  });
  EXPECT_NE(cycle.find("'cycle.urdf' is not a valid URDF: the joints form a cycle through link"), std::string::npos)
      << cycle;
  // A tree still loads.
  EXPECT_EQ(RobotModel::FromUrdfString("<robot name='r'>" + links + joint("j1", "a", "b") + joint("j2", "b", "c") +
                                           "</robot>",
                                       "tree.urdf")
                .joints()
                .size(),
            2u);
}

TEST(RobotModelTest, MissingFileNamesTheFile) {
  const std::string message = ThrownMessage([] { RobotModel::FromUrdfFile("/no/such/robot.urdf"); });
  EXPECT_NE(message.find("/no/such/robot.urdf"), std::string::npos) << message;
}

TEST(RobotModelTest, InvalidXmlNamesTheSourceAndLine) {
  const std::string message =
      ThrownMessage([] { RobotModel::FromUrdfString("<robot name='r'>\n<link name='a'>\n</robot>", "broken.urdf"); });
  EXPECT_NE(message.find("broken.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("line"), std::string::npos) << message;
  const std::string not_robot = ThrownMessage([] { RobotModel::FromUrdfString("<world/>", "w.urdf"); });
  EXPECT_NE(not_robot.find("w.urdf"), std::string::npos) << not_robot;
  const std::string two_roots = ThrownMessage([] {
    RobotModel::FromUrdfString("<robot name='r'><link name='a'/><link name='b'/></robot>", "two_roots.urdf");
  });
  EXPECT_NE(two_roots.find("two_roots.urdf"), std::string::npos) << two_roots;
}

TEST(RobotModelTest, UnsupportedJointTypesAreNamed) {
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="float" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  const std::string message = ThrownMessage([&] { RobotModel::FromUrdfString(xml, "float.urdf"); });
  EXPECT_NE(message.find("'float'"), std::string::npos) << message;
  EXPECT_NE(message.find("float.urdf"), std::string::npos) << message;
}

TEST(RobotModelTest, PrismaticJointsSlideTheirChild) {
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="slider" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0 0 1"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="0.2"/></joint></robot>)";
  const RobotModel model = RobotModel::FromUrdfString(xml, "slider.urdf");
  ASSERT_EQ(model.num_movable(), 1);
  EXPECT_EQ(model.joints()[0].type, JointType::kPrismatic);
  EXPECT_TRUE(model.LinkPose(VectorX::Constant(1, 0.25), "b").translation().isApprox(Vector3(0, 0.25, 1)));
  // ToUrdf keeps it prismatic.
  EXPECT_EQ(RobotModel::FromUrdfString(model.ToUrdf(), "again").joints()[0].type, JointType::kPrismatic);
}

TEST(RobotModelTest, VisualMeshesAreRecordedAndContinuousJointsHaveNoLimits) {
  const std::string xml = R"(<robot name="r">
    <link name="a"><visual><geometry><mesh filename="a.dae"/></geometry></visual>
      <collision><geometry><sphere radius="0.1"/></geometry></collision></link>
    <link name="b"/>
    <joint name="spin" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/></joint></robot>)";
  const RobotModel model = RobotModel::FromUrdfString(xml);
  ASSERT_EQ(model.links()[0].visual.size(), 1u);
  EXPECT_EQ(model.links()[0].visual[0].type, ShapeType::kMesh);
  EXPECT_EQ(model.links()[0].visual[0].mesh_uri, "a.dae");
  EXPECT_FALSE(model.links()[0].visual[0].mesh);
  ASSERT_EQ(model.links()[0].collision.size(), 1u);
  EXPECT_EQ(model.links()[0].collision[0].type, ShapeType::kSphere);
  const Joint& spin = model.joints()[0];
  EXPECT_EQ(spin.type, JointType::kRevolute);
  EXPECT_TRUE(spin.axis.isApprox(Vector3::UnitZ()));
  EXPECT_TRUE(std::isinf(spin.lower) && std::isinf(spin.upper));
}

}  // namespace
}  // namespace vsrrt
