#include "vsrrt/perception/obstacle.h"

#include "vsrrt/common/file_io.h"

namespace vsrrt {

std::string to_string(ObstacleKind kind) { return kind == ObstacleKind::kTable ? "table" : "object"; }

Obstacle MakeBoxObstacle(int id, ObstacleKind kind, std::string name, const Pose& X_FB, const Vector3& size) {
  Obstacle o;
  o.id = id;
  o.kind = kind;
  o.name = std::move(name);
  o.X_FB = X_FB;
  o.size = size;
  return o;
}

nlohmann::json ObstaclesToJson(const std::vector<Obstacle>& obstacles, const std::string& frame) {
  nlohmann::json list = nlohmann::json::array();
  for (const Obstacle& o : obstacles) {
    nlohmann::json j = {{"id", o.id},
                        {"kind", to_string(o.kind)},
                        {"name", o.name},
                        {"shape", !o.mesh ? "box" : o.convex ? "hull" : "voxels"},
                        {"pose", ToJson(o.X_FB)},
                        {"size", ToJson(o.size)}};
    if (o.mesh) {
      j["triangles"] = o.mesh->triangles.size();
      j["padding"] = o.padding;
    }
    list.push_back(j);
  }
  return {{"replace_all", true}, {"frame", frame}, {"obstacles", list}};
}

}  // namespace vsrrt
