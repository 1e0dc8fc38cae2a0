#include "vsrrt/perception/obstacle_shapes.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/synthetic_scene.h"

namespace vsrrt {
namespace {

// Signed volume of a closed mesh (positive when wound outward).
double Volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6;
  return v;
}

// Watertight: every edge is shared by an even number of triangles (two; four where voxels touch along
// an edge only). Vertices are compared on a 1 um grid: faces built from different voxel centres meet
// within rounding.
bool Closed(const TriangleMesh& m) {
  using Key = std::array<long long, 3>;
  const auto key = [](const Vector3& v) {
    return Key{std::llround(v.x() * 1e6), std::llround(v.y() * 1e6), std::llround(v.z() * 1e6)};
  };
  std::map<std::pair<Key, Key>, int> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      Key a = key(m.vertices[t[k]]), b = key(m.vertices[t[(k + 1) % 3]]);
      if (b < a) std::swap(a, b);
      ++edges[{a, b}];
    }
  for (const auto& [e, n] : edges)
    if (n % 2 != 0) return false;
  return !edges.empty();
}

TEST(ObstacleShapes, ClusterHullFillsTheUnseenSideDownToTheTable) {
  // The front half of a cylinder's side (radius 5 cm, from z = 0.02 to 0.20) as a camera at -x sees it.
  std::vector<Eigen::Vector3f> points;
  std::vector<int> indices;
  for (int a = 0; a <= 36; ++a)
    for (int h = 0; h <= 18; ++h) {
      const double angle = M_PI / 2 + M_PI * a / 36;  // x <= 0
      points.emplace_back(0.05 * std::cos(angle), 0.05 * std::sin(angle), 0.02 + 0.01 * h);
      indices.push_back(int(points.size()) - 1);
    }
  const Plane table{Vector3::UnitZ(), 0.0};
  const TriangleMesh hull = ClusterHull(points, indices, table);
  EXPECT_TRUE(Closed(hull));
  // Reaches the table (z = 0), holds every point, and is the half cylinder (pi r^2 / 2 x 0.2 m) less
  // the polygon's chord error.
  EXPECT_NEAR(hull.min().z(), 0.0, 1e-6);  // float points
  EXPECT_NEAR(hull.max().z(), 0.20, 1e-6);
  const double half_cylinder = M_PI * 0.05 * 0.05 / 2 * 0.20;
  EXPECT_GT(Volume(hull), 0.99 * half_cylinder);
  EXPECT_LE(Volume(hull), half_cylinder);
  for (const auto& t : hull.triangles) {
    const Vector3 &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    const Vector3 n = (b - a).cross(c - a).normalized();
    for (const auto& p : points) EXPECT_LE(n.dot(p.cast<double>() - a), 1e-6);
  }
}

TEST(ObstacleShapes, VoxelSurfaceOfTwoCubesIsTheirOuterTenFaces) {
  OccupiedVoxels v;
  v.resolution = 0.1;
  v.centers = {Vector3(0.05, 0.05, 0.05), Vector3(0.15, 0.05, 0.05)};
  const TriangleMesh m = VoxelSurfaceMesh(v);
  EXPECT_EQ(m.triangles.size(), 20u);
  EXPECT_NEAR(m.Area(), 10 * 0.01, 1e-12);
  EXPECT_NEAR(Volume(m), 2 * 0.001, 1e-12);  // wound outward
  EXPECT_TRUE(Closed(m));
  EXPECT_TRUE(VoxelSurfaceMesh(OccupiedVoxels{}).triangles.empty());
}

