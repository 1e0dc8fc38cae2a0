#pragma once
// Planning groups: the joints a plan moves (MoveIt's group names for Baxter) and the link a pose goal
// refers to.

#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// A set of movable joints planned together; the other joints stay where the start state puts them.
struct PlanningGroup {
  std::string name;
  std::vector<int> joints;               ///< Indices into the full q (RobotModel::movable_joints() order).
  std::vector<std::string> joint_names;  ///< Same order as `joints`.
  std::string tip_link;                  ///< Default link of a pose goal (a wrist camera optical frame).
};

/// The names MakePlanningGroup knows: "left_arm", "right_arm", "both_arms".
std::vector<std::string> PlanningGroupNames();

/// left_arm: left_s0, left_s1, left_e0, left_e1, left_w0, left_w1, left_w2 (tip left_hand_camera, else
/// left_hand); right_arm likewise; both_arms: left_arm's joints then right_arm's (tip: the left one).
/// @throws vsrrt::Error naming an unknown group, or a joint of the group that the model lacks.
PlanningGroup MakePlanningGroup(const RobotModel& model, const std::string& name);

}  // namespace vsrrt
