#include "vsrrt/perception/oriented_box.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace vsrrt {
namespace {

OrientedBox Box(const Vector3& centre, const Vector3& size, double yaw = 0, const Vector3& rpy = Vector3::Zero()) {
  OrientedBox b;
  b.X_FB = MakePose(centre, rpy + Vector3(0, 0, yaw));
  b.size = size;
  return b;
}

// Monte Carlo estimate of the intersection volume (seeded).
double SampledIntersection(const OrientedBox& a, const OrientedBox& b, int samples) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int inside = 0;
  for (int i = 0; i < samples; ++i) {
    const Vector3 p = a.X_FB * Vector3(u(rng) * a.size.x(), u(rng) * a.size.y(), u(rng) * a.size.z());
    inside += b.Contains(p);
  }
  return a.volume() * inside / samples;
}

TEST(OrientedBoxTest, IouOfSimpleCases) {
  const OrientedBox a = Box(Vector3(1, 2, 3), Vector3(0.2, 0.4, 0.6), 0.3);
  EXPECT_NEAR(BoxIoU(a, a), 1.0, 1e-9);
  EXPECT_NEAR(IntersectionVolume(a, a), a.volume(), 1e-12);
  EXPECT_EQ(BoxIoU(a, Box(Vector3(5, 2, 3), Vector3(0.2, 0.4, 0.6))), 0.0);
  // Shifted by half its length along x: intersection 1/2, union 3/2.
  const OrientedBox c = Box(Vector3(0, 0, 0), Vector3(2, 1, 1));
  EXPECT_NEAR(BoxIoU(c, Box(Vector3(1, 0, 0), Vector3(2, 1, 1))), 1.0 / 3.0, 1e-9);
  // A box inside another: IoU = volume ratio.
  EXPECT_NEAR(BoxIoU(c, Box(Vector3(0.1, 0, 0), Vector3(1, 0.5, 0.5))), 0.125, 1e-9);
  // A unit square prism turned by 45 degrees about z: the overlap is a regular octagon of area 2(sqrt2 - 1).
  const OrientedBox s = Box(Vector3::Zero(), Vector3(1, 1, 1));
  const double octagon = 2 * (std::sqrt(2.0) - 1);
  EXPECT_NEAR(IntersectionVolume(s, Box(Vector3::Zero(), Vector3(1, 1, 1), M_PI / 4)), octagon, 1e-9);
}

TEST(OrientedBoxTest, IntersectionMatchesSamplingForRandomPoses) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const OrientedBox a = Box(Vector3(u(rng), u(rng), u(rng)) * 0.1, Vector3(0.3, 0.2, 0.25) + 0.1 * Vector3(u(rng), u(rng), u(rng)),
                              0, Vector3(u(rng), u(rng), u(rng)));
    const OrientedBox b = Box(Vector3(u(rng), u(rng), u(rng)) * 0.1, Vector3(0.25, 0.3, 0.2) + 0.1 * Vector3(u(rng), u(rng), u(rng)),
                              0, Vector3(u(rng), u(rng), u(rng)));
    const double exact = IntersectionVolume(a, b);
    EXPECT_NEAR(exact, SampledIntersection(a, b, 200000), 0.01 * a.volume()) << "trial " << trial;
    EXPECT_NEAR(exact, IntersectionVolume(b, a), 1e-9) << "trial " << trial;
  }
}

TEST(OrientedBoxTest, ContainsAndCorners) {
  const OrientedBox b = Box(Vector3(1, 0, 0), Vector3(2, 1, 0.5), M_PI / 2);
  EXPECT_TRUE(b.Contains(Vector3(1, 0.9, 0)));   // along the turned x axis
  EXPECT_FALSE(b.Contains(Vector3(1.9, 0, 0)));  // beyond the turned y half-extent
  EXPECT_TRUE(b.Contains(Vector3(1.49, 0, 0)));
  EXPECT_TRUE(b.Contains(Vector3(1.55, 0, 0), 0.1));
  for (const auto& c : b.Corners()) EXPECT_TRUE(b.Contains(c, 1e-9));
  const AxisAlignedBox a{Vector3(0, 0, 0), Vector3(1, 2, 3)};
  EXPECT_TRUE(a.Contains(Vector3(0.5, 1, 1)));
  EXPECT_FALSE(a.Contains(Vector3(1.5, 1, 1)));
  EXPECT_NEAR(a.ToOriented().volume(), 6, 1e-12);
}

TEST(OrientedBoxTest, HullAndMinimumAreaRectangleRecoverARotatedRectangle) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const double angle = 0.4;
  const Eigen::Rotation2Dd R(angle);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 5000; ++i) pts.push_back(Eigen::Vector2d(1, 2) + R * Eigen::Vector2d(0.3 * u(rng), 0.1 * u(rng)));
  // The rectangle's corners, so the fit is exact.
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) pts.push_back(Eigen::Vector2d(1, 2) + R * Eigen::Vector2d(0.15 * sx, 0.05 * sy));
  const auto hull = ConvexHull2(pts);
  EXPECT_EQ(hull.size(), 4u);
  const Rectangle2 rect = MinAreaRectangle(hull);
  // OpenCV works in float about the centroid: exact to ~1e-7 m.
  EXPECT_NEAR(rect.area(), 0.03, 1e-7);
  EXPECT_LT((rect.center - Eigen::Vector2d(1, 2)).norm(), 1e-6);
  EXPECT_NEAR(std::abs(rect.axis.dot(R * Eigen::Vector2d::UnitX())), 1.0, 1e-9);
  EXPECT_NEAR(rect.size.x(), 0.3, 1e-6);
  // The same rectangle from all the points as from their hull.
  const Rectangle2 direct = MinAreaRectangle(pts);
  EXPECT_NEAR(direct.area(), rect.area(), 1e-7);
  // The bucketed prefilter's hull stays within one bin of the full hull.
  const auto candidates = HullCandidates(pts, 0.002);
  EXPECT_LT(candidates.size(), pts.size() / 4);
  const Rectangle2 approx = MinAreaRectangle(ConvexHull2(candidates));
  EXPECT_NEAR(approx.size.x(), 0.3, 0.004);
  EXPECT_NEAR(approx.size.y(), 0.1, 0.004);
}

TEST(OrientedBoxTest, DegenerateHulls) {
  EXPECT_TRUE(ConvexHull2({}).empty());
  EXPECT_EQ(ConvexHull2({Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1)}).size(), 1u);
  const Rectangle2 r = MinAreaRectangle({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)});
  EXPECT_NEAR(r.area(), 0, 1e-12);
  EXPECT_NEAR(r.size.x(), 1, 1e-12);
}

}  // namespace
}  // namespace vsrrt
