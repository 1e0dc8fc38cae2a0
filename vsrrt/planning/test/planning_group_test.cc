#include "vsrrt/planning/planning_group.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

TEST(PlanningGroup, ArmsAndBothArms) {
  const RobotModel& robot = *test::Baxter();
  const PlanningGroup left = MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm");
  ASSERT_EQ(left.joints.size(), 7u);
  EXPECT_EQ(left.joint_names.front(), "left_s0");
  EXPECT_EQ(left.joint_names.back(), "left_w2");
  EXPECT_EQ(left.tip_link, "left_hand_camera");
  for (std::size_t i = 0; i < left.joints.size(); ++i)
    EXPECT_EQ(robot.movable_joint_names()[left.joints[i]], left.joint_names[i]);
  const PlanningGroup right = MakePlanningGroup(robot, test::BaxterSrdf(), "right_arm");
  EXPECT_EQ(right.joint_names[3], "right_e1");
  EXPECT_EQ(right.tip_link, "right_hand_camera");
  const PlanningGroup both = MakePlanningGroup(robot, test::BaxterSrdf(), "both_arms");
  ASSERT_EQ(both.joints.size(), 14u);
  EXPECT_EQ(both.joint_names[7], "right_s0");
  EXPECT_EQ(PlanningGroupNames(test::BaxterSrdf(), robot), (std::vector<std::string>{"left_arm", "right_arm", "both_arms"}));
}

TEST(PlanningGroup, UnknownGroupIsNamed) {
  try {
    MakePlanningGroup(*test::Baxter(), test::BaxterSrdf(), "left_leg");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_leg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("both_arms"), std::string::npos) << e.what();
  }
  const RobotModel tiny = RobotModel::FromUrdfString(R"(<robot name="tiny"><link name="base"/></robot>)", "tiny");
  EXPECT_THROW(MakePlanningGroup(tiny, test::BaxterSrdf(), "left_arm"), Error);
}

}  // namespace
}  // namespace vsrrt
