#include "vsrrt/planning/planning_group.h"

#include <algorithm>

#include "vsrrt/common/error.h"

namespace vsrrt {

std::vector<std::string> PlanningGroupNames() { return {"left_arm", "right_arm", "both_arms"}; }

namespace {

void AddArm(const RobotModel& model, const std::string& side, PlanningGroup* g) {
  static const char* kJoints[] = {"s0", "s1", "e0", "e1", "w0", "w1", "w2"};
  const auto& movable = model.movable_joints();
  for (const char* j : kJoints) {
    const std::string name = side + "_" + j;
    const auto index = model.FindJoint(name);
    if (!index) Throw("planning group '{}': the robot model '{}' has no joint '{}'", g->name, model.name(), name);
    const auto it = std::find(movable.begin(), movable.end(), *index);
    if (it == movable.end()) Throw("planning group '{}': joint '{}' is not movable in the model", g->name, name);
    g->joints.push_back(static_cast<int>(it - movable.begin()));
    g->joint_names.push_back(name);
  }
  if (g->tip_link.empty()) {
    g->tip_link = model.FindLink(side + "_hand_camera") ? side + "_hand_camera" : side + "_hand";
    if (!model.FindLink(g->tip_link)) Throw("planning group '{}': the model has no link '{}'", g->name, g->tip_link);
  }
}

}  // namespace

PlanningGroup MakePlanningGroup(const RobotModel& model, const std::string& name) {
  PlanningGroup g;
  g.name = name;
  if (name == "left_arm") {
    AddArm(model, "left", &g);
  } else if (name == "right_arm") {
    AddArm(model, "right", &g);
  } else if (name == "both_arms") {
    AddArm(model, "left", &g);
    AddArm(model, "right", &g);
  } else {
    Throw("unknown planning group '{}' (known: left_arm, right_arm, both_arms)", name);
  }
  return g;
}

}  // namespace vsrrt
