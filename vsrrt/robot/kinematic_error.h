#pragma once
// The kinematic error model: the "true" robot is the nominal model with per-joint zero offsets and
// link-length changes. The simulator moves the true robot; controllers only know the nominal one.

#include <cstdint>
#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// Parameters of the error model. Explicit values win over drawn ones for the joints they name.
struct KinematicErrorParams {
  bool enabled = true;             ///< false: the true robot equals the nominal one.
  std::uint64_t seed = 1;          ///< Seed for the drawn offsets and length changes.
  double joint_offset_std = 0;     ///< Std of the zero offset of each revolute joint [rad] (default set in .cc).
  double link_length_std = 0;      ///< Std of the change of each joint-origin translation length [m].
  std::map<std::string, double> joint_offsets;       ///< Explicit zero offsets by joint name [rad].
  std::map<std::string, double> link_length_changes;  ///< Explicit length changes by joint name [m].
};

/// The defaults: magnitudes that put the hand 1-3 cm and 1-3 degrees from the nominal model.
KinematicErrorParams DefaultKinematicError();

/// Reads the parameters from YAML (fields as in the struct); missing fields keep the defaults.
/// @throws vsrrt::Error naming `context` and the field on a bad value or an unknown joint name later.
KinematicErrorParams ParseKinematicError(const YAML::Node& node, const std::string& context);

/// Builds the true robot from the nominal one.
/// @throws vsrrt::Error when an explicit value names a joint the model does not have.
RobotModel ApplyKinematicError(const RobotModel& nominal, const KinematicErrorParams& params);

}  // namespace vsrrt
