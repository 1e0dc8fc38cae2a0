#include "vsrrt/robot/srdf.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

// base -j1-> l1 -j2-> l2 -tool(fixed)-> tool -f1-> left finger, -f2 (mimic)-> right finger.
const char* kUrdf = R"(<robot name="toy">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="fl"/><link name="fr"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0 0 0.5"/></joint>
  <joint name="f1" type="prismatic"><parent link="tool"/><child link="fl"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="f2" type="prismatic"><parent link="tool"/><child link="fr"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="f1"/></joint>
</robot>)";

const RobotModel& Toy() {
  static const RobotModel model = RobotModel::FromUrdfString(kUrdf, "toy.urdf");
  return model;
}

std::string SrdfText(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"toy\">\n" + body + "\n</robot>\n"; }

std::string ParseError(const std::string& body) {
  try {
    ParseSrdf(SrdfText(body), "toy.srdf", Toy());
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

std::vector<std::string> JointNames(const Srdf& srdf, const std::string& group) {
  std::vector<std::string> names;
  for (int k : ResolveGroupJoints(srdf, Toy(), group)) names.push_back(Toy().movable_joint_names()[k]);
  return names;
}

TEST(SrdfTest, GroupsAsMoveItCollectsThem) {
  const Srdf srdf = ParseSrdf(SrdfText(R"(
  <group name="arm"><chain base_link="base" tip_link="tool"/></group>
  <group name="hand"><link name="fl"/><link name="fr"/><joint name="f1"/></group>
  <group name="gripper_only"><link name="tool"/></group>
  <group name="whole"><group name="arm"/><group name="hand"/></group>
  <group name="by_joints"><joint name="j2"/><joint name="j1"/></group>
  <group_state name="home" group="arm"><joint name="j1" value="0.5"/><joint name="j2" value="-0.25"/></group_state>
  <end_effector name="ee" group="hand" parent_link="tool" parent_group="arm"/>
  <virtual_joint name="world_joint" type="fixed" parent_frame="world" child_link="base"/>
  <passive_joint name="f1"/>
  <disable_collisions link1="base" link2="l1" reason="Adjacent"/>
  <disable_collisions link1="l1" link2="l2" reason="Adjacent"/>
  <disable_collisions link1="l2" link2="ghost" reason="Never"/>
  <disable_collisions link1="fl" link2="fr" reason="Never"/>
  <enable_collisions link1="fr" link2="fl"/>)"),
                              "toy.srdf", Toy());
  EXPECT_EQ(srdf.name, "toy");
  EXPECT_EQ(srdf.GroupNames(), (std::vector<std::string>{"arm", "hand", "gripper_only", "whole", "by_joints"}));
  EXPECT_EQ(JointNames(srdf, "arm"), (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(JointNames(srdf, "by_joints"), (std::vector<std::string>{"j1", "j2"}));  // q order, not listed order
  // The hand's f1 is passive here and f2 mimics it: nothing of the hand is planned.
  EXPECT_THROW(ResolveGroupJoints(srdf, Toy(), "hand"), Error);
  EXPECT_THROW(ResolveGroupJoints(srdf, Toy(), "gripper_only"), Error);  // a fixed link only
  EXPECT_EQ(JointNames(srdf, "whole"), (std::vector<std::string>{"j1", "j2"}));
  const std::vector<int> links = ResolveGroupLinks(srdf, Toy(), "arm");
  std::vector<std::string> link_names;
  for (int l : links) link_names.push_back(Toy().links()[l].name);
  EXPECT_EQ(link_names, (std::vector<std::string>{"base", "l1", "l2", "tool"}));
  ASSERT_NE(srdf.FindGroupState("arm", "home"), nullptr);
  EXPECT_DOUBLE_EQ(srdf.FindGroupState("arm", "home")->values.at("j2"), -0.25);
  ASSERT_EQ(srdf.end_effectors.size(), 1u);
  EXPECT_EQ(srdf.end_effectors[0].parent_link, "tool");
  ASSERT_EQ(srdf.virtual_joints.size(), 1u);
  EXPECT_EQ(srdf.virtual_joints[0].child_link, "base");
  EXPECT_EQ(srdf.passive_joints, (std::vector<std::string>{"f1"}));
  // Two pairs: the ghost link's is skipped with a warning, fl/fr re-enabled.
  ASSERT_EQ(srdf.disabled_collisions.size(), 2u);
  EXPECT_EQ(srdf.disabled_collisions[1].reason, "Adjacent");
  ASSERT_EQ(srdf.warnings.size(), 1u);
  EXPECT_NE(srdf.warnings[0].find("ghost"), std::string::npos) << srdf.warnings[0];
  EXPECT_NE(srdf.warnings[0].find("line"), std::string::npos) << srdf.warnings[0];
  try {
    ResolveGroupJoints(srdf, Toy(), "legs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("legs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("arm, hand"), std::string::npos) << e.what();
  }
}

TEST(SrdfTest, BadElementsAreNamedWithTheFileAndLine) {
  const std::string link = ParseError(R"(<group name="arm"><chain base_link="base" tip_link="tool0"/></group>)");
  EXPECT_NE(link.find("toy.srdf: line 3"), std::string::npos) << link;
  EXPECT_NE(link.find("tool0"), std::string::npos) << link;
  EXPECT_NE(link.find("group 'arm'"), std::string::npos) << link;
  EXPECT_NE(ParseError(R"(<group name="arm"><joint name="elbow"/></group>)").find("joint 'elbow'"), std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="arm"/>)").find("no joints"), std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="a"><group name="b"/></group>)").find("'b'"), std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="a"><group name="b"/></group><group name="b"><group name="a"/></group>)")
                .find("includes itself"),
            std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="arm"><chain base_link="tool" tip_link="base"/></group>)").find("not below"),
            std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="a"><joint name="j1"/></group><group_state name="s" group="a"><joint name="j1" value="x"/></group_state>)")
                .find("not a finite number"),
            std::string::npos);
  EXPECT_NE(ParseError(R"(<end_effector name="e" group="nope" parent_link="tool"/>)").find("nope"), std::string::npos);
  EXPECT_NE(ParseError(R"(<virtual_joint name="v" type="ball" parent_frame="world" child_link="base"/>)").find("ball"),
            std::string::npos);
  EXPECT_NE(ParseError(R"(<passive_joint name="nothing"/>)").find("nothing"), std::string::npos);
  EXPECT_NE(ParseError(R"(<group name="arm"><joint name="j1"/></group><group name="arm"><joint name="j2"/></group>)")
                .find("twice"),
            std::string::npos);
  try {
    ParseSrdf("<robot><group", "broken.srdf", Toy());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.srdf"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseSrdf("<notrobot/>", "x.srdf", Toy()), Error);
}

