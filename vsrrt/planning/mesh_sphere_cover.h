#pragma once
// Spheres covering a triangle mesh for the sphere collision checker: conservative (every point of the
// mesh's surface, so every vertex, is inside a sphere) with a bounded excess (no point of any sphere is
// farther than `max_excess` from the mesh's solid).

#include <vector>

#include "vsrrt/common/geometry.h"
#include "vsrrt/planning/triangle_bvh.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {

/// A sphere in the mesh's frame.
struct MeshSphere {
  Vector3 center = Vector3::Zero();  ///< [m]
  double radius = 0;                 ///< [m]
};

/// The solid a closed mesh bounds, for building approximations and checking them: the distance to its
/// surface (through a BVH) and whether a point is inside: for a watertight mesh the majority of three
/// rays' crossing parities (through the BVH), else the generalized winding number > 1/2 (robust to holes
/// and stray open triangles; brute force over the triangles). The mesh must outlive it.
class MeshSolid {
 public:
  explicit MeshSolid(const TriangleMesh& mesh);
  /// Distance [m] from p to the nearest triangle.
  double SurfaceDistance(const Vector3& p) const;
  /// True when p is inside the solid.
  bool Contains(const Vector3& p) const;
  /// Distance [m] from p to the solid: 0 inside, else SurfaceDistance.
  double Distance(const Vector3& p) const { return Contains(p) ? 0.0 : SurfaceDistance(p); }

 private:
  const TriangleMesh& mesh_;
  TriangleBvh bvh_;
  bool watertight_ = false;
};

/// Covers `mesh` with spheres: its surface is cut into small triangles (edges at most `max_excess`), and
/// while one is not covered, a sphere grows from it inwards along its normal, as large as the excess
/// bound allows (centre c inside the solid at distance d from the surface: radius d + max_excess; outside
/// at distance d: max_excess - d), keeping the largest that still contains it. Spheres made redundant by
/// later ones are dropped. Deterministic.
/// @pre max_excess > 0. @throws vsrrt::Error when it is not, or the mesh has no triangles.
std::vector<MeshSphere> CoverMeshWithSpheres(const TriangleMesh& mesh, double max_excess);

}  // namespace vsrrt
