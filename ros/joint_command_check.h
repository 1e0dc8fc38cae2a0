#pragma once
// Whether a baxter_core_msgs/JointCommand may be applied to a limb: the checks a robot makes before it
// moves (position mode only, one finite position per named joint of that limb, inside its limits).

#include <map>
#include <string>
#include <utility>

#include <baxter_core_msgs/JointCommand.h>

namespace vsrrt::ros1 {

/// The joints one command topic may move, with their limits [rad].
using LimbJoints = std::map<std::string, std::pair<double, double>>;

/// Empty when `command` can be applied to `limb`; otherwise why not, naming the field and the value:
/// a mode other than POSITION_MODE, names and command of different lengths, an empty command, an
/// unknown or repeated joint, a non-finite position, a position outside the joint's limits.
std::string CheckJointCommand(const baxter_core_msgs::JointCommand& command, const LimbJoints& limb);

}  // namespace vsrrt::ros1
