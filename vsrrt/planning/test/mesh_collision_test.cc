// A robot of collision meshes (MoveIt's test Panda) in the sphere checker, cross-checked against FCL on
// the meshes themselves (BVH models): the spheres never say "free" where the meshes collide, and with
// exact confirmation the verdicts are FCL's.
#include <random>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/group_collision_checker.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

// Boxes, cylinders and spheres scattered through the Panda's workspace (seeded).
std::vector<CollisionObject> Clutter(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-0.7, 0.7), z(-0.1, 1.0), side(0.03, 0.25), angle(-M_PI, M_PI);
  std::vector<CollisionObject> out;
  for (int i = 0; i < 9; ++i) {
    const Pose X = MakePose(Vector3(xy(rng), xy(rng), z(rng)), Vector3(angle(rng), angle(rng), angle(rng)));
    if (i % 3 == 0) out.push_back(MakeBox(fmt::format("box_{}", i), Vector3(side(rng), side(rng), side(rng)), X));
    else if (i % 3 == 1) out.push_back(MakeCylinder(fmt::format("cylinder_{}", i), side(rng) / 2, side(rng), X));
    else out.push_back(MakeSphere(fmt::format("sphere_{}", i), side(rng) / 2, X.translation()));
  }
  return out;
}

CollisionModelParams Exact(ExactConfirmation confirmation) {
  CollisionModelParams p;
  p.link_padding = 0;
  p.self_padding = 0;
  p.exact_confirmation = confirmation;
  return p;
}

TEST(MeshCollision, SpheresAreConservativeAgainstFclOnTheMeshes) {
  const RobotDescription* panda = test::PandaDescription();
  if (!panda) GTEST_SKIP() << "../shared/data is missing";
  PlanningScene scene(*panda, Exact(ExactConfirmation::kNone));
  scene.SetObstacles(Clutter(1));
  FclCollisionChecker fcl(scene, FclGeometry::kLinkPrimitives);
  const RobotModel& m = scene.robot();
  std::vector<int> all(m.num_movable());
  for (int k = 0; k < m.num_movable(); ++k) all[k] = k;
  GroupCollisionChecker spheres(scene, all, VectorX::Zero(m.num_movable()));
  std::mt19937_64 rng(2);
  int fcl_hits = 0, false_free = 0, false_hits = 0;
  const int kConfigurations = 100000;
  for (int i = 0; i < kConfigurations; ++i) {
    const VectorX q = test::RandomConfiguration(m, rng);
    const bool mesh_free = fcl.IsFree(q);
    const bool sphere_free = spheres.IsFree(q);
    fcl_hits += !mesh_free;
    false_free += sphere_free && !mesh_free;
    false_hits += !sphere_free && mesh_free;
  }
  EXPECT_EQ(false_free, 0);
  // Both outcomes occur, and the 1 cm excess costs some free configurations, not most.
  EXPECT_GT(fcl_hits, kConfigurations / 10);
  EXPECT_LT(fcl_hits, kConfigurations * 9 / 10);
  EXPECT_LT(false_hits, (kConfigurations - fcl_hits) / 3) << false_hits << " of " << kConfigurations - fcl_hits << " free";
  std::printf("[ info ] Panda, %d configurations: %d in collision on the meshes, %d free ones refused by the spheres\n",
              kConfigurations, fcl_hits, false_hits);
}

TEST(MeshCollision, ConfirmedHitsAreFclsVerdicts) {
  const RobotDescription* panda = test::PandaDescription();
  if (!panda) GTEST_SKIP() << "../shared/data is missing";
  PlanningScene scene(*panda, Exact(ExactConfirmation::kMeshes));
  scene.SetObstacles(Clutter(3));
  FclCollisionChecker fcl(scene, FclGeometry::kLinkPrimitives);
  const RobotModel& m = scene.robot();
  const PlanningGroup arm = MakePlanningGroup(m, panda->srdf, "panda_arm");
  std::mt19937_64 rng(4);
  const VectorX fixed = test::RandomConfiguration(m, rng);
  GroupCollisionChecker checker(scene, arm.joints, fixed);
  int disagreements = 0, hits = 0;
  for (int i = 0; i < 20000; ++i) {
    VectorX q = fixed;
    const VectorX r = test::RandomConfiguration(m, rng);
    VectorX active(arm.joints.size());
    for (std::size_t j = 0; j < arm.joints.size(); ++j) active[j] = q[arm.joints[j]] = r[arm.joints[j]];
    const bool mesh_free = fcl.IsFree(q);
    hits += !mesh_free;
    disagreements += checker.IsFree(active) != mesh_free;
    if (i < 200) {
      EXPECT_EQ(checker.Check(active).in_collision, !mesh_free);
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(hits, 1000);
}

TEST(MeshCollision, StaticMeshesMeetObstaclesExactly) {
  const RobotDescription* panda = test::PandaDescription();
  if (!panda) GTEST_SKIP() << "../shared/data is missing";
  PlanningScene scene(*panda, Exact(ExactConfirmation::kMeshes));
  const RobotModel& m = scene.robot();
  // MoveIt's "ready" pose (all zeros folds the hand onto link 5).
  const VectorX q = m.PositionsFromMap({{"panda_joint2", -0.785}, {"panda_joint4", -2.356}, {"panda_joint6", 1.571},
                                        {"panda_joint7", 0.785}});
  // panda_link0 is static and has no spheres: a box through it makes every configuration collide.
  scene.SetObstacles({MakeBox("post", Vector3(0.02, 0.02, 0.3), MakePose(Vector3(0.0, 0.0, 0.05)))});
  const CollisionReport report = scene.CheckCollision(q);
  ASSERT_TRUE(report.in_collision);
  EXPECT_TRUE(std::any_of(report.contacts.begin(), report.contacts.end(),
                          [](const CollisionContact& c) { return c.link == "panda_link0" && c.other == "post"; }))
      << report.Describe();
  scene.SetObstacles({MakeBox("away", Vector3(0.02, 0.02, 0.3), MakePose(Vector3(0.0, 0.5, 0.05)))});
  EXPECT_TRUE(scene.IsCollisionFree(q)) << scene.CheckCollision(q).Describe();
}

}  // namespace
}  // namespace vsrrt