TEST(ObstacleShapes, OccupancyMapMarksEveryHitAndClearsAlongTheRays) {
  // A 20 x 20 cm wall at x = 1 m seen from the origin, every 5 mm.
  std::vector<Eigen::Vector3f> points;
  std::vector<int> indices;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      points.emplace_back(1.0f, -0.1f + 0.005f * i, 0.3f + 0.005f * j);
      indices.push_back(int(points.size()) - 1);
    }
  OctomapParams params;
  params.resolution = 0.02;
  const OccupiedVoxels map = BuildOccupancyMap(points, indices, Vector3::Zero(), params);
  EXPECT_DOUBLE_EQ(map.resolution, 0.02);
  EXPECT_GT(map.free_leaves, 0);  // the rays' free space
  // Every point lies in an occupied voxel, and every occupied voxel holds a point (a one-voxel-thick wall).
  const auto in_voxel = [&](const Vector3& p, const Vector3& c) { return ((p - c).cwiseAbs().array() <= 0.01 + 1e-6).all(); };
  for (const auto& p : points) {
    bool found = false;
    for (const Vector3& c : map.centers) found = found || in_voxel(p.cast<double>(), c);
    EXPECT_TRUE(found) << p.transpose();
  }
  for (const Vector3& c : map.centers) {
    bool holds = false;
    for (const auto& p : points) holds = holds || in_voxel(p.cast<double>(), c);
    EXPECT_TRUE(holds) << c.transpose();
  }
  // Rays cut at 0.5 m insert nothing occupied.
  params.max_range = 0.5;
  EXPECT_TRUE(BuildOccupancyMap(points, indices, Vector3::Zero(), params).centers.empty());
}

// The segmenter's obstacle models on the synthetic tabletop, against its ground truth.
TEST(ObstacleShapes, SegmenterPublishesHullsAndAnOccupancyMapOfTheTruth) {
  const SyntheticScene scene = SyntheticScene::DefaultTabletop();
  const SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  const SyntheticFrame frame = RenderSynthetic(scene, camera);

  SegmentationParams params;
  Segmenter boxes(params);
  const SegmentationResult b = boxes.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(b.ok()) << b.message;

  params.obstacles = ObstacleModel::kHulls;
  Segmenter hulls(params);
  const SegmentationResult h = hulls.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(h.ok()) << h.message;
  ASSERT_EQ(h.obstacles.size(), b.obstacles.size());
  EXPECT_FALSE(h.obstacles[0].mesh);  // the table stays a box
  double hull_volume = 0, box_volume = 0;
  for (std::size_t k = 1; k < h.obstacles.size(); ++k) {
    const Obstacle& o = h.obstacles[k];
    ASSERT_TRUE(o.mesh && o.convex) << o.name;
    EXPECT_DOUBLE_EQ(o.padding, params.box.padding);
    EXPECT_NEAR(o.mesh->min().z(), -0.19, 0.003) << o.name;  // down to the table top
    hull_volume += Volume(*o.mesh);
    box_volume += h.objects[k - 1].oriented.volume();
  }
  // Tighter than the (unpadded) boxes: the cans are cylinders.
  EXPECT_LT(hull_volume, 0.95 * box_volume);
  // Every point of the hull lies within 1 cm of a true object (its base on the table included).
  for (std::size_t k = 1; k < h.obstacles.size(); ++k)
    for (const Vector3& v : h.obstacles[k].mesh->vertices) {
      double nearest = 1e9;
      for (const SyntheticShape& s : scene.shapes)
        if (s.truth >= 0) nearest = std::min(nearest, SignedDistance(s, v));
      EXPECT_LT(nearest, 0.01) << h.obstacles[k].name << " " << v.transpose();
    }

  params.obstacles = ObstacleModel::kOctomap;
  Segmenter octomap(params);
  const SegmentationResult m = octomap.SegmentDepth(frame.depth, camera.intrinsics, camera.X_WC);
  ASSERT_TRUE(m.ok()) << m.message;
  ASSERT_EQ(m.obstacles.size(), 2u);  // the table and the map
  EXPECT_EQ(m.obstacles[1].name, "octomap");
  ASSERT_TRUE(m.obstacles[1].mesh);
  EXPECT_FALSE(m.obstacles[1].convex);
  EXPECT_TRUE(Closed(*m.obstacles[1].mesh));
  // The map's voxels (2 cm) sit on the true objects' surfaces: every corner within a voxel diagonal.
  for (const Vector3& v : m.obstacles[1].mesh->vertices) {
    double nearest = 1e9;
    for (const SyntheticShape& s : scene.shapes)
      if (s.truth >= 0) nearest = std::min(nearest, std::abs(SignedDistance(s, v)));
    EXPECT_LT(nearest, 0.02 * std::sqrt(3.0) + 1e-6) << v.transpose();
  }
  // Bad names are refused naming the value.
  EXPECT_THROW(ParseObstacleModel("spheres"), Error);
}

}  // namespace
}  // namespace vsrrt
