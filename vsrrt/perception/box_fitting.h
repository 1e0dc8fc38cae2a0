#pragma once
// Boxes from points resting on a plane: the table (rectangle of its inliers, a slab below the top) and
// each object cluster (oriented: yawed about the plane normal by the minimum-area footprint rectangle;
// axis-aligned in the cloud's frame), padded, extended down to the table top.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/perception/obstacle.h"

#include "vsrrt/perception/oriented_box.h"
#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

/// Right-handed frame of a plane: z = normal, x = the cloud frame's x axis projected on the plane
/// (its y axis when x is nearly normal), origin = the plane point nearest the frame origin.
Pose PlaneFrame(const Plane& plane);

/// One object cluster and its boxes, in the cloud's frame.
struct ObjectCluster {
  int id = 0;                  ///< 1-based, the obstacle id.
  int num_points = 0;
  Vector3 centroid = Vector3::Zero();  ///< [m]
  double height = 0;           ///< Top of the cluster above the table plane [m].
  OrientedBox oriented;        ///< The fit (no padding): yaw about the normal, bottom on the table, robust extents.
  OrientedBox oriented_padded; ///< The obstacle: `oriented` grown by the padding, and by more where a point sticks out.
  AxisAlignedBox aabb;         ///< Axis-aligned box of the points (and their feet on the table), no padding.
  AxisAlignedBox aabb_padded;  ///< `aabb` grown by the padding.
};

/// Fits the boxes of the cluster points[indices] resting on `table` (params: padding, extend_to_table,
/// hull_bin, trim_fraction). The footprint's yaw comes from the minimum-area rectangle of the hull of
/// at most 16384 evenly strided points (bucketed by hull_bin). The fitted box's sides and top are
/// the trim_fraction / 1 - trim_fraction quantiles of the points along its axes (robust to depth
/// noise); the padded box contains every point of the cluster. @pre indices not empty, points finite.
ObjectCluster FitObjectBoxes(PointSpan points, const std::vector<int>& indices,
                             const Plane& table, const BoxParams& params);

/// The table obstacle: the minimum-area rectangle of the inliers in the plane (grown by
/// params.padding), top on the plane, `params.thickness` thick. @pre inliers not empty.
OrientedBox FitTableBox(PointSpan points, const std::vector<int>& inliers,
                        const Plane& table, const TableParams& params, double hull_bin);

/// FitObjectBoxes of every cluster, in order; the k-th object gets id k + 1.
std::vector<ObjectCluster> FitObjects(PointSpan points,
                                      const std::vector<std::vector<int>>& clusters, const Plane& table,
                                      const BoxParams& params);

/// The replace-all obstacle list: the table (id 0, when there is a `table_box`), then one obstacle per
/// object with its id (`oriented_padded`, or `aabb_padded` for kAxisAligned), named "object_<id>".
std::vector<Obstacle> MakeObstacles(const std::optional<OrientedBox>& table_box,
                                    const std::vector<ObjectCluster>& objects, ObstacleBoxType type);

}  // namespace vsrrt
