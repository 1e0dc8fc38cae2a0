// Cross-check of the sphere checker against FCL.
//
// "Same geometry" (the target: no false free, <= 1% false "in collision" over 100,000 random
// configurations): FCL is given the very spheres of RobotCollisionModel (fcl::Sphere of radius r + the
// padding each pair uses), the exact primitives of the static links, and the obstacles as fcl::Box /
// Cylinder / Sphere; both use the same ACM. Any disagreement is then a bug in our kinematics, kernels,
// padding or pair bookkeeping, or a tolerance of FCL's narrow phase.
//
// Against the URDF link primitives (FclGeometry::kLinkPrimitives, no padding) the spheres must still
// never report "free" when the primitives collide (they cover them); their extra volume makes them
// report some configurations in collision that the primitives are not: that rate is printed, not a target.

#include "vsrrt/planning/fcl_collision_checker.h"

#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

#include "vsrrt/planning/group_collision_checker.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

std::vector<int> AllJoints(const RobotModel& m) {
  std::vector<int> all(m.num_movable());
  for (int k = 0; k < m.num_movable(); ++k) all[k] = k;
  return all;
}

// The tabletop plus obstacles at arm height around the robot, some padded, so random arms meet them often.
std::vector<CollisionObject> CrossCheckObstacles() {
  auto obstacles = test::Tabletop();
  obstacles.push_back(MakeSphere("ball", 0.12, Vector3(0.45, 0.55, 0.25), 0.02));
  obstacles.push_back(MakeBox("shelf", Vector3(0.3, 0.6, 0.03), MakePose(Vector3(0.55, -0.6, 0.35), Vector3(0.2, 0.1, 0.4)), 0.01));
  obstacles.push_back(MakeCylinder("pole", 0.05, 1.2, MakePose(Vector3(0.3, -0.75, -0.1), Vector3(0.3, 0, 0))));
  return obstacles;
}

struct Tally {
  int free_both = 0, coll_both = 0, false_free = 0, false_coll = 0;
  int total() const { return free_both + coll_both + false_free + false_coll; }
};

Tally CrossCheck(const PlanningScene& scene, FclGeometry geometry, int n, std::uint64_t seed) {
  const RobotModel& robot = scene.robot();
  GroupCollisionChecker ours(scene, AllJoints(robot), test::Neutral());
  FclCollisionChecker fcl(scene, geometry);
  std::mt19937_64 rng(seed);
  Tally t;
  for (int i = 0; i < n; ++i) {
    const VectorX q = test::RandomConfiguration(robot, rng);
    const bool a = ours.IsFree(q), b = fcl.IsFree(q);
    if (a && b) ++t.free_both;
    else if (!a && !b) ++t.coll_both;
    else if (a && !b) {
      ++t.false_free;
      ADD_FAILURE() << "false free at trial " << i << ": FCL says " << fcl.Check(q).Describe();
    } else {
      ++t.false_coll;
    }
  }
  return t;
}

TEST(FclCollisionChecker, SameSpheresAgreeOn100kRandomConfigurations) {
  PlanningScene scene(test::BaxterCollision());  // link padding 1 cm
  scene.SetObstacles(CrossCheckObstacles());
  const Tally t = CrossCheck(scene, FclGeometry::kSpheres, 100000, 2024);
  std::printf("[ same spheres ] free %d, in collision %d, false free %d, false in collision %d (%.3f%%)\n",
              t.free_both, t.coll_both, t.false_free, t.false_coll, 100.0 * t.false_coll / t.total());
  EXPECT_EQ(t.false_free, 0);
  EXPECT_LE(t.false_coll, t.total() / 100);
  EXPECT_GT(t.free_both, 5000);
  EXPECT_GT(t.coll_both, 5000);
}

TEST(FclCollisionChecker, SpheresCoverTheLinkPrimitives) {
  CollisionModelParams params;
  params.link_padding = 0;  // FCL grows boxes instead of rounding them: compare unpadded geometry
  PlanningScene scene(test::BaxterDescription(), params);
  auto obstacles = CrossCheckObstacles();
  for (auto& o : obstacles) o.padding = 0;
  scene.SetObstacles(obstacles);
  const Tally t = CrossCheck(scene, FclGeometry::kLinkPrimitives, 20000, 77);
  std::printf("[ link primitives ] free %d, in collision %d, false free %d, false in collision %d (%.2f%%)\n",
              t.free_both, t.coll_both, t.false_free, t.false_coll, 100.0 * t.false_coll / t.total());
  EXPECT_EQ(t.false_free, 0);
  EXPECT_LT(t.false_coll, t.total() * 15 / 100);  // regression guard on the spheres' looseness
}

