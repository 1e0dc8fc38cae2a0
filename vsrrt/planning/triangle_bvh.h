#pragma once
// A bounding-volume hierarchy (axis-aligned boxes) over a mesh's triangles, in the mesh's frame: the
// distance from a point to the surface, sphere-surface intersection and ray crossings in O(log n).

#include <array>
#include <vector>

#include "vsrrt/common/geometry.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {

/// The point of triangle abc nearest p (Ericson, Real-Time Collision Detection, 5.1.5).
Vector3 ClosestPointOnTriangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c);

/// Immutable after construction; queries are const and thread-safe.
class TriangleBvh {
 public:
  /// @throws vsrrt::Error when the mesh has no triangles.
  explicit TriangleBvh(const TriangleMesh& mesh);

  /// Squared distance [m^2] from p to the nearest point of any triangle (the surface: 0 only on it).
  double SquaredDistance(const Vector3& p) const;
  /// True when some triangle has a point closer to `center` than `radius` [m].
  bool SphereIntersects(const Vector3& center, double radius) const;
  /// Number of triangles the ray p + t d (t > 0) crosses.
  int RayCrossings(const Vector3& p, const Vector3& d) const;
  /// True when p is inside the closed surface: the majority of three rays' crossing parities.
  bool Contains(const Vector3& p) const;
  /// Bounds of the triangles.
  const Vector3& min() const { return nodes_.front().lo; }
  const Vector3& max() const { return nodes_.front().hi; }

 private:
  struct Node {
    Vector3 lo, hi;
    int left = -1, right = -1;  // children, or -1 for a leaf
    int begin = 0, end = 0;     // leaf: triangles_[begin, end)
  };
  int Build(int begin, int end);
  std::vector<std::array<Vector3, 3>> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace vsrrt
