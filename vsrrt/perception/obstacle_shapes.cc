#include "vsrrt/perception/obstacle_shapes.h"

#include <array>
#include <cmath>
#include <unordered_set>

#include <octomap/OcTree.h>

namespace vsrrt {

TriangleMesh ClusterHull(PointSpan points, const std::vector<int>& indices, const Plane& table) {
  std::vector<Vector3> hull_input;
  hull_input.reserve(2 * indices.size());
  for (int i : indices) {
    const Vector3 p = points[i].cast<double>();
    hull_input.push_back(p);
    hull_input.push_back(table.Project(p));  // its foot on the table
  }
  return ConvexHullMesh(hull_input, "cluster hull");
}

OccupiedVoxels BuildOccupancyMap(PointSpan points, const std::vector<int>& indices,
                                 const Vector3& sensor_origin, const OctomapParams& params) {
  octomap::OcTree tree(params.resolution);
  octomap::Pointcloud scan;
  scan.reserve(indices.size());
  for (int i : indices) scan.push_back(points[i].x(), points[i].y(), points[i].z());
  const octomap::point3d origin(static_cast<float>(sensor_origin.x()), static_cast<float>(sensor_origin.y()),
                                static_cast<float>(sensor_origin.z()));
  tree.insertPointCloud(scan, origin, params.max_range);

  OccupiedVoxels out;
  out.resolution = tree.getResolution();
  const double half = out.resolution / 2;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) {
      ++out.free_leaves;
      continue;
    }
    // A pruned node covers (size / resolution)^3 leaves: split it back into leaf voxels.
    const double size = it.getSize();
    const int k = std::max(1, static_cast<int>(std::lround(size / out.resolution)));
    const Vector3 corner = Vector3(it.getX(), it.getY(), it.getZ()) - Vector3::Constant(size / 2);
    for (int x = 0; x < k; ++x)
      for (int y = 0; y < k; ++y)
        for (int z = 0; z < k; ++z)
          out.centers.push_back(corner + out.resolution * Vector3(x, y, z) + Vector3::Constant(half));
  }
  return out;
}

namespace {

struct CellHash {
  std::size_t operator()(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[0]) * 73856093u) ^ (static_cast<std::size_t>(c[1]) * 19349663u) ^
           (static_cast<std::size_t>(c[2]) * 83492791u);
  }
};

}  // namespace

TriangleMesh VoxelSurfaceMesh(const OccupiedVoxels& voxels) {
  TriangleMesh mesh;
  if (voxels.centers.empty()) return mesh;
  const double h = voxels.resolution;
  // Integer cells relative to the first voxel (every centre sits on the same grid).
  const Vector3 origin = voxels.centers.front();
  const auto cell_of = [&](const Vector3& c) {
    const Vector3 k = (c - origin) / h;
    return std::array<int, 3>{static_cast<int>(std::lround(k.x())), static_cast<int>(std::lround(k.y())),
                              static_cast<int>(std::lround(k.z()))};
  };
  std::unordered_set<std::array<int, 3>, CellHash> occupied;
  for (const Vector3& c : voxels.centers) occupied.insert(cell_of(c));
  for (const std::array<int, 3>& cell : occupied) {
    const Vector3 center = origin + h * Vector3(cell[0], cell[1], cell[2]);
    for (int axis = 0; axis < 3; ++axis) {
      for (int sign : {-1, 1}) {
        std::array<int, 3> next = cell;
        next[axis] += sign;
        if (occupied.count(next)) continue;
        // The face's corners: u, v span it so that (u x v) points along the outward normal.
        Vector3 n = Vector3::Zero(), u = Vector3::Zero(), v = Vector3::Zero();
        n[axis] = sign;
        u[(axis + 1) % 3] = 1;
        v[(axis + 2) % 3] = 1;
        if (sign < 0) std::swap(u, v);
        const Vector3 c = center + 0.5 * h * n;
        const int base = static_cast<int>(mesh.vertices.size());
        const Vector3 corners[4] = {c - 0.5 * h * (u + v), c + 0.5 * h * (u - v), c + 0.5 * h * (u + v),
                                    c + 0.5 * h * (v - u)};
        mesh.vertices.insert(mesh.vertices.end(), corners, corners + 4);
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
      }
    }
  }
  return mesh;
}

}  // namespace vsrrt