TEST(FclCollisionChecker, ReportsNameLinksAndObstacles) {
  PlanningScene scene(test::BaxterCollision());
  const RobotModel& robot = scene.robot();
  const VectorX q = test::Neutral();
  const Vector3 p = scene.collision_model().LinkPose(q, robot.LinkIndex("left_hand")).translation();
  scene.SetObstacles({MakeSphere("intruder", 0.03, p)});
  for (FclGeometry g : {FclGeometry::kSpheres, FclGeometry::kLinkPrimitives}) {
    FclCollisionChecker fcl(scene, g);
    EXPECT_EQ(fcl.geometry(), g);
    EXPECT_FALSE(fcl.IsFree(q));
    const CollisionReport report = fcl.Check(q);
    ASSERT_TRUE(report.in_collision);
    EXPECT_NE(report.Describe().find("intruder"), std::string::npos) << to_string(g) << ": " << report.Describe();
    EXPECT_THROW(fcl.IsFree(VectorX::Zero(2)), Error);
  }
  scene.ClearObstacles();
  FclCollisionChecker fcl(scene);
  EXPECT_TRUE(fcl.IsFree(q)) << fcl.Check(q).Describe();
}

// The (link, other) pairs of a report, each pair's names in order.
std::set<std::pair<std::string, std::string>> Pairs(const CollisionReport& report) {
  std::set<std::pair<std::string, std::string>> pairs;
  for (const CollisionContact& c : report.contacts) pairs.insert(std::minmax(c.link, c.other));
  return pairs;
}

// Specializing FCL for a group (the other joints posed once, their pairs checked once) must not change a
// verdict: the whole-robot FCL check agrees at every configuration, the inactive joints at random values.
TEST(FclCollisionChecker, GroupSpecializedAgreesWithWholeRobot) {
  PlanningScene scene(test::BaxterCollision());
  scene.SetObstacles(CrossCheckObstacles());
  const RobotModel& robot = scene.robot();
  std::mt19937_64 rng(31);
  int free = 0, in_collision = 0;
  for (FclGeometry g : {FclGeometry::kSpheres, FclGeometry::kLinkPrimitives}) {
    FclCollisionChecker whole(scene, g);
    for (const char* group : {"left_arm", "right_arm"}) {
      const std::vector<int> active = MakePlanningGroup(robot, test::BaxterSrdf(), group).joints;
      for (int f = 0; f < 6; ++f) {
        const VectorX q_fixed = test::RandomConfiguration(robot, rng);
        FclCollisionChecker specialized(scene, g, active, q_fixed);
        for (int i = 0; i < 300; ++i) {
          VectorX q = q_fixed;
          const VectorX r = test::RandomConfiguration(robot, rng);
          for (int k : active) q[k] = r[k];
          const bool expected = whole.IsFree(q);
          ASSERT_EQ(specialized.IsFree(q), expected) << to_string(g) << " " << group << " fixed " << f << " trial " << i;
          if (i % 10 == 0) {
            ASSERT_EQ(Pairs(specialized.Check(q)), Pairs(whole.Check(q))) << to_string(g) << " " << group;
          }
          expected ? ++free : ++in_collision;
        }
      }
    }
  }
  std::printf("[ group vs whole ] free %d, in collision %d\n", free, in_collision);
  EXPECT_GT(free, 500);
  EXPECT_GT(in_collision, 500);
}

TEST(FclCollisionChecker, GroupSpecializedRejectsBadJoints) {
  PlanningScene scene(test::BaxterCollision());
  const VectorX q = test::Neutral();
  EXPECT_THROW(FclCollisionChecker(scene, FclGeometry::kSpheres, {0, 0}, q), Error);
  EXPECT_THROW(FclCollisionChecker(scene, FclGeometry::kSpheres, {-1}, q), Error);
  EXPECT_THROW(FclCollisionChecker(scene, FclGeometry::kSpheres, {0}, VectorX::Zero(2)), Error);
}

}  // namespace
}  // namespace vsrrt
