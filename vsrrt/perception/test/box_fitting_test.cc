#include "vsrrt/perception/box_fitting.h"

#include <random>

#include <gtest/gtest.h>

#include "vsrrt/perception/synthetic_scene.h"

namespace vsrrt {
namespace {

// Points on the top and two sides of a box standing on z = 0 (as a camera would see it), yawed.
std::vector<Eigen::Vector3f> BoxSurface(const Vector3& size, double yaw, const Vector3& centre_xy, int n, double noise,
                                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> g(0, noise);
  const Pose X = MakePose(Vector3(centre_xy.x(), centre_xy.y(), size.z() / 2), Vector3(0, 0, yaw));
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < n; ++i) {
    Vector3 p(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
    switch (i % 3) {
      case 0: p.z() = size.z() / 2; break;   // top
      case 1: p.x() = size.x() / 2; break;   // +x side
      case 2: p.y() = -size.y() / 2; break;  // -y side
    }
    pts.push_back((X * p + Vector3(g(rng), g(rng), g(rng))).cast<float>());
  }
  return pts;
}

std::vector<int> All(std::size_t n) {
  std::vector<int> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = int(i);
  return idx;
}

TEST(BoxFittingTest, PlaneFrameIsRightHandedOnThePlane) {
  const Plane plane{Vector3(0.1, -0.2, 1).normalized(), 0.3};
  const Pose X = PlaneFrame(plane);
  EXPECT_TRUE(X.linear().col(2).isApprox(plane.normal));
  EXPECT_NEAR(X.linear().determinant(), 1, 1e-12);
  EXPECT_NEAR(plane.SignedDistance(X.translation()), 0, 1e-12);
}

TEST(BoxFittingTest, RecoversAYawedBoxOnTheTable) {
  const Vector3 size(0.12, 0.2, 0.15);
  const auto pts = BoxSurface(size, 0.3, Vector3(0.5, -0.1, 0), 6000, 0.0, 1);
  BoxParams params;
  params.trim_fraction = 0;
  const ObjectCluster c = FitObjectBoxes(pts, All(pts.size()), Plane{Vector3::UnitZ(), 0}, params);
  const OrientedBox truth{MakePose(Vector3(0.5, -0.1, 0.075), Vector3(0, 0, 0.3)), size};
  EXPECT_GT(BoxIoU(c.oriented, truth), 0.97);
  EXPECT_NEAR(c.height, 0.15, 1e-6);
  EXPECT_NEAR((c.oriented.X_FB * Vector3(0, 0, -c.oriented.size.z() / 2)).z(), 0, 1e-6);  // on the table
  for (const auto& p : pts) {
    EXPECT_TRUE(c.oriented_padded.Contains(p.cast<double>(), 1e-6));
    EXPECT_TRUE(c.aabb.Contains(p.cast<double>(), 1e-6));
  }
  EXPECT_NEAR(c.aabb.min.z(), 0, 1e-6);  // extended to the table
  EXPECT_NEAR(c.aabb_padded.max.z(), c.aabb.max.z() + params.padding, 1e-9);
}

TEST(BoxFittingTest, TrimmingResistsNoiseAndThePaddedBoxStillHoldsEveryPoint) {
  const Vector3 size(0.1, 0.1, 0.1);
  const auto pts = BoxSurface(size, -0.5, Vector3(0, 0, 0), 6000, 0.004, 2);
  const OrientedBox truth{MakePose(Vector3(0, 0, 0.05), Vector3(0, 0, -0.5)), size};
  BoxParams exact;
  exact.trim_fraction = 0;
  BoxParams trimmed;
  trimmed.trim_fraction = 0.002;
  const ObjectCluster a = FitObjectBoxes(pts, All(pts.size()), Plane{Vector3::UnitZ(), 0}, exact);
  const ObjectCluster b = FitObjectBoxes(pts, All(pts.size()), Plane{Vector3::UnitZ(), 0}, trimmed);
  EXPECT_GT(BoxIoU(b.oriented, truth), BoxIoU(a.oriented, truth));
  for (const auto& p : pts) EXPECT_TRUE(b.oriented_padded.Contains(p.cast<double>(), 1e-6));
}

TEST(BoxFittingTest, TableBoxSpansTheInliersBelowThePlane) {
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i <= 100; ++i)
    for (int k = 0; k <= 60; ++k) pts.emplace_back(0.4f + 0.008f * i, -0.3f + 0.01f * k, -0.19f);
  TableParams params;
  params.padding = 0.01;
  const OrientedBox table = FitTableBox(pts, All(pts.size()), Plane{Vector3::UnitZ(), 0.19}, params, 0.002);
  EXPECT_NEAR(table.size.x(), 0.8 + 0.02, 1e-4);
  EXPECT_NEAR(table.size.y(), 0.6 + 0.02, 1e-4);
  EXPECT_NEAR(table.size.z(), 0.04, 1e-9);
  EXPECT_NEAR(table.X_FB.translation().z(), -0.21, 1e-6);
  EXPECT_NEAR(table.X_FB.translation().x(), 0.8, 1e-4);
}

TEST(BoxFittingTest, MakeObstaclesListsTheTableThenTheObjects) {
  ObjectCluster c;
  c.id = 3;
  c.oriented_padded.size = Vector3(0.1, 0.2, 0.3);
  c.aabb_padded.min = Vector3(0, 0, 0);
  c.aabb_padded.max = Vector3(1, 2, 3);
  OrientedBox table;
  table.size = Vector3(1, 1, 0.04);
  const std::vector<Obstacle> oriented = MakeObstacles(table, {c}, ObstacleBoxType::kOriented);
  ASSERT_EQ(oriented.size(), 2u);
  EXPECT_EQ(oriented[0].kind, ObstacleKind::kTable);
  EXPECT_EQ(oriented[0].id, 0);
  EXPECT_EQ(oriented[1].name, "object_3");
  EXPECT_TRUE(oriented[1].size.isApprox(Vector3(0.1, 0.2, 0.3)));
  const std::vector<Obstacle> aligned = MakeObstacles(std::nullopt, {c}, ObstacleBoxType::kAxisAligned);
  ASSERT_EQ(aligned.size(), 1u);
  EXPECT_TRUE(aligned[0].size.isApprox(Vector3(1, 2, 3)));
  EXPECT_TRUE(aligned[0].X_FB.translation().isApprox(Vector3(0.5, 1, 1.5)));
}

}  // namespace
}  // namespace vsrrt
