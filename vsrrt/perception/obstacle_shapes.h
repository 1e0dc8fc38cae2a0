#pragma once
// Obstacles beyond boxes (issue 15 (c)): the convex hull of a cluster filled down to the table, and an
// OctoMap occupancy map of the scene above the table, both as triangle meshes planning can check.
// No OctoMap or qhull type leaves the .cc.

#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {

/// The convex hull (frame of the points) of points[indices] and of their feet on `table` (each point
/// moved along the plane's normal onto it): the side a partial view does not see is filled down to the
/// table. @pre indices not empty, points finite, above the plane.
/// @throws vsrrt::Error when the points and their feet span no solid (a cluster lying in the plane).
TriangleMesh ClusterHull(PointSpan points, const std::vector<int>& indices, const Plane& table);

/// An occupancy map's occupied leaves, all of one edge length.
struct OccupiedVoxels {
  double resolution = 0;          ///< Edge [m].
  std::vector<Vector3> centers;   ///< Centres of the occupied leaf voxels [m] (pruned nodes split back).
  int free_leaves = 0;            ///< Leaves the rays marked free (pruned nodes counted once).
};

/// Inserts points[indices] into an OctoMap OcTree of params.resolution with rays cast from
/// `sensor_origin` (OcTree::insertPointCloud, rays cut at params.max_range), as MoveIt's occupancy map
/// updater does for each cloud, and returns its occupied voxels.
OccupiedVoxels BuildOccupancyMap(PointSpan points, const std::vector<int>& indices,
                                 const Vector3& sensor_origin, const OctomapParams& params);

/// The outer surface of a set of cubes (each face of a voxel whose neighbour there is free), two
/// triangles per face, wound counter-clockwise seen from outside. Empty when there are no voxels.
TriangleMesh VoxelSurfaceMesh(const OccupiedVoxels& voxels);

}  // namespace vsrrt
