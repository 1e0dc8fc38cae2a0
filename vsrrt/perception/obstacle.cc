#include "vsrrt/perception/obstacle.h"

#include "vsrrt/common/file_io.h"

namespace vsrrt {

std::string to_string(ObstacleKind kind) { return kind == ObstacleKind::kTable ? "table" : "object"; }

nlohmann::json ObstaclesToJson(const std::vector<Obstacle>& obstacles, const std::string& frame) {
  nlohmann::json list = nlohmann::json::array();
  for (const Obstacle& o : obstacles)
    list.push_back({{"id", o.id},
                    {"kind", to_string(o.kind)},
                    {"name", o.name},
                    {"shape", "box"},
                    {"pose", ToJson(o.X_FB)},
                    {"size", ToJson(o.size)}});
  return {{"replace_all", true}, {"frame", frame}, {"obstacles", list}};
}

}  // namespace vsrrt
