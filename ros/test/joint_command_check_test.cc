#include "ros/joint_command_check.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace vsrrt::ros1 {
namespace {

const LimbJoints kLimb = {{"left_s0", {-1.7, 1.7}}, {"left_e1", {-0.05, 2.618}}};

baxter_core_msgs::JointCommand Command(std::vector<std::string> names, std::vector<double> q, int mode = 1) {
  baxter_core_msgs::JointCommand c;
  c.mode = mode;
  c.names = std::move(names);
  c.command = std::move(q);
  return c;
}

TEST(CheckJointCommand, AcceptsAPositionCommandOfSomeOfTheLimbsJoints) {
  EXPECT_EQ(CheckJointCommand(Command({"left_e1", "left_s0"}, {1.0, -0.5}), kLimb), "");
  EXPECT_EQ(CheckJointCommand(Command({"left_s0"}, {1.7}), kLimb), "");
}

TEST(CheckJointCommand, NamesWhatIsWrong) {
  EXPECT_EQ(CheckJointCommand(Command({"left_s0"}, {0}, 2), kLimb), "mode = 2: only POSITION_MODE (1) is supported");
  EXPECT_EQ(CheckJointCommand(Command({"left_s0", "left_e1"}, {0}), kLimb), "2 names but 1 command values");
  EXPECT_EQ(CheckJointCommand(Command({}, {}), kLimb), "no joints named");
  EXPECT_EQ(CheckJointCommand(Command({"right_s0"}, {0}), kLimb), "names[0] = 'right_s0' is not a joint of this limb");
  EXPECT_EQ(CheckJointCommand(Command({"left_s0", "left_s0"}, {0, 0}), kLimb), "names[1] = 'left_s0' is named twice");
  EXPECT_EQ(CheckJointCommand(Command({"left_e1"}, {std::nan("")}), kLimb), "command[0] (left_e1) = nan is not finite");
  EXPECT_EQ(CheckJointCommand(Command({"left_e1"}, {3.1}), kLimb), "command[0] (left_e1) = 3.1 rad is outside [-0.05, 2.618]");
}

}  // namespace
}  // namespace vsrrt::ros1
