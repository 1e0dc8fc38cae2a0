#pragma once
// What perception hands to planning: box obstacles (or hulls, or an occupancy map's surface) with replace-all semantics (every call publishes
// the complete set; the planning scene removes the old ones first, as in the paper).

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/common/geometry.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {

enum class ObstacleKind { kTable, kObject };

/// An obstacle in the input cloud's frame (the world for depth images): a box, or (obstacles: hulls |
/// octomap) a mesh whose bounding box X_FB, size still give.
struct Obstacle {
  int id = 0;                       ///< 0 = the table, 1.. = objects (by decreasing point count).
  ObstacleKind kind = ObstacleKind::kObject;
  std::string name;                 ///< "table", "object_1", ...
  Pose X_FB = Pose::Identity();     ///< Pose of the box centre [m].
  Vector3 size = Vector3::Zero();   ///< Full extents along the box axes [m].
  /// Null: the box is the obstacle. Otherwise its surface in frame F [m]: a convex hull (`convex`) or
  /// the occupied voxels' outer faces.
  std::shared_ptr<const TriangleMesh> mesh;
  bool convex = false;              ///< The mesh is a convex solid (its inside collides too).
  double padding = 0;               ///< Clearance to keep around the mesh [m] (a box's is in its size).
};

std::string to_string(ObstacleKind kind);

/// A box obstacle (no mesh) of full extents `size` [m] centred at X_FB.
Obstacle MakeBoxObstacle(int id, ObstacleKind kind, std::string name, const Pose& X_FB, const Vector3& size);

/// {"replace_all": true, "frame": frame, "obstacles": [{id, kind, name, shape (box | hull | voxels), pose,
/// size (+ triangles, padding for a mesh)}, ...]}.
nlohmann::json ObstaclesToJson(const std::vector<Obstacle>& obstacles, const std::string& frame);

}  // namespace vsrrt
