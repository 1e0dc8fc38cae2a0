#pragma once
// Collision objects (obstacles) of a planning scene: boxes, cylinders and spheres posed in the world,
// each with a padding, and their JSON form (the `--obstacles obstacles.json` file perception writes).
// Named after MoveIt's CollisionObject; perception's own box type is vsrrt::Obstacle.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/common/geometry.h"
#include "vsrrt/planning/triangle_bvh.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// "box", "cylinder", "sphere" or "mesh" (ShapeType comes from robot_model.h: the same shapes as URDF links).
std::string ShapeName(ShapeType type);

/// A static obstacle in the world frame W. Cylinders run along the z axis of their frame O. A mesh is
/// its surface (as FCL and MoveIt treat meshes): a sphere wholly inside a closed mesh does not touch it.
struct CollisionObject {
  CollisionObject() = default;
  /// A primitive (MakeMesh makes meshes).
  CollisionObject(std::string name, ShapeType type, const Vector3& size, const Pose& X_WO, double padding = 0)
      : name(std::move(name)), type(type), size(size), X_WO(X_WO), padding(padding) {}

  std::string name;                        ///< Unique within a scene; used in collision messages.
  ShapeType type = ShapeType::kBox;
  /// box: full extents; cylinder: (radius, length, 0); sphere: (radius, 0, 0) [m]; mesh: its bounding
  /// box's extents (informational).
  Vector3 size = Vector3::Zero();
  Pose X_WO = Pose::Identity();            ///< Pose of the obstacle's frame in world (a primitive's centre).
  double padding = 0;                      ///< Clearance kept around it [m]: the padded obstacle is the
                                           ///< set of points within `padding` of the solid (rounded).
  std::shared_ptr<const TriangleMesh> mesh;  ///< kMesh: its triangles in frame O [m].
  std::shared_ptr<const TriangleBvh> bvh;    ///< kMesh: their BVH (MakeMesh builds it).
  /// kMesh made by MakeConvexMesh: the hull's half-spaces in frame O. The mesh is then a solid: a point
  /// inside it is at distance 0 (a sphere wholly inside touches it).
  std::shared_ptr<const std::vector<HalfSpace>> convex;
  /// True when p_O (frame O) is inside the convex solid (false for any other obstacle).
  bool ConvexContains(const Vector3& p_O) const;
};

/// A box of full extents `size` [m] centred at X_WO.
CollisionObject MakeBox(const std::string& name, const Vector3& size, const Pose& X_WO, double padding = 0);
/// A cylinder of `radius` and `length` [m] along the z axis of X_WO, centred at its origin.
CollisionObject MakeCylinder(const std::string& name, double radius, double length, const Pose& X_WO, double padding = 0);
/// A sphere of `radius` [m] centred at p_WO.
CollisionObject MakeSphere(const std::string& name, double radius, const Vector3& p_WO, double padding = 0);

/// A triangle mesh in frame X_WO (its BVH built here). @throws vsrrt::Error when the mesh has no triangles.
CollisionObject MakeMesh(const std::string& name, std::shared_ptr<const TriangleMesh> mesh, const Pose& X_WO,
                         double padding = 0);

/// True when p is inside every half-space (n . p <= offset).
bool InsideHalfSpaces(const std::vector<HalfSpace>& planes, const Vector3& p);

/// A convex solid: the convex hull of `mesh`'s vertices in frame X_WO (e.g. perception's hull of a
/// cluster). Its triangles are the hull's (ConvexHullMesh), its inside counts as colliding.
/// @throws vsrrt::Error naming the obstacle when the vertices have no solid hull (flat, fewer than 4).
CollisionObject MakeConvexMesh(const std::string& name, const TriangleMesh& mesh, const Pose& X_WO, double padding = 0);

/// Checks sizes (> 0, finite; a mesh: its triangles and BVH present), pose (finite, orthonormal) and
/// padding (>= 0, finite).
/// @throws vsrrt::Error "`context`: obstacle 'NAME': ..." naming the offending value.
void ValidateCollisionObject(const CollisionObject& obstacle, const std::string& context = "obstacle");

/// Euclidean distance [m] from a point p_W to the (unpadded) solid; 0 when the point is inside (a mesh:
/// the distance to its surface, 0 inside a convex one).
double DistanceToCollisionObject(const CollisionObject& obstacle, const Vector3& p_W);

/// JSON {"name", "type", "size" | "radius" (+ "length") | "triangles" (a mesh's count, with "convex"),
/// "pose": {"position", "quaternion_wxyz"}, "padding"}.
nlohmann::json ToJson(const CollisionObject& obstacle);

/// JSON {"obstacles": [...]} of a list.
nlohmann::json CollisionObjectsToJson(const std::vector<CollisionObject>& obstacles);

/// Parses {"obstacles": [...]} (with an optional "frame", which must be "world" or "base") or a bare list,
/// e.g. perception's obstacles.json. Each entry: "name", "type" or "shape" (box | cylinder | sphere),
/// box "size": [x, y, z] full extents, cylinder "radius" and "length" (along its z), sphere "radius" [m];
/// "pose": {"position": [x, y, z], and "quaternion_wxyz": [w, x, y, z] or "rpy": [r, p, y] [rad]}
/// (absent: identity); "padding" [m] (absent: `default_padding`).
/// @throws vsrrt::Error naming `context`, the entry and the field on any problem.
std::vector<CollisionObject> CollisionObjectsFromJson(const nlohmann::json& json, const std::string& context,
                                        double default_padding = 0);

/// Reads CollisionObjectsFromJson from a file. @throws vsrrt::Error naming the file.
std::vector<CollisionObject> LoadCollisionObjectsJson(const std::string& path, double default_padding = 0);

}  // namespace vsrrt
