#include "vsrrt/sim/scene_generator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

TEST(SceneGeneratorTest, SameSeedSameSceneOtherSeedOtherScene) {
  const Scene base = LoadScene(DefaultScenePath());
  const Scene a = GenerateScene(3, base), b = GenerateScene(3, base), c = GenerateScene(4, base);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_TRUE(a.objects[i].X_WO.isApprox(b.objects[i].X_WO, 0));
    EXPECT_EQ(a.objects[i].size, b.objects[i].size);
    EXPECT_EQ(a.objects[i].texture_seed, b.objects[i].texture_seed);
  }
  EXPECT_TRUE(a.goal_X_WC.isApprox(b.goal_X_WC, 0));
  EXPECT_FALSE(a.goal_X_WC.isApprox(c.goal_X_WC, 1e-6));
  EXPECT_EQ(a.robot.kinematic_error.seed, 3u);
}

TEST(SceneGeneratorTest, ObjectsStandApartOnTheTableAndTheGoalIsReachable) {
  const Scene base = LoadScene(DefaultScenePath());
  const RobotModel model = RobotModel::FromUrdfFile(ResolveDataPath(base.robot.urdf));
  const KinematicChain chain(model, base.robot.arm_chain_base, base.robot.arm_chain_tip);
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Scene s = GenerateScene(seed, base);
    ASSERT_GE(s.objects.size(), 3u) << "seed " << seed;
    EXPECT_EQ(s.objects[0].name, s.target);
    for (size_t i = 0; i < s.objects.size(); ++i) {
      const auto& o = s.objects[i];
      EXPECT_NEAR(o.X_WO.translation().z() - o.size.z() / 2, s.table.top_z(), 1e-12);
      const Vector3 local = s.table.X_WT.inverse() * o.X_WO.translation();
      EXPECT_LT(std::abs(local.x()), s.table.size.x() / 2) << "seed " << seed << " " << o.name;
      EXPECT_LT(std::abs(local.y()), s.table.size.y() / 2) << "seed " << seed << " " << o.name;
      for (size_t j = 0; j < i; ++j) {
        const auto& p = s.objects[j];
        const double d = (o.X_WO.translation() - p.X_WO.translation()).head<2>().norm();
        EXPECT_GT(d, 0.5 * (o.size.head<2>().norm() + p.size.head<2>().norm())) << "seed " << seed;
      }
    }
    // Looking down from above the target's top.
    const Vector3 g = s.goal_X_WC.translation();
    EXPECT_GT(g.z(), s.objects[0].X_WO.translation().z() + s.objects[0].size.z() / 2 + 0.2);
    EXPECT_LT(s.goal_X_WC.linear().col(2).z(), -0.99);
    const IkManyResult ik = SolveIkMany(chain, s.goal_X_WC, 1, IkOptions{});
    ASSERT_FALSE(ik.solutions.empty()) << "seed " << seed;
    EXPECT_LT(PositionError(chain.ForwardKinematics(ik.solutions[0].q), s.goal_X_WC), 1e-6);
  }
}

}  // namespace
}  // namespace vsrrt
