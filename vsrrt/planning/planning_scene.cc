#include "vsrrt/planning/planning_scene.h"

#include <cmath>
#include <numeric>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/group_collision_checker.h"

namespace vsrrt {

std::string CollisionReport::Describe(std::size_t max_items) const {
  if (!in_collision) return "free";
  std::string s;
  for (std::size_t i = 0; i < contacts.size() && i < max_items; ++i) {
    const CollisionContact& c = contacts[i];
    if (!s.empty()) s += "; ";
    s += fmt::format("link '{}' hits {} '{}' (depth {:.3f} m)", c.link, c.with_obstacle ? "obstacle" : "link", c.other,
                     c.depth);
  }
  if (contacts.size() > max_items) s += fmt::format("; and {} more", contacts.size() - max_items);
  return s;
}

PlanningScene::PlanningScene(std::shared_ptr<const RobotModel> robot, const CollisionModelParams& params)
    : model_(std::make_shared<const RobotCollisionModel>(std::move(robot), params)) {}

PlanningScene::PlanningScene(RobotDescription description, const CollisionModelParams& params)
    : model_(std::make_shared<const RobotCollisionModel>(std::move(description), params)) {}

PlanningScene::PlanningScene(std::shared_ptr<const RobotCollisionModel> collision_model)
    : model_(std::move(collision_model)) {
  if (!model_) Throw("PlanningScene: null collision model");
}

void PlanningScene::SetObstacles(std::vector<CollisionObject> obstacles) {
  std::set<std::string> names;
  for (const auto& o : obstacles) {
    ValidateCollisionObject(o, "SetObstacles");
    if (!names.insert(o.name).second) Throw("SetObstacles: duplicate obstacle name '{}'", o.name);
  }
  obstacles_ = std::move(obstacles);
  ++version_;
}

void PlanningScene::AddObstacle(const CollisionObject& obstacle) {
  ValidateCollisionObject(obstacle, "AddObstacle");
  for (const auto& o : obstacles_)
    if (o.name == obstacle.name) Throw("AddObstacle: an obstacle named '{}' is already in the scene", o.name);
  obstacles_.push_back(obstacle);
  ++version_;
}

std::vector<int> AllJoints(int n) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  return all;
}

bool PlanningScene::IsCollisionFree(const VectorX& q) const {
  if (q.size() != robot().num_movable())
    Throw("IsCollisionFree: q has {} values, the robot has {} movable joints", q.size(), robot().num_movable());
  GroupCollisionChecker checker(*this, AllJoints(robot().num_movable()), q);
  return checker.IsFree(q);
}

CollisionReport PlanningScene::CheckCollision(const VectorX& q, std::size_t max_contacts) const {
  if (q.size() != robot().num_movable())
    Throw("CheckCollision: q has {} values, the robot has {} movable joints", q.size(), robot().num_movable());
  GroupCollisionChecker checker(*this, AllJoints(robot().num_movable()), q);
  return checker.Check(q, max_contacts);
}

bool PlanningScene::IsMotionFree(const VectorX& q0, const VectorX& q1, double resolution) const {
  const int n = robot().num_movable();
  if (q0.size() != n || q1.size() != n)
    Throw("IsMotionFree: q0 has {} and q1 {} values, the robot has {} movable joints", q0.size(), q1.size(), n);
  if (!(resolution > 0)) Throw("IsMotionFree: resolution = {} m must be > 0", resolution);
  GroupCollisionChecker checker(*this, AllJoints(n), q0);
  return checker.IsFree(q0) && checker.IsMotionFree(q0.data(), q1.data(), resolution);
}

void PlanningScene::CheckConfiguration(const VectorX& q, const std::string& what, double tolerance) const {
  const RobotModel& m = robot();
  if (q.size() != m.num_movable())
    Throw("{}: {} joint values given, the robot has {} movable joints", what, q.size(), m.num_movable());
  for (int k = 0; k < m.num_movable(); ++k) {
    const Joint& j = m.joints()[m.movable_joints()[k]];
    if (!std::isfinite(q[k])) Throw("{}: joint '{}' = {} is not finite", what, j.name, q[k]);
    if (q[k] < j.lower - tolerance || q[k] > j.upper + tolerance)
      Throw("{}: joint '{}' = {} rad is outside [{}, {}]", what, j.name, q[k], j.lower, j.upper);
  }
}

}  // namespace vsrrt
