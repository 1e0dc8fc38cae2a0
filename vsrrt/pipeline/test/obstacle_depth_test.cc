#include "vsrrt/pipeline/obstacle_depth.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/servo_simulation.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt {
namespace {

Obstacle Box(const Vector3& center, const Vector3& size) {
  Obstacle o;
  o.name = "box";
  o.X_FB = Pose(Eigen::Translation3d(center));
  o.size = size;
  return o;
}

TEST(DepthFromBoxesTest, ADownwardCameraSeesTheTopFaceAtItsDistance) {
  const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(64, 48, 1.0);
  // Camera 1 m above the origin looking down (optical z = world -z).
  Pose X_WC = Pose::Identity();
  X_WC.linear() = AxisAngle(Vector3::UnitX(), M_PI);
  X_WC.translation() = Vector3(0, 0, 1);
  const ImageF d = DepthFromBoxes(K, X_WC, {Box({0, 0, 0.1}, {0.2, 0.2, 0.2})});  // top face at z = 0.2
  EXPECT_NEAR(d.at(32, 24), 0.8, 1e-6);
  EXPECT_TRUE(std::isnan(d.at(0, 0))) << "the corner ray passes beside the box";
  // The nearer of two boxes wins; a box behind the camera is not seen.
  const ImageF two = DepthFromBoxes(K, X_WC, {Box({0, 0, 0.1}, {0.2, 0.2, 0.2}), Box({0, 0, 0.25}, {0.1, 0.1, 0.1}),
                                              Box({0, 0, 2.0}, {1, 1, 0.5})});
  EXPECT_NEAR(two.at(32, 24), 0.7, 1e-6);
  // The depth is along the optical axis, not along the ray: flat across a face.
  const ImageF wide = DepthFromBoxes(K, X_WC, {Box({0, 0, 0}, {10, 10, 1})});
  for (int u : {0, 20, 63}) EXPECT_NEAR(wide.at(u, 5), 0.5, 1e-6) << u;
  // A camera inside a box does not see that box.
  EXPECT_TRUE(std::isnan(DepthFromBoxes(K, X_WC, {Box({0, 0, 1}, {0.5, 0.5, 0.5})}).at(32, 24)));
}

TEST(DepthFromBoxesTest, BadBoxesAndPosesAreErrors) {
  const CameraIntrinsics K = CameraIntrinsics::FromHorizontalFov(8, 6, 1.0);
  EXPECT_THROW(DepthFromBoxes(K, Pose::Identity(), {Box({0, 0, 1}, {0.1, 0, 0.1})}), Error);
  EXPECT_THROW(DepthFromBoxes(K, Pose::Identity(), {Box({0, 0, NAN}, {0.1, 0.1, 0.1})}), Error);
  Pose bad = Pose::Identity();
  bad.translation().x() = NAN;
  EXPECT_THROW(DepthFromBoxes(K, bad, {}), Error);
}

TEST(DepthFromBoxesTest, PerceptionBoxesGiveTheReferenceViewsDepthWithinTheirPadding) {
  // The default scene: perception's boxes cast from the wrist goal pose against the simulator's own
  // depth render of the reference view (the true robot at the goal).
  Simulator sim(LoadScene(DefaultScenePath()));
  Segmenter segmenter;
  const PerceptionSimulationResult p = SegmentInSimulation(sim, segmenter);
  ASSERT_TRUE(p.segmentation.ok());
  const GoalSolutions goal = SolveGoalInBothModels(sim);
  ServoSimulationResult r;
  TakeReferenceAtGoal(sim, goal.q_true, {}, &r);
  const ImageF estimate = DepthFromBoxes(r.reference.intrinsics, sim.scene().goal_X_WC, p.segmentation.obstacles);
  std::vector<double> errors;
  int both = 0, truth_only = 0;
  for (int v = 0; v < estimate.height; v += 4)
    for (int u = 0; u < estimate.width; u += 4) {
      const float z = r.reference.depth.at(u, v), e = estimate.at(u, v);
      if (!std::isfinite(z) || r.reference.mask.at(u, v) == 0) continue;  // the gripper's own pixels: not the scene
      if (!std::isfinite(e)) {
        ++truth_only;
        continue;
      }
      ++both;
      errors.push_back(std::abs(double(e) - z));
    }
  ASSERT_GT(both, 5000);
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2], p90 = errors[errors.size() * 9 / 10];
  EXPECT_LT(median, 0.015) << "the boxes are padded by 1 cm";
  EXPECT_LT(p90, 0.05) << "median " << median;
  EXPECT_LT(truth_only, both / 4) << "the view is mostly the table and the objects";
}

}  // namespace
}  // namespace vsrrt
