#include "vsrrt/perception/plane_fit.h"

#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "vsrrt/perception/pcl_reference.h"

namespace vsrrt {
namespace {

// A noisy horizontal table (z = 0.1, 1 m x 1 m), a larger vertical wall (x = 1.2), uniform clutter.
struct Scene {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> all;
};

Scene MakeScene(double table_tilt_rad = 0, int table_points = 20000, int wall_points = 30000) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::normal_distribution<float> noise(0.f, 0.002f);
  Scene s;
  const Eigen::Matrix3f tilt = AxisAngle(Vector3::UnitX(), table_tilt_rad).cast<float>();
  for (int i = 0; i < table_points; ++i)
    s.points.push_back(tilt * Eigen::Vector3f(0.8f + u(rng), u(rng), noise(rng)) + Eigen::Vector3f(0, 0, 0.1f));
  for (int i = 0; i < wall_points; ++i) s.points.emplace_back(1.2f + noise(rng), 2 * u(rng), 0.6f + u(rng));
  for (int i = 0; i < 5000; ++i) s.points.emplace_back(0.8f + u(rng), u(rng), 0.3f + u(rng));
  s.all.resize(s.points.size());
  std::iota(s.all.begin(), s.all.end(), 0);
  return s;
}

PlaneParams Constrained() {
  PlaneParams p;
  p.expected_normal = Vector3::UnitZ();
  p.max_normal_angle_deg = 10;
  return p;
}

TEST(PlaneFitTest, ConstrainedFindsTheTableNotTheBiggerWallAndAgreesWithPcl) {
  const Scene s = MakeScene();
  const PlaneParams params = Constrained();
  const PlaneFit ours = FitPlaneRansac(s.points, s.all, params, Vector3(2, 0, 1));
  const PlaneFit pcl = FitPlanePcl(s.points, s.all, params, Vector3(2, 0, 1));
  ASSERT_TRUE(ours.found);
  ASSERT_TRUE(pcl.found);
  EXPECT_LT(AngleBetweenDeg(ours.plane.normal, Vector3::UnitZ()), 0.2);
  EXPECT_NEAR(-ours.plane.offset, 0.1, 0.001);  // z = 0.1 with the normal up
  EXPECT_LT(AngleBetweenDeg(ours.plane.normal, pcl.plane.normal), 0.3);
  EXPECT_NEAR(ours.plane.offset, pcl.plane.offset, 0.002);
  EXPECT_NEAR(ours.num_inliers, pcl.num_inliers, 0.01 * pcl.num_inliers);
  EXPECT_GT(ours.num_inliers, 19000);
}

TEST(PlaneFitTest, UnconstrainedFindsTheDominantWallFacingTheSensor) {
  const Scene s = MakeScene();
  PlaneParams params;
  params.constrain_normal = false;
  const Vector3 sensor(0, 0, 0.5);  // in front of the wall (x < 1.2)
  const PlaneFit ours = FitPlaneRansac(s.points, s.all, params, sensor);
  const PlaneFit pcl = FitPlanePcl(s.points, s.all, params, sensor);
  ASSERT_TRUE(ours.found);
  ASSERT_TRUE(pcl.found);
  EXPECT_LT(AngleBetweenDeg(ours.plane.normal, -Vector3::UnitX()), 0.3);
  EXPECT_GT(ours.plane.SignedDistance(sensor), 0);
  EXPECT_LT(AngleBetweenDeg(ours.plane.normal, pcl.plane.normal), 0.3);
  EXPECT_NEAR(ours.plane.offset, pcl.plane.offset, 0.002);
}

TEST(PlaneFitTest, TiltWithinTheConstraintIsFoundBeyondItIsNot) {
  PlaneParams params = Constrained();
  params.min_inliers = 5000;
  const Scene tilted5 = MakeScene(5 * M_PI / 180, 20000, 0);
  const PlaneFit a = FitPlaneRansac(tilted5.points, tilted5.all, params);
  ASSERT_TRUE(a.found);
  EXPECT_NEAR(AngleBetweenDeg(a.plane.normal, Vector3::UnitZ()), 5, 0.2);
  const Scene tilted25 = MakeScene(25 * M_PI / 180, 20000, 0);
  const PlaneFit b = FitPlaneRansac(tilted25.points, tilted25.all, params);
  EXPECT_FALSE(b.found);
  EXPECT_FALSE(FitPlanePcl(tilted25.points, tilted25.all, params).found);
}

TEST(PlaneFitTest, DeterministicForASeedAndStableAcrossSeeds) {
  const Scene s = MakeScene();
  PlaneParams params = Constrained();
  const PlaneFit a = FitPlaneRansac(s.points, s.all, params);
  const PlaneFit b = FitPlaneRansac(s.points, s.all, params);
  EXPECT_EQ(a.plane.normal, b.plane.normal);
  EXPECT_EQ(a.plane.offset, b.plane.offset);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  for (std::uint64_t seed = 1; seed < 6; ++seed) {
    params.seed = seed;
    const PlaneFit c = FitPlaneRansac(s.points, s.all, params);
    EXPECT_LT(AngleBetweenDeg(a.plane.normal, c.plane.normal), 0.3) << seed;
    EXPECT_NEAR(a.plane.offset, c.plane.offset, 0.001) << seed;
  }
}

TEST(PlaneFitTest, TooFewPointsOrNoPlane) {
  std::vector<Eigen::Vector3f> pts{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0)};
  EXPECT_FALSE(FitPlaneRansac(pts, {0, 1}, PlaneParams{}).found);
  // Uniform clutter: the best "plane" has few inliers.
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Eigen::Vector3f> cube;
  for (int i = 0; i < 20000; ++i) cube.emplace_back(u(rng), u(rng), u(rng));
  std::vector<int> all(cube.size());
  std::iota(all.begin(), all.end(), 0);
  PlaneParams params = Constrained();
  params.min_inliers = 5000;
  const PlaneFit fit = FitPlaneRansac(cube, all, params);
  EXPECT_FALSE(fit.found);
  EXPECT_LT(fit.num_inliers, 1000);
}

TEST(PlaneFitTest, LeastSquaresAndHelpers) {
  std::vector<Eigen::Vector3f> pts{{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const Plane p = FitPlaneLeastSquares(pts, {0, 1, 2, 3}, Vector3::UnitZ());
  EXPECT_TRUE(p.normal.isApprox(Vector3::UnitZ(), 1e-9));
  EXPECT_NEAR(p.offset, -1, 1e-9);
  EXPECT_NEAR(p.SignedDistance(Vector3(5, 5, 3)), 2, 1e-9);
  EXPECT_TRUE(p.Project(Vector3(5, 5, 3)).isApprox(Vector3(5, 5, 1)));
  const Plane flipped = OrientPlane(p, -Vector3::UnitZ());
  EXPECT_TRUE(flipped.normal.isApprox(-Vector3::UnitZ()));
  EXPECT_NEAR(flipped.SignedDistance(Vector3(0, 0, 0)), 1, 1e-9);
  EXPECT_NEAR(AngleBetweenDeg(Vector3::UnitX(), Vector3::UnitY()), 90, 1e-9);
}

}  // namespace
}  // namespace vsrrt
