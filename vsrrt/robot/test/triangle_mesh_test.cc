#include "vsrrt/robot/triangle_mesh.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/scratch_dir.h"

namespace vsrrt {
namespace {

namespace fs = std::filesystem;

// The 8 corners of the box [0, sx] x [0, sy] x [0, sz] and its 12 outward-facing triangles.
const double kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kFaces[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                           {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};

std::string WriteAsciiStl(const std::string& path, const Vector3& size) {
  std::ofstream out(path);
  out << "solid box\n";
  for (const auto& f : kFaces) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int v : f)
      out << "vertex " << kCorners[v][0] * size.x() << " " << kCorners[v][1] * size.y() << " " << kCorners[v][2] * size.z() << "\n";
    out << "endloop\nendfacet\n";
  }
  out << "endsolid box\n";
  return path;
}

std::string WriteObj(const std::string& path) {
  std::ofstream out(path);
  for (const auto& c : kCorners) out << "v " << c[0] << " " << c[1] << " " << c[2] << "\n";
  for (const auto& f : kFaces) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
  return path;
}

// A COLLADA file with one triangle in a node translated by (0, 0, 2) (the transform must be applied).
std::string WriteDae(const std::string& path) {
  std::ofstream(path) << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n"><translate>0 0 2</translate>
    <instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>)";
  return path;
}

class TriangleMeshTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = vsrrt::test::ScratchDir().string();
  }
  std::string dir_;
};

TEST_F(TriangleMeshTest, StlObjAndDaeLoadWithScaleAndNodeTransforms) {
  const TriangleMesh stl = LoadTriangleMesh(WriteAsciiStl(dir_ + "/box.stl", Vector3(0.2, 0.3, 0.4)), Vector3(1, 1, 2));
  EXPECT_EQ(stl.triangles.size(), 12u);
  EXPECT_EQ(stl.vertices.size(), 8u);  // STL repeats corners per face: merged by position
  EXPECT_TRUE(stl.min().isApprox(Vector3::Zero()));
  EXPECT_TRUE(stl.max().isApprox(Vector3(0.2, 0.3, 0.8), 1e-6));
  EXPECT_NEAR(stl.Area(), 2 * (0.2 * 0.3 + 0.2 * 0.8 + 0.3 * 0.8), 1e-6);

  const TriangleMesh obj = LoadTriangleMesh(WriteObj(dir_ + "/box.obj"));
  EXPECT_EQ(obj.triangles.size(), 12u);
  EXPECT_NEAR(obj.Area(), 6.0, 1e-9);

  const TriangleMesh dae = LoadTriangleMesh(WriteDae(dir_ + "/tri.dae"));
  ASSERT_EQ(dae.triangles.size(), 1u);
  EXPECT_NEAR(dae.min().z(), 2.0, 1e-9);
  EXPECT_NEAR(dae.Area(), 0.5, 1e-9);
}

TEST_F(TriangleMeshTest, BadFilesAreNamed) {
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(nothing thrown)");
  };
  EXPECT_NE(message([&] { LoadTriangleMesh(dir_ + "/missing.stl"); }).find("missing.stl"), std::string::npos);
  std::ofstream(dir_ + "/points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string no_triangles = message([&] { LoadTriangleMesh(dir_ + "/points.obj"); });
  EXPECT_NE(no_triangles.find("points.obj"), std::string::npos) << no_triangles;
  std::ofstream(dir_ + "/garbage.stl") << "this is not a mesh";
  EXPECT_NE(message([&] { LoadTriangleMesh(dir_ + "/garbage.stl"); }).find("garbage.stl"), std::string::npos);
}

TEST_F(TriangleMeshTest, ConvexHullContainsEveryVertexAndRejectsOutsidePoints) {
  const TriangleMesh box = LoadTriangleMesh(WriteAsciiStl(dir_ + "/hull.stl", Vector3(0.2, 0.3, 0.4)));
  const std::vector<HalfSpace> hull = ConvexHullHalfSpaces(box.vertices, "box");
  EXPECT_GE(hull.size(), 6u);
  for (const HalfSpace& h : hull) {
    EXPECT_NEAR(h.normal.norm(), 1.0, 1e-12);
    for (const Vector3& v : box.vertices) EXPECT_LE(h.normal.dot(v), h.offset + 1e-12);
  }
  const auto inside = [&](const Vector3& p) {
    for (const HalfSpace& h : hull)
      if (h.normal.dot(p) > h.offset + 1e-12) return false;
    return true;
  };
  EXPECT_TRUE(inside(Vector3(0.1, 0.15, 0.2)));
  EXPECT_FALSE(inside(Vector3(0.25, 0.15, 0.2)));
  EXPECT_FALSE(inside(Vector3(0.1, 0.15, -0.01)));
  // A flat set has no solid hull.
  EXPECT_THROW(ConvexHullHalfSpaces({Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 0)}), Error);
}

TEST_F(TriangleMeshTest, ConvexHullMeshIsClosedOutwardAndHoldsEveryPoint) {
  // Random points in a unit cube plus its corners: the hull is the cube (volume 1, area 6).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vector3> points;
  for (int i = 0; i < 300; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  for (int c = 0; c < 8; ++c) points.emplace_back(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  const TriangleMesh hull = ConvexHullMesh(points, "cube");
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_NEAR(hull.Area(), 6.0, 1e-9);
  // Outward winding: the divergence theorem gives +volume; every point is behind every face.
  double volume = 0;
  for (const auto& t : hull.triangles) {
    const Vector3 &a = hull.vertices[t[0]], &b = hull.vertices[t[1]], &c = hull.vertices[t[2]];
    volume += a.dot(b.cross(c)) / 6;
    const Vector3 n = (b - a).cross(c - a).normalized();
    for (const Vector3& p : points) EXPECT_LE(n.dot(p - a), 1e-9);
  }
  EXPECT_NEAR(volume, 1.0, 1e-9);
  // Every edge shared by exactly two triangles (closed).
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : hull.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  for (const auto& [edge, count] : edges) EXPECT_EQ(count, 2);
  EXPECT_THROW(ConvexHullMesh({Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 0)}), Error);
}

}  // namespace
}  // namespace vsrrt
