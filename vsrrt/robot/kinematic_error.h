#pragma once
// The kinematic error model: the "true" robot is the nominal model with per-joint zero offsets and
// link-length changes. The simulator moves the true robot; controllers only know the nominal one.

#include <cstdint>
#include <map>
#include <string>

#include <nlohmann/json.hpp>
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

/// The defaults: magnitudes that put the hand 1-3 cm and 1-3 degrees from the nominal model
/// (joint_offset_std = 0.9 deg, link_length_std = 4 mm; see kinematic_error.cc for the measured spread).
KinematicErrorParams DefaultKinematicError();

/// Reads the parameters from YAML; missing fields keep the defaults. The file's fields are in units a
/// person types: `enabled`, `seed`, `joint_offset_std_deg`, `link_length_std_mm`,
/// `joint_offsets_deg: {joint: deg}`, `link_length_changes_mm: {joint: mm}`; the struct holds [rad] and [m].
/// A null or absent node gives the defaults.
/// @throws vsrrt::Error naming `context` and the field on a bad value (not a number, not finite,
/// negative std) or an unknown field. Joint names are checked by ApplyKinematicError.
KinematicErrorParams ParseKinematicError(const YAML::Node& node, const std::string& context);

/// The values actually applied, by joint name: zero offsets [rad] and length changes [m] of every
/// revolute joint (drawn, or explicit where given). Empty maps when the model is disabled.
struct KinematicErrorValues {
  std::map<std::string, double> joint_offsets;
  std::map<std::string, double> link_length_changes;
};

/// Draws (from params.seed, in joint order: offset then length change per revolute joint, normal
/// distributions) and overrides with the explicit values.
/// @throws vsrrt::Error when an explicit value names a joint the model does not have, a joint that is
/// not revolute, or a length change for a joint whose origin has no translation.
KinematicErrorValues ResolveKinematicError(const RobotModel& nominal, const KinematicErrorParams& params);

/// Builds the true robot from the nominal one: for each revolute joint, origin_true = origin * Rot(axis,
/// offset) and the origin translation t_true = t + change * t / |t|. The result's urdf_xml() is
/// its own ToUrdf() (the nominal one when disabled).
/// @throws vsrrt::Error as ResolveKinematicError.
RobotModel ApplyKinematicError(const RobotModel& nominal, const KinematicErrorParams& params);

/// The parameters as JSON for run records ([deg] and [mm], the YAML field names).
nlohmann::json ToJson(const KinematicErrorParams& params);

}  // namespace vsrrt
