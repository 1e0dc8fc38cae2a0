#pragma once
// Boxes (oriented and axis-aligned), 2D convex hulls and minimum-area rectangles (OpenCV's; measured
// before the switch: as fast as the monotone chain + calipers written here before, or faster, e.g. 100
// vs 231 us for 1000 points, same areas to 1e-9), and the exact
// intersection volume / IoU of two oriented boxes (convex polyhedron clipping).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"

namespace vsrrt {

/// A box of full extents `size` [m] centred at X_FB's origin, axes along X_FB's rotation, in frame F.
struct OrientedBox {
  Pose X_FB = Pose::Identity();
  Vector3 size = Vector3::Zero();

  double volume() const { return size.x() * size.y() * size.z(); }
  /// True when p_F lies inside the box grown by `margin` [m] on every side.
  bool Contains(const Vector3& p_F, double margin = 0) const;
  /// The 8 corners in F; index bits (x, y, z) = (i & 1, i & 2, i & 4) select +half extents.
  std::array<Vector3, 8> Corners() const;
};

/// An axis-aligned box [min, max] in frame F [m].
struct AxisAlignedBox {
  Vector3 min = Vector3::Zero();
  Vector3 max = Vector3::Zero();

  Vector3 size() const { return max - min; }
  Vector3 center() const { return (min + max) / 2; }
  double volume() const { return size().prod(); }
  bool Contains(const Vector3& p_F, double margin = 0) const;
  /// The same box as an OrientedBox with identity rotation.
  OrientedBox ToOriented() const;
};

/// A rectangle in a plane: centre, unit direction of its first side, full side lengths.
struct Rectangle2 {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();  ///< Unit direction of `size.x()`.
  Eigen::Vector2d size = Eigen::Vector2d::Zero();
  double area() const { return size.x() * size.y(); }
};

/// Convex hull (counter-clockwise, first point not repeated) by OpenCV's cv::convexHull, O(n log n); the
/// hull's points are input points. Fewer than 3 distinct points give what there is.
std::vector<Eigen::Vector2d> ConvexHull2(std::vector<Eigen::Vector2d> points);

/// A subset of `points` whose hull is within `bin` [m] of the hull of all points: per x-bucket of
/// width `bin`, the points of least and greatest y. O(n); a cheap prefilter for ConvexHull2.
std::vector<Eigen::Vector2d> HullCandidates(const std::vector<Eigen::Vector2d>& points, double bin);

/// Minimum-area enclosing rectangle of points (a hull or any set: one side lies on a hull edge) by
/// OpenCV's cv::minAreaRect (rotating calipers), to float precision about the points' centroid. Axis is
/// chosen with |angle| <= 45 deg from +x for a stable orientation. Empty gives a zero rectangle.
Rectangle2 MinAreaRectangle(const std::vector<Eigen::Vector2d>& points);

/// Volume [m^3] of the intersection of two oriented boxes in the same frame (exact, by clipping one
/// box's faces against the other's six half-spaces).
double IntersectionVolume(const OrientedBox& a, const OrientedBox& b);

/// Intersection over union of two oriented boxes in the same frame, in [0, 1] (0 when both are empty).
double BoxIoU(const OrientedBox& a, const OrientedBox& b);

}  // namespace vsrrt
