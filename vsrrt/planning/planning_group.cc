#include "vsrrt/planning/planning_group.h"

#include <fmt/ranges.h>

#include "vsrrt/common/error.h"

namespace vsrrt {

std::vector<std::string> PlanningGroupNames(const Srdf& srdf, const RobotModel& model) {
  std::vector<std::string> names;
  for (const std::string& g : srdf.GroupNames()) {
    try {
      ResolveGroupJoints(srdf, model, g);
      names.push_back(g);
    } catch (const Error&) {
      // A group of fixed links only (an end effector's): nothing to plan.
    }
  }
  return names;
}

namespace {

std::string DefaultTipLink(const RobotModel& model, const Srdf& srdf, const SrdfGroup& group) {
  if (!group.chains.empty()) return group.chains.back().second;
  for (const SrdfEndEffector& ee : srdf.end_effectors)
    if (ee.parent_group == group.name) return ee.parent_link;
  const std::vector<int> links = ResolveGroupLinks(srdf, model, group.name);
  return model.links()[links.back()].name;
}

}  // namespace

PlanningGroup MakePlanningGroup(const RobotModel& model, const Srdf& srdf, const std::string& name) {
  if (name.empty()) Throw("no planning group given (the robot's groups: {})", fmt::join(PlanningGroupNames(srdf, model), ", "));
  if (!srdf.FindGroup(name)) {
    const auto names = PlanningGroupNames(srdf, model);
    Throw("unknown planning group '{}' ({})", name,
          names.empty() ? std::string("the robot has no SRDF groups") : fmt::format("the robot's groups: {}", fmt::join(names, ", ")));
  }
  PlanningGroup g;
  g.name = name;
  g.joints = ResolveGroupJoints(srdf, model, name);
  for (int k : g.joints) g.joint_names.push_back(model.movable_joint_names()[k]);
  g.tip_link = DefaultTipLink(model, srdf, *srdf.FindGroup(name));
  return g;
}

}  // namespace vsrrt
