#include "vsrrt/sim/collision_monitor.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vsrrt {
namespace {

RobotContact Contact(double t, const std::string& link, const std::string& other, double depth) {
  RobotContact c;
  c.time = t;
  c.robot_link = link;
  c.robot_geom = "robot:" + link + ":0";
  c.other = other;
  c.other_geom = other;
  c.penetration = depth;
  return c;
}

TEST(CollisionMonitorTest, CleanUntilAContact) {
  CollisionMonitor monitor;
  monitor.RecordStep(0.0, {});
  monitor.RecordStep(0.002, {});
  EXPECT_TRUE(monitor.clean());
  EXPECT_EQ(monitor.num_steps(), 2);
  EXPECT_TRUE(std::isnan(monitor.first_contact_time()));
  EXPECT_EQ(monitor.Summary(), "no robot contacts in 2 steps");

  monitor.RecordStep(0.004, {Contact(0.004, "left_hand", "table", 0.001), Contact(0.004, "left_wrist", "table", 0.0)});
  monitor.RecordStep(0.006, {Contact(0.006, "left_hand", "table", 0.003)});
  EXPECT_FALSE(monitor.clean());
  EXPECT_EQ(monitor.num_contacts(), 3);
  EXPECT_EQ(monitor.num_steps_in_contact(), 2);
  EXPECT_DOUBLE_EQ(monitor.first_contact_time(), 0.004);
  EXPECT_DOUBLE_EQ(monitor.max_penetration(), 0.003);
  EXPECT_EQ(monitor.first_contact().robot_link, "left_hand");
  ASSERT_EQ(monitor.pairs().size(), 2u);
  EXPECT_EQ(monitor.pairs()[0].count, 2);
  EXPECT_DOUBLE_EQ(monitor.pairs()[0].last_time, 0.006);
  EXPECT_NE(monitor.Summary().find("left_hand - table (3.0 mm)"), std::string::npos) << monitor.Summary();

  monitor.Reset();
  EXPECT_TRUE(monitor.clean());
  EXPECT_EQ(monitor.num_steps(), 0);
}

}  // namespace
}  // namespace vsrrt