TEST(SrdfTest, MoveItsPandaAndBaxterSrdfs) {
  const std::string panda_urdf = test::SharedData("panda/panda.urdf");
  if (panda_urdf.empty()) GTEST_SKIP() << "../shared/data is missing";
  UrdfOptions options;
  options.package_path.paths = {test::PandaPackagePath()};
  const RobotModel panda = RobotModel::FromUrdfFile(panda_urdf, options);
  const Srdf ps = LoadSrdf(test::SharedData("panda/panda.srdf"), panda);
  EXPECT_EQ(ResolveGroupJoints(ps, panda, "panda_arm").size(), 7u);
  // panda_arm_hand adds the hand's finger_joint1; finger_joint2 mimics it (and is passive).
  EXPECT_EQ(ResolveGroupJoints(ps, panda, "panda_arm_hand").size(), 8u);
  EXPECT_TRUE(ps.warnings.empty());
  EXPECT_GT(ps.disabled_collisions.size(), 30u);

  const RobotModel baxter = RobotModel::FromUrdfFile(test::SharedData("baxter/baxter.urdf"));
  const Srdf bs = LoadSrdf(test::SharedData("baxter/baxter.srdf"), baxter);
  EXPECT_EQ(ResolveGroupJoints(bs, baxter, "both_arms").size(), 14u);
  EXPECT_EQ(ResolveGroupJoints(bs, baxter, "left_arm").size(), 7u);
  // Its pairs name links of other Baxter URDFs (collision_head_link, the hand cameras): skipped, as srdfdom does.
  EXPECT_FALSE(bs.warnings.empty());
  EXPECT_GT(bs.disabled_collisions.size(), 300u);
}

}  // namespace
}  // namespace vsrrt
