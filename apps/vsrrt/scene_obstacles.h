#pragma once
// The planning obstacles of a scene's ground truth: its table top slab and objects as CollisionObjects
// (plain data from the Scene description; no simulator needed).

#include <vector>

#include "vsrrt/planning/collision_object.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt::app {

/// The table's top slab ("table", a box at scene.table.X_WT) and every object (a box of its size, or a
/// cylinder of radius size.x / 2 and length size.z along its z axis) in the world frame, each with
/// `padding` [m].
/// @throws vsrrt::Error naming the object when a size or pose is invalid (ValidateCollisionObject).
std::vector<CollisionObject> SceneObstacles(const Scene& scene, double padding = 0);

}  // namespace vsrrt::app
