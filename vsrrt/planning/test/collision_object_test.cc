#include "vsrrt/planning/collision_object.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/internal/collision_kernels.h"

namespace vsrrt {
namespace {

TEST(CollisionObject, DistanceToBoxCylinderSphere) {
  const CollisionObject box = MakeBox("b", Vector3(0.2, 0.4, 0.6), MakePose(Vector3(1, 0, 0), Vector3(0, 0, M_PI / 2)));
  EXPECT_DOUBLE_EQ(DistanceToCollisionObject(box, Vector3(1, 0, 0)), 0.0);
  // Rotated by 90 deg about z: the box's x extent (0.2) now lies along world y.
  EXPECT_NEAR(DistanceToCollisionObject(box, Vector3(1, 0.3, 0)), 0.2, 1e-12);
  EXPECT_NEAR(DistanceToCollisionObject(box, Vector3(1.5, 0, 0)), 0.3, 1e-12);
  EXPECT_NEAR(DistanceToCollisionObject(box, Vector3(1.3, 0.2, 0.4)), std::sqrt(0.1 * 0.1 + 0.1 * 0.1 + 0.1 * 0.1), 1e-12);

  const CollisionObject cyl = MakeCylinder("c", 0.1, 0.4, MakePose(Vector3(0, 0, 1)));
  EXPECT_NEAR(DistanceToCollisionObject(cyl, Vector3(0.3, 0, 1)), 0.2, 1e-12);
  EXPECT_NEAR(DistanceToCollisionObject(cyl, Vector3(0, 0, 1.5)), 0.3, 1e-12);
  EXPECT_NEAR(DistanceToCollisionObject(cyl, Vector3(0.4, 0, 1.6)), std::hypot(0.3, 0.4), 1e-12);
  EXPECT_DOUBLE_EQ(DistanceToCollisionObject(cyl, Vector3(0.05, 0.05, 1.1)), 0.0);

  const CollisionObject sph = MakeSphere("s", 0.25, Vector3(0, 1, 0));
  EXPECT_NEAR(DistanceToCollisionObject(sph, Vector3(0, 2, 0)), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(DistanceToCollisionObject(sph, Vector3(0, 1.1, 0)), 0.0);
}

TEST(CollisionObject, ConvexMeshIsASolidWhileAPlainMeshIsASurface) {
  // The hull of a 0.2 m cube's corners and interior points, posed at (1, 0, 0) and turned about z.
  TriangleMesh points;
  for (int c = 0; c < 8; ++c) points.vertices.emplace_back(0.2 * (c & 1) - 0.1, 0.2 * ((c >> 1) & 1) - 0.1, 0.2 * ((c >> 2) & 1) - 0.1);
  for (int i = 0; i < 20; ++i) points.vertices.emplace_back(0.009 * i - 0.09, 0.05, -0.03);
  const Pose X_WO = MakePose(Vector3(1, 0, 0), Vector3(0, 0, 0.3));
  const CollisionObject hull = MakeConvexMesh("hull", points, X_WO, 0.01);
  ASSERT_TRUE(hull.convex);
  EXPECT_EQ(hull.mesh->vertices.size(), 8u);
  const CollisionObject box = MakeBox("box", Vector3(0.2, 0.2, 0.2), X_WO);
  const CollisionObject surface = MakeMesh("surface", hull.mesh, X_WO);
  // Distances equal the box's everywhere (0 inside the solid, to the surface for the plain mesh).
  for (const Vector3& p_O : {Vector3(0, 0, 0), Vector3(0.05, -0.02, 0.03), Vector3(0.3, 0, 0), Vector3(0.15, 0.2, -0.3)}) {
    const Vector3 p_W = X_WO * p_O;
    EXPECT_NEAR(DistanceToCollisionObject(hull, p_W), DistanceToCollisionObject(box, p_W), 1e-9) << p_O.transpose();
  }
  EXPECT_NEAR(DistanceToCollisionObject(surface, X_WO.translation()), 0.1, 1e-9);
  // A 2 cm sphere wholly inside: the solid hull is hit (sphere checker and FCL), the surface is not.
  const Vector3 centre = X_WO.translation();
  EXPECT_TRUE(internal::SphereHits(internal::Compile(hull, 0), centre, 0.02));
  EXPECT_FALSE(internal::SphereHits(internal::Compile(surface, 0), centre, 0.02));
  EXPECT_TRUE(FclPenetration(MakeSphere("s", 0.02, centre), hull).has_value());
  // The padding reaches 1 cm out: a 2 cm sphere 2.5 cm from a face touches it, 3.5 cm does not.
  EXPECT_TRUE(internal::SphereHits(internal::Compile(hull, 0), X_WO * Vector3(0.125, 0, 0), 0.02));
  EXPECT_FALSE(internal::SphereHits(internal::Compile(hull, 0), X_WO * Vector3(0.135, 0, 0), 0.02));
  EXPECT_EQ(ToJson(hull)["convex"], true);
  // Flat vertices have no solid hull: the message names the obstacle.
  TriangleMesh flat;
  flat.vertices = {Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(0, 1, 0), Vector3(1, 1, 0)};
  try {
    MakeConvexMesh("flat_one", flat, Pose::Identity());
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("flat_one"), std::string::npos) << e.what();
  }
}

TEST(CollisionObject, ValidateNamesTheBadValue) {
  CollisionObject o = MakeBox("crate", Vector3(0.1, -0.2, 0.1), Pose::Identity());
  try {
    ValidateCollisionObject(o, "test");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("crate"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-0.2"), std::string::npos) << e.what();
  }
  o = MakeSphere("ball", 0.1, Vector3(NAN, 0, 0));
  EXPECT_THROW(ValidateCollisionObject(o), Error);
  o = MakeCylinder("can", 0.1, 0.2, Pose::Identity(), -0.01);
  EXPECT_THROW(ValidateCollisionObject(o), Error);
  o = MakeCylinder("can", 0.1, 0.2, Pose::Identity());
  o.X_WO.linear() *= 2;  // not a rotation
  EXPECT_THROW(ValidateCollisionObject(o), Error);
}

TEST(CollisionObject, JsonRoundTrip) {
  const std::vector<CollisionObject> in = {
      MakeBox("table", Vector3(0.8, 1.4, 0.04), MakePose(Vector3(0.8, 0, -0.21), Vector3(0.1, 0.2, 0.3)), 0.01),
      MakeCylinder("can", 0.04, 0.16, MakePose(Vector3(0.6, 0.4, -0.11))),
      MakeSphere("ball", 0.05, Vector3(0.5, -0.2, 0.0), 0.02)};
  const auto out = CollisionObjectsFromJson(nlohmann::json::parse(CollisionObjectsToJson(in).dump()), "test");
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].name, in[i].name);
    EXPECT_EQ(out[i].type, in[i].type);
    EXPECT_TRUE(out[i].size.isApprox(in[i].size, 1e-12));
    EXPECT_TRUE(out[i].X_WO.isApprox(in[i].X_WO, 1e-12));
    EXPECT_DOUBLE_EQ(out[i].padding, in[i].padding);
  }
}

