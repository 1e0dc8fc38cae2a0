#include "apps/vsrrt/scene_obstacles.h"

#include <fmt/format.h>

namespace vsrrt::app {

std::vector<CollisionObject> SceneObstacles(const Scene& scene, double padding) {
  std::vector<CollisionObject> out;
  out.push_back(MakeBox("table", scene.table.size, scene.table.X_WT, padding));
  for (const SceneObject& o : scene.objects) {
    if (o.shape == ObjectShape::kCylinder)
      out.push_back(MakeCylinder(o.name, o.size.x() / 2, o.size.z(), o.X_WO, padding));
    else
      out.push_back(MakeBox(o.name, o.size, o.X_WO, padding));
  }
  const std::string context = fmt::format("scene '{}' ({})", scene.name, scene.source);
  for (const CollisionObject& o : out) ValidateCollisionObject(o, context);
  return out;
}

}  // namespace vsrrt::app
