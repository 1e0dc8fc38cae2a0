#include "vsrrt/planning/group_collision_checker.h"

#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

using test::BaxterCollision;
using test::Neutral;

VectorX Active(const VectorX& q, const std::vector<int>& joints) {
  VectorX a(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) a[i] = q[joints[i]];
  return a;
}

TEST(GroupCollisionChecker, AgreesWithTheWholeRobotCheck) {
  PlanningScene scene(BaxterCollision());
  scene.SetObstacles(test::Tabletop());
  const RobotModel& robot = scene.robot();
  const PlanningGroup left = MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm");
  std::mt19937_64 rng(11);
  // The right arm fixed somewhere random but free; the left arm random.
  VectorX fixed;
  do fixed = test::RandomConfiguration(robot, rng);
  while (!scene.IsCollisionFree(fixed));
  GroupCollisionChecker checker(scene, left.joints, fixed);
  EXPECT_EQ(checker.dim(), 7);
  EXPECT_TRUE(checker.fixed_part_free());
  int collisions = 0;
  for (int i = 0; i < 3000; ++i) {
    VectorX q = fixed;
    const VectorX r = test::RandomConfiguration(robot, rng);
    for (int k : left.joints) q[k] = r[k];
    const VectorX a = Active(q, left.joints);
    const bool free = checker.IsFree(a);
    ASSERT_EQ(free, scene.IsCollisionFree(q)) << "trial " << i;
    ASSERT_EQ(!free, checker.Check(a).in_collision);
    ASSERT_TRUE(checker.FullConfiguration(a.data()).isApprox(q));
    collisions += !free;
  }
  EXPECT_GT(collisions, 300);   // both outcomes are exercised
  EXPECT_LT(collisions, 2900);
  EXPECT_GE(checker.num_checks(), 3000u);
}

TEST(GroupCollisionChecker, FixedPartInCollisionIsReportedOnce) {
  PlanningScene scene(BaxterCollision());
  const RobotModel& robot = scene.robot();
  const VectorX q = Neutral();
  const Vector3 p = scene.collision_model().LinkPose(q, robot.LinkIndex("right_hand")).translation();
  scene.SetObstacles({MakeSphere("on_right_hand", 0.05, p)});
  GroupCollisionChecker checker(scene, MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm").joints, q);
  EXPECT_FALSE(checker.fixed_part_free());
  EXPECT_NE(checker.fixed_part_report().Describe().find("on_right_hand"), std::string::npos);
  EXPECT_FALSE(checker.IsFree(Active(q, MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm").joints)));
  GroupCollisionChecker right(scene, MakePlanningGroup(robot, test::BaxterSrdf(), "right_arm").joints, q);
  EXPECT_TRUE(right.fixed_part_free());
  EXPECT_FALSE(right.IsFree(Active(q, MakePlanningGroup(robot, test::BaxterSrdf(), "right_arm").joints)));
}

TEST(GroupCollisionChecker, MotionChecksFindTheFirstCollision) {
  PlanningScene scene(BaxterCollision());
  const RobotModel& robot = scene.robot();
  const std::vector<int> joints = MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm").joints;
  VectorX q0 = Neutral(), q1 = Neutral();
  q0[test::Q(robot, "left_s0")] = -0.6;
  q1[test::Q(robot, "left_s0")] = 0.6;
  const VectorX q_obstacle = q0 + 0.75 * (q1 - q0);
  const Vector3 p = scene.collision_model().LinkPose(q_obstacle, robot.LinkIndex("left_wrist")).translation();
  scene.SetObstacles({MakeSphere("post", 0.02, p)});
  GroupCollisionChecker checker(scene, joints, q0);
  const VectorX a = Active(q0, joints), b = Active(q1, joints);
  ASSERT_TRUE(checker.IsFree(a));
  ASSERT_TRUE(checker.IsFree(b));
  EXPECT_FALSE(checker.IsMotionFree(a.data(), b.data(), 0.01));
  double last_valid = -1;
  EXPECT_FALSE(checker.CheckMotionPrefix(a.data(), b.data(), 0.01, &last_valid));
  EXPECT_GT(last_valid, 0.5);
  EXPECT_LT(last_valid, 0.75);
  // Resolution: steps are set by the lever-arm bound.
  const double bound = checker.MotionBound(a.data(), b.data());
  EXPECT_NEAR(bound, 1.2 * BaxterCollision()->lever_arm(test::Q(robot, "left_s0")), 1e-12);
  EXPECT_EQ(checker.MotionSteps(a.data(), b.data(), 0.01), static_cast<int>(std::ceil(bound / 0.01)));
  EXPECT_EQ(checker.MotionSteps(a.data(), a.data(), 0.01), 1);
}

TEST(GroupCollisionChecker, RejectsBadArguments) {
  PlanningScene scene(BaxterCollision());
  EXPECT_THROW(GroupCollisionChecker(scene, {0, 1}, VectorX::Zero(3)), Error);
  EXPECT_THROW(GroupCollisionChecker(scene, {0, 0}, Neutral()), Error);
  EXPECT_THROW(GroupCollisionChecker(scene, {0, 99}, Neutral()), Error);
  VectorX q = Neutral();
  q[2] = NAN;
  EXPECT_THROW(GroupCollisionChecker(scene, {0}, q), Error);
  GroupCollisionChecker ok(scene, {0, 1}, Neutral());
  EXPECT_THROW(ok.Check(VectorX::Zero(5)), Error);
}

}  // namespace
}  // namespace vsrrt