TEST(CollisionObject, JsonBadInputIsNamed) {
  const auto expect_error = [](const std::string& text, const std::string& needle) {
    try {
      CollisionObjectsFromJson(nlohmann::json::parse(text), "obstacles.json");
      FAIL() << "expected an error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("obstacles.json"), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"objects": []})", "not an obstacle file");
  expect_error(R"([{"name": "a", "type": "cone", "radius": 1}])", "cone");
  expect_error(R"([{"name": "a", "type": "box", "size": [1, 2]}])", "size");
  expect_error(R"([{"name": "a", "type": "cylinder", "radius": 0.1}])", "length");
  expect_error(R"([{"name": "a", "type": "sphere", "radius": 0.1}, {"name": "a", "type": "sphere", "radius": 0.2}])",
               "duplicate");
  expect_error(R"([{"name": "a", "type": "sphere", "radius": 0.1, "pose": {"position": [0, "x", 0]}}])", "position");
  expect_error(R"([{"name": "a", "type": "box", "size": [1, 1, 0]}])", "size z");
  expect_error(R"({"frame": "camera", "obstacles": []})", "camera");
}

TEST(CollisionObject, ReadsPerceptionObstacleFiles) {
  // What vsrrt segment writes (perception's ObstaclesToJson): boxes with "shape", "id" and "kind".
  const auto objects = CollisionObjectsFromJson(nlohmann::json::parse(R"({"replace_all": true, "frame": "world",
      "obstacles": [{"id": 0, "kind": "table", "name": "table", "shape": "box", "size": [0.8, 1.4, 0.04],
                     "pose": {"position": [0.8, 0, -0.21], "quaternion_wxyz": [1, 0, 0, 0], "rpy": [0, 0, 0]}}]})"),
                                                "obstacles.json", 0.01);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].name, "table");
  EXPECT_EQ(objects[0].type, ShapeType::kBox);
  EXPECT_DOUBLE_EQ(objects[0].padding, 0.01);
}

TEST(CollisionObject, LoadObstaclesJsonNamesTheFile) {
  EXPECT_THROW(LoadCollisionObjectsJson("/nonexistent/obstacles.json"), Error);
  const std::string path = (std::filesystem::temp_directory_path() / "vsrrt_obstacle_test.json").string();
  {
    std::ofstream out(path);
    out << "{ not json";
  }
  try {
    LoadCollisionObjectsJson(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  {
    std::ofstream out(path);
    out << R"({"obstacles": [{"name": "box", "type": "box", "size": [0.1, 0.2, 0.3],
               "pose": {"position": [1, 2, 3], "rpy": [0, 0, 1.5707963267948966]}}]})";
  }
  const auto obstacles = LoadCollisionObjectsJson(path, 0.02);
  ASSERT_EQ(obstacles.size(), 1u);
  EXPECT_DOUBLE_EQ(obstacles[0].padding, 0.02);
  EXPECT_NEAR((obstacles[0].X_WO.linear() * Vector3::UnitX() - Vector3::UnitY()).norm(), 0, 1e-12);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vsrrt
