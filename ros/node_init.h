#pragma once
// Starting a vsrrt subcommand as a ROS 1 node: its command line's ROS arguments (`name:=value`
// remappings, `_param:=value` private parameters, `__name:=`, `__master:=`) go to ros::init, and the
// master is looked for a bounded time: no master ends in an error, never a hang.

#include <string>
#include <vector>

namespace vsrrt::ros1 {

/// ros::init with `ros_args` (what the subcommand's parser left over) under `default_name`; then waits
/// up to `master_timeout` [s, wall] for the master (ROS_MASTER_URI or __master:=).
/// @throws vsrrt::Error naming an argument that is not a ROS argument (no ":="), or the master's URI
/// when it does not answer in time.
void InitRosNode(const std::vector<std::string>& ros_args, const std::string& default_name, double master_timeout);

/// Severity of a LogToRos message (rosgraph_msgs/Log's levels).
enum class LogLevel { kWarn, kError };

/// A ROS log message of this node: on stderr and on /rosout (rosgraph_msgs/Log, which roscore's rosout
/// aggregates on /rosout_agg). Used instead of ROS_WARN / ROS_ERROR, which print nothing inside the
/// vsrrt program on Debian 12 (rosconsole's log4cxx backend drops them there; a bare roscpp program
/// prints them). Call after InitRosNode.
void LogToRos(LogLevel level, const std::string& message);

}  // namespace vsrrt::ros1
