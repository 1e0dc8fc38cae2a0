#include "vsrrt/planning/mesh_sphere_cover.h"

#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/triangle_bvh.h"

namespace vsrrt {
namespace {

// A closed box mesh of the given extents centred at the origin.
TriangleMesh BoxMesh(const Vector3& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z());
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A closed prism approximating a cylinder (n sides) of radius r and length l along z.
TriangleMesh PrismMesh(double r, double l, int n) {
  TriangleMesh m;
  for (int i = 0; i < n; ++i)
    for (double z : {-l / 2, l / 2}) m.vertices.emplace_back(r * std::cos(2 * M_PI * i / n), r * std::sin(2 * M_PI * i / n), z);
  const int bottom = static_cast<int>(m.vertices.size()), top = bottom + 1;
  m.vertices.emplace_back(0, 0, -l / 2);
  m.vertices.emplace_back(0, 0, l / 2);
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * ((i + 1) % n);
    m.triangles.push_back({a, b, a + 1});
    m.triangles.push_back({b, b + 1, a + 1});
    m.triangles.push_back({bottom, b, a});
    m.triangles.push_back({top, a + 1, b + 1});
  }
  return m;
}

// A uniformly random point on the mesh's surface.
Vector3 SurfacePoint(const TriangleMesh& m, std::mt19937_64& rng) {
  std::vector<double> area;
  double total = 0;
  for (const auto& t : m.triangles) {
    total += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    area.push_back(total);
  }
  std::uniform_real_distribution<double> u(0, 1);
  const auto it = std::lower_bound(area.begin(), area.end(), u(rng) * total);
  const auto& t = m.triangles[std::min<std::size_t>(it - area.begin(), m.triangles.size() - 1)];
  double a = u(rng), b = u(rng);
  if (a + b > 1) a = 1 - a, b = 1 - b;
  return m.vertices[t[0]] + a * (m.vertices[t[1]] - m.vertices[t[0]]) + b * (m.vertices[t[2]] - m.vertices[t[0]]);
}

void ExpectConservativeWithBoundedExcess(const TriangleMesh& mesh, double excess) {
  const std::vector<MeshSphere> spheres = CoverMeshWithSpheres(mesh, excess);
  ASSERT_FALSE(spheres.empty());
  const auto covered = [&](const Vector3& p) {
    for (const MeshSphere& s : spheres)
      if ((p - s.center).norm() <= s.radius) return true;
    return false;
  };
  for (const Vector3& v : mesh.vertices) EXPECT_TRUE(covered(v)) << v.transpose();
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20000; ++i) {
    const Vector3 p = SurfacePoint(mesh, rng);
    ASSERT_TRUE(covered(p)) << p.transpose();
  }
  // No point of a sphere is farther than the excess from the solid.
  const MeshSolid solid(mesh);
  std::normal_distribution<double> n;
  double worst = 0;
  for (const MeshSphere& s : spheres)
    for (int k = 0; k < 40; ++k) {
      const Vector3 d = Vector3(n(rng), n(rng), n(rng)).normalized();
      worst = std::max(worst, solid.Distance(s.center + s.radius * d));
    }
  EXPECT_LE(worst, excess + 1e-6);
}

TEST(MeshSphereCover, BoxAndPrismAreCoveredWithinTheExcess) {
  ExpectConservativeWithBoundedExcess(BoxMesh(Vector3(0.2, 0.1, 0.05)), 0.01);
  ExpectConservativeWithBoundedExcess(BoxMesh(Vector3(0.3, 0.02, 0.3)), 0.005);  // a thin plate
  ExpectConservativeWithBoundedExcess(PrismMesh(0.06, 0.25, 24), 0.01);
}

TEST(MeshSphereCover, FewerSpheresForALargerExcessAndDeterministic) {
  const TriangleMesh prism = PrismMesh(0.06, 0.25, 24);
  const auto fine = CoverMeshWithSpheres(prism, 0.005), coarse = CoverMeshWithSpheres(prism, 0.02);
  EXPECT_LT(coarse.size(), fine.size());
  const auto again = CoverMeshWithSpheres(prism, 0.02);
  ASSERT_EQ(again.size(), coarse.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(again[i].center, coarse[i].center);
  EXPECT_THROW(CoverMeshWithSpheres(prism, 0), Error);
  EXPECT_THROW(CoverMeshWithSpheres(TriangleMesh{}, 0.01), Error);
}

TEST(MeshSolid, InsideAndDistance) {
  const TriangleMesh box = BoxMesh(Vector3(0.2, 0.1, 0.05));
  const MeshSolid solid(box);
  EXPECT_TRUE(solid.Contains(Vector3(0.01, 0.02, 0.0)));
  EXPECT_FALSE(solid.Contains(Vector3(0.11, 0.0, 0.0)));
  EXPECT_NEAR(solid.SurfaceDistance(Vector3(0, 0, 0)), 0.025, 1e-12);
  EXPECT_NEAR(solid.Distance(Vector3(0, 0, 0)), 0.0, 1e-12);
  EXPECT_NEAR(solid.Distance(Vector3(0.13, 0, 0)), 0.03, 1e-12);
  // An open mesh (one face missing) still has an inside by its winding number.
  TriangleMesh open = box;
  open.triangles.pop_back();
  EXPECT_TRUE(MeshSolid(open).Contains(Vector3(0.0, 0.0, 0.0)));
}

TEST(TriangleBvh, AgreesWithBruteForce) {
  const TriangleMesh prism = PrismMesh(0.06, 0.25, 32);
  const TriangleBvh bvh(prism);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3 p(u(rng), u(rng), u(rng));
    double best = 1e9;
    for (const auto& t : prism.triangles)
      best = std::min(best, (p - ClosestPointOnTriangle(p, prism.vertices[t[0]], prism.vertices[t[1]], prism.vertices[t[2]])).squaredNorm());
    ASSERT_NEAR(bvh.SquaredDistance(p), best, 1e-15);
    const double r = 0.05;
    EXPECT_EQ(bvh.SphereIntersects(p, r), best < r * r);
    const bool inside = std::hypot(p.x(), p.y()) < 0.06 * std::cos(M_PI / 32) && std::abs(p.z()) < 0.125;
    if (std::sqrt(best) > 1e-6 && (inside || std::hypot(p.x(), p.y()) > 0.0601 || std::abs(p.z()) > 0.1251)) {
      EXPECT_EQ(bvh.Contains(p), inside) << p.transpose();
    }
  }
}

}  // namespace
}  // namespace vsrrt
