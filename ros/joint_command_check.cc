#include "ros/joint_command_check.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

namespace vsrrt::ros1 {

std::string CheckJointCommand(const baxter_core_msgs::JointCommand& command, const LimbJoints& limb) {
  using baxter_core_msgs::JointCommand;
  if (command.mode != JointCommand::POSITION_MODE)
    return fmt::format("mode = {}: only POSITION_MODE ({}) is supported", command.mode, int(JointCommand::POSITION_MODE));
  if (command.names.size() != command.command.size())
    return fmt::format("{} names but {} command values", command.names.size(), command.command.size());
  if (command.names.empty()) return "no joints named";
  std::set<std::string> seen;
  for (std::size_t i = 0; i < command.names.size(); ++i) {
    const std::string& name = command.names[i];
    const double q = command.command[i];
    const auto it = limb.find(name);
    if (it == limb.end()) return fmt::format("names[{}] = '{}' is not a joint of this limb", i, name);
    if (!seen.insert(name).second) return fmt::format("names[{}] = '{}' is named twice", i, name);
    if (!std::isfinite(q)) return fmt::format("command[{}] ({}) = {} is not finite", i, name, q);
    const auto [lower, upper] = it->second;
    if (q < lower - 1e-9 || q > upper + 1e-9)
      return fmt::format("command[{}] ({}) = {} rad is outside [{}, {}]", i, name, q, lower, upper);
  }
  return "";
}

}  // namespace vsrrt::ros1
