#pragma once
// What perception hands to planning: box obstacles with replace-all semantics (every call publishes
// the complete set; the planning scene removes the old ones first, as in the paper).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/common/geometry.h"

namespace vsrrt {

enum class ObstacleKind { kTable, kObject };

/// A box obstacle in the input cloud's frame (the world for depth images).
struct Obstacle {
  int id = 0;                       ///< 0 = the table, 1.. = objects (by decreasing point count).
  ObstacleKind kind = ObstacleKind::kObject;
  std::string name;                 ///< "table", "object_1", ...
  Pose X_FB = Pose::Identity();     ///< Pose of the box centre [m].
  Vector3 size = Vector3::Zero();   ///< Full extents along the box axes [m].
};

std::string to_string(ObstacleKind kind);

/// {"replace_all": true, "frame": frame, "obstacles": [{id, kind, name, pose, size}, ...]}.
nlohmann::json ObstaclesToJson(const std::vector<Obstacle>& obstacles, const std::string& frame);

}  // namespace vsrrt
