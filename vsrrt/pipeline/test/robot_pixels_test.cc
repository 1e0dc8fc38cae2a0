#include "vsrrt/pipeline/robot_pixels.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt {
namespace {

TEST(RobotPixelsTest, TheFingersAreInTheUpperCornersOfTheWristImage) {
  Simulator sim(LoadScene(DefaultScenePath()));
  const Scene& scene = sim.scene();
  const auto q = SolveGoal(sim.true_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip, scene.goal_X_WC,
                           sim.JointPositions());
  ASSERT_TRUE(q.has_value());
  sim.SetJointPositions(*q);
  const ImageU8 mask = RobotPixels(sim, SimCamera::kWrist, 2);
  ASSERT_EQ(mask.width, 640);
  ASSERT_EQ(mask.height, 400);
  int left = 0, right = 0, elsewhere = 0;
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      if (!mask.at(u, v)) continue;
      if (v < 200 && u < 200) ++left;
      else if (v < 200 && u >= 440) ++right;
      else ++elsewhere;
    }
  EXPECT_GT(left, 2000);
  EXPECT_GT(right, 2000);
  EXPECT_EQ(elsewhere, 0);
  EXPECT_EQ(mask.at(320, 200), 0);

  // The fingers move with the camera: the same pixels from another arm pose.
  VectorX q2 = *q;
  const KinematicChain chain(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
  q2[chain.movable_indices()[6]] += 0.2;  // another wrist roll
  sim.SetJointPositions(q2);
  const ImageU8 moved = RobotPixels(sim, SimCamera::kWrist, 2);
  int differ = 0;
  for (std::size_t i = 0; i < mask.data.size(); ++i) differ += (mask.data[i] != 0) != (moved.data[i] != 0);
  EXPECT_LT(differ, 200);

  // A ray per pixel agrees with a ray per 2 x 2 block up to the blocks on the silhouette.
  const ImageU8 fine = RobotPixels(sim, SimCamera::kWrist, 1);
  int fine_differ = 0;
  for (std::size_t i = 0; i < fine.data.size(); ++i) fine_differ += (fine.data[i] != 0) != (moved.data[i] != 0);
  EXPECT_LT(fine_differ, 1500);
  EXPECT_THROW(RobotPixels(sim, SimCamera::kWrist, 0), Error);
}

}  // namespace
}  // namespace vsrrt
