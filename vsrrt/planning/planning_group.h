#pragma once
// Planning groups: the joints a plan moves, read from the robot's SRDF as MoveIt reads its groups, and
// the link a pose goal refers to by default.

#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"
#include "vsrrt/robot/srdf.h"

namespace vsrrt {

/// A set of movable joints planned together; the other joints stay where the start state puts them.
struct PlanningGroup {
  std::string name;
  std::vector<int> joints;               ///< Indices into the full q (RobotModel::movable_joints() order).
  std::vector<std::string> joint_names;  ///< Same order as `joints`.
  std::string tip_link;                  ///< Default link of a pose goal.
};

/// The groups of the SRDF that move a joint (document order).
std::vector<std::string> PlanningGroupNames(const Srdf& srdf, const RobotModel& model);

/// Group `name` of the SRDF (ResolveGroupJoints: its active joints in q order). Its tip link: the tip of
/// its last chain; else the parent link of an end effector whose parent group it is; else its last link.
/// @throws vsrrt::Error naming the group and the groups there are when it is unknown, or when it moves
/// no joint.
PlanningGroup MakePlanningGroup(const RobotModel& model, const Srdf& srdf, const std::string& name);

}  // namespace vsrrt
