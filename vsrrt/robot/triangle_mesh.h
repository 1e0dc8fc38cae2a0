#pragma once
// Triangle meshes of robot links (URDF <mesh> geometry): loading STL, DAE and OBJ files through assimp,
// bounds, and the convex hull as half-spaces. No assimp or qhull type leaves the .cc.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vsrrt/common/geometry.h"

namespace vsrrt {

/// A half-space n . p <= offset (n unit, pointing out of the solid) [m].
struct HalfSpace {
  Vector3 normal = Vector3::UnitZ();
  double offset = 0;
};

/// Triangles in the frame of the shape that holds them [m] (scale applied).
struct TriangleMesh {
  std::vector<Vector3> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< Vertex indices, counter-clockwise seen from outside when the file says so.

  /// Axis-aligned bounds of the vertices; both zero for an empty mesh.
  Vector3 min() const;
  Vector3 max() const;
  /// Total area of the triangles [m^2].
  double Area() const;
};

/// Loads the triangles of every mesh in a file (STL, DAE, OBJ and the other formats assimp reads), with
/// the file's node transforms applied and each vertex multiplied by `scale` (URDF's per-axis scale).
/// Vertices at the same position are merged; degenerate triangles are dropped.
/// @throws vsrrt::Error naming the file when it is missing, unreadable, not a mesh assimp knows, or holds
/// no triangles, or when a vertex is not finite.
TriangleMesh LoadTriangleMesh(const std::string& path, const Vector3& scale = Vector3::Ones());

/// The convex hull of the vertices as half-spaces (qhull); a point p is inside the hull when
/// n . p <= offset for every one. Coplanar facets are merged.
/// @throws vsrrt::Error (naming `what`) when the vertices span less than three dimensions (a flat or
/// degenerate mesh) or are fewer than four.
std::vector<HalfSpace> ConvexHullHalfSpaces(const std::vector<Vector3>& vertices, const std::string& what = "mesh");

/// The convex hull of `points` as a closed triangle mesh (qhull, triangulated): its vertices are the
/// hull's corners among `points`, each triangle wound counter-clockwise seen from outside.
/// @throws vsrrt::Error (naming `what`) as ConvexHullHalfSpaces.
TriangleMesh ConvexHullMesh(const std::vector<Vector3>& points, const std::string& what = "points");

}  // namespace vsrrt
