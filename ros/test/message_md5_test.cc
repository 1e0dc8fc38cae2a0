// baxter_core_msgs/JointCommand as the project defines it has the Baxter SDK's MD5 sum, so a real
// Baxter accepts it: genmsg computes the sum of the SDK's definition (../shared/data) and of ours, and
// both equal the one gencpp compiled into the header.
#include <filesystem>
#include <string>

#include <baxter_core_msgs/JointCommand.h>
#include <gtest/gtest.h>

#include "ros/test/ros_harness.h"

namespace vsrrt::ros1::test {
namespace {

// genmsg's MD5 of a .msg file without dependencies (the JointCommand has none).
std::string Md5OfDefinition(const std::string& path, const std::string& type) {
  const std::string script =
      "import sys, genmsg.msg_loader as l, genmsg.gentools as g; c = l.MsgContext.create_default(); "
      "s = l.load_msg_from_file(c, sys.argv[1], sys.argv[2]); print(g.compute_md5(c, s), end='')";
  return Capture(std::string(VSRRT_ROS_PYTHON) + " -c \"" + script + "\" '" + path + "' " + type);
}

TEST(MessageMd5, JointCommandIsTheBaxterSdks) {
  const std::string sdk = std::string(VSRRT_SHARED_DATA_DIR) + "/baxter/baxter_core_msgs/msg/JointCommand.msg";
  if (!std::filesystem::exists(sdk)) GTEST_SKIP() << "no recorded SDK definition at " << sdk;
  const std::string ours = std::string(VSRRT_SOURCE_DIR) + "/ros/msg/baxter_core_msgs/msg/JointCommand.msg";
  const std::string sdk_md5 = Md5OfDefinition(sdk, "baxter_core_msgs/JointCommand");
  ASSERT_EQ(sdk_md5.size(), 32u) << sdk_md5;
  EXPECT_EQ(Md5OfDefinition(ours, "baxter_core_msgs/JointCommand"), sdk_md5);
  EXPECT_EQ(ros::message_traits::MD5Sum<baxter_core_msgs::JointCommand>::value(), sdk_md5);
  EXPECT_STREQ(ros::message_traits::DataType<baxter_core_msgs::JointCommand>::value(), "baxter_core_msgs/JointCommand");
  EXPECT_EQ(baxter_core_msgs::JointCommand::POSITION_MODE, 1);
}

}  // namespace
}  // namespace vsrrt::ros1::test
