#include "vsrrt/planning/planning_scene.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/test/planning_fixture.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

using test::BaxterCollision;
using test::Neutral;

TEST(PlanningScene, SetObstaclesReplacesAllAtOnce) {
  PlanningScene scene(BaxterCollision());
  scene.SetObstacles(test::Tabletop());
  EXPECT_EQ(scene.obstacles().size(), 4u);
  const auto v = scene.version();
  scene.SetObstacles({MakeSphere("ball", 0.1, Vector3(2, 0, 0))});
  ASSERT_EQ(scene.obstacles().size(), 1u);
  EXPECT_EQ(scene.obstacles()[0].name, "ball");
  EXPECT_GT(scene.version(), v);
  // A bad list leaves the scene as it was.
  EXPECT_THROW(scene.SetObstacles({MakeSphere("a", 0.1, Vector3(2, 0, 0)), MakeSphere("a", 0.1, Vector3(3, 0, 0))}),
               Error);
  EXPECT_THROW(scene.SetObstacles({MakeSphere("b", -0.1, Vector3(2, 0, 0))}), Error);
  ASSERT_EQ(scene.obstacles().size(), 1u);
  EXPECT_EQ(scene.obstacles()[0].name, "ball");
  EXPECT_THROW(scene.AddObstacle(MakeSphere("ball", 0.2, Vector3(0, 0, 3))), Error);
  scene.AddObstacle(MakeSphere("ball2", 0.2, Vector3(0, 0, 3)));
  EXPECT_EQ(scene.obstacles().size(), 2u);
  scene.ClearObstacles();
  EXPECT_TRUE(scene.obstacles().empty());
}

TEST(PlanningScene, ReportNamesTheLinkAndTheObstacle) {
  PlanningScene scene(BaxterCollision());
  const RobotModel& robot = scene.robot();
  const VectorX q = Neutral();
  EXPECT_TRUE(scene.IsCollisionFree(q));
  const Vector3 p_hand = scene.collision_model().LinkPose(q, robot.LinkIndex("left_hand")).translation();
  scene.SetObstacles({MakeSphere("intruder", 0.03, p_hand)});
  EXPECT_FALSE(scene.IsCollisionFree(q));
  const CollisionReport report = scene.CheckCollision(q);
  ASSERT_TRUE(report.in_collision);
  bool found = false;
  for (const auto& c : report.contacts) {
    EXPECT_TRUE(c.with_obstacle);
    EXPECT_EQ(c.other, "intruder");
    EXPECT_GT(c.depth, 0);
    found |= c.link == "left_hand";
  }
  EXPECT_TRUE(found) << report.Describe();
  EXPECT_NE(report.Describe().find("intruder"), std::string::npos);
  // Padding: a sphere just outside the link's spheres collides only once padded.
  scene.SetObstacles({MakeSphere("near", 0.01, p_hand + Vector3(0, 0, 0.5))});
  EXPECT_TRUE(scene.IsCollisionFree(q));
  scene.SetObstacles({MakeSphere("near", 0.01, p_hand + Vector3(0, 0, 0.5), 0.6)});
  EXPECT_FALSE(scene.IsCollisionFree(q));
}

TEST(PlanningScene, TableUnderTheHandIsSeen) {
  PlanningScene scene(BaxterCollision());
  scene.SetObstacles(test::Tabletop());
  const RobotModel& robot = scene.robot();
  EXPECT_TRUE(scene.IsCollisionFree(Neutral())) << scene.CheckCollision(Neutral()).Describe();
  // The camera 4 cm under the table top, looking down: the hand is in the table.
  const KinematicChain chain(robot, "base", "left_hand_camera");
  const IkManyResult ik = SolveIkMany(chain, test::LookingDown(0.7, 0.35, -0.23), 4);
  ASSERT_FALSE(ik.solutions.empty());
  for (const IkResult& s : ik.solutions) {
    VectorX q = Neutral();
    for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = s.q[i];
    const CollisionReport report = scene.CheckCollision(q);
    ASSERT_TRUE(report.in_collision);
    EXPECT_TRUE(std::any_of(report.contacts.begin(), report.contacts.end(),
                            [](const CollisionContact& c) { return c.with_obstacle && c.other == "table"; }))
        << report.Describe();
  }
}

TEST(PlanningScene, MotionThroughAnObstacleIsCaughtBetweenFreeEnds) {
  PlanningScene scene(BaxterCollision());
  const RobotModel& robot = scene.robot();
  VectorX q0 = Neutral(), q1 = Neutral();
  q0[test::Q(robot, "left_s0")] = -0.6;
  q1[test::Q(robot, "left_s0")] = 0.6;
  const VectorX mid = 0.5 * (q0 + q1);
  const Vector3 p = scene.collision_model().LinkPose(mid, robot.LinkIndex("left_wrist")).translation();
  scene.SetObstacles({MakeSphere("post", 0.02, p)});
  ASSERT_TRUE(scene.IsCollisionFree(q0));
  ASSERT_TRUE(scene.IsCollisionFree(q1));
  EXPECT_FALSE(scene.IsMotionFree(q0, q1, 0.01));
  scene.ClearObstacles();
  EXPECT_TRUE(scene.IsMotionFree(q0, q1, 0.01));
}

TEST(PlanningScene, BadConfigurationsAreNamed) {
  PlanningScene scene(BaxterCollision());
  const RobotModel& robot = scene.robot();
  EXPECT_THROW(scene.IsCollisionFree(VectorX::Zero(3)), Error);
  EXPECT_THROW(scene.CheckCollision(VectorX::Zero(30)), Error);
  VectorX q = Neutral();
  q[test::Q(robot, "left_e1")] = 3.1;
  try {
    scene.CheckConfiguration(q, "start");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_e1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("3.1"), std::string::npos) << e.what();
  }
  q = Neutral();
  q[0] = NAN;
  EXPECT_THROW(scene.CheckConfiguration(q, "start"), Error);
  EXPECT_NO_THROW(scene.CheckConfiguration(Neutral(), "start"));
}

}  // namespace
}  // namespace vsrrt
