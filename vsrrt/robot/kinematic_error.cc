#include "vsrrt/robot/kinematic_error.h"

#include <cmath>
#include <random>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

// Standard normal by Box-Muller from the raw bits of mt19937_64 (whose output the C++ standard fixes),
// so that a seed draws the same robot with every standard library.
double StandardNormal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

std::map<std::string, double> ReadJointMap(const YAML::Node& node, const std::string& key, const std::string& context,
                                           double scale) {
  std::map<std::string, double> values;
  const YAML::Node map = node[key];
  if (!map || map.IsNull()) return values;
  if (!map.IsMap()) Throw("{}: field '{}' must be a map of joint name to number, got '{}'", context, key, YAML::Dump(map));
  for (const auto& entry : map) {
    const std::string name = entry.first.as<std::string>();
    double value = 0;
    try {
      value = entry.second.as<double>();
    } catch (const YAML::Exception&) {
      Throw("{}: field '{}.{}' must be a number, got '{}'", context, key, name, YAML::Dump(entry.second));
    }
    if (!std::isfinite(value)) Throw("{}: field '{}.{}' = {} is not finite", context, key, name, value);
    values[name] = value * scale;
  }
  return values;
}

void CheckExplicitJoints(const RobotModel& model, const std::map<std::string, double>& values, const char* what) {
  for (const auto& [name, value] : values) {
    const auto j = model.FindJoint(name);
    if (!j) Throw("kinematic error: {} names joint '{}', which robot '{}' does not have", what, name, model.name());
    if (model.joints()[*j].type != JointType::kRevolute)
      Throw("kinematic error: {} names joint '{}', which is not revolute (only revolute joints are perturbed)", what,
            name);
    if (!std::isfinite(value)) Throw("kinematic error: {} of joint '{}' = {} is not finite", what, name, value);
  }
}

}  // namespace

// Measured with bench/robot_bench (BM_KinematicErrorSpread): the default robot's wrist camera over 100 seeds x
// 18 table-top reaching configurations; see the report of that benchmark for the percentiles.
KinematicErrorParams DefaultKinematicError() {
  KinematicErrorParams params;
  params.enabled = true;
  params.seed = 1;
  params.joint_offset_std = 0.9 * kDegToRad;
  params.link_length_std = 0.004;
  return params;
}

KinematicErrorParams ParseKinematicError(const YAML::Node& node, const std::string& context) {
  KinematicErrorParams params = DefaultKinematicError();
  if (!node || node.IsNull()) return params;
  CheckFields(node, {"enabled", "seed", "joint_offset_std_deg", "link_length_std_mm", "joint_offsets_deg",
                     "link_length_changes_mm"},
              context);
  params.enabled = ReadFieldOr<bool>(node, "enabled", context, params.enabled);
  params.seed = ReadFieldOr<std::uint64_t>(node, "seed", context, params.seed);
  const double offset_deg = ReadFieldOr<double>(node, "joint_offset_std_deg", context, params.joint_offset_std / kDegToRad);
  const double length_mm = ReadFieldOr<double>(node, "link_length_std_mm", context, params.link_length_std * 1000);
  if (!std::isfinite(offset_deg) || offset_deg < 0)
    Throw("{}: field 'joint_offset_std_deg' = {} must be a finite number >= 0", context, offset_deg);
  if (!std::isfinite(length_mm) || length_mm < 0)
    Throw("{}: field 'link_length_std_mm' = {} must be a finite number >= 0", context, length_mm);
  params.joint_offset_std = offset_deg * kDegToRad;
  params.link_length_std = length_mm / 1000;
  params.joint_offsets = ReadJointMap(node, "joint_offsets_deg", context, kDegToRad);
  params.link_length_changes = ReadJointMap(node, "link_length_changes_mm", context, 1e-3);
  return params;
}

KinematicErrorValues ResolveKinematicError(const RobotModel& nominal, const KinematicErrorParams& params) {
  CheckExplicitJoints(nominal, params.joint_offsets, "joint_offsets");
  CheckExplicitJoints(nominal, params.link_length_changes, "link_length_changes");
  if (!(params.joint_offset_std >= 0) || !(params.link_length_std >= 0) || !std::isfinite(params.joint_offset_std) ||
      !std::isfinite(params.link_length_std))
    Throw("kinematic error: joint_offset_std = {} rad and link_length_std = {} m must be finite and >= 0",
          params.joint_offset_std, params.link_length_std);
  KinematicErrorValues values;
  if (!params.enabled) return values;

  // Draw for every revolute joint in model order (offset, then length), whatever is explicit, so that
  // naming one joint does not change the others' draws.
  std::mt19937_64 rng(params.seed);
  for (int j : nominal.movable_joints()) {
    const Joint& joint = nominal.joints()[j];
    const double offset = params.joint_offset_std * StandardNormal(rng);
    const double change = params.link_length_std * StandardNormal(rng);
    const bool has_length = joint.origin.translation().norm() > 1e-12;
    values.joint_offsets[joint.name] = offset;
    values.link_length_changes[joint.name] = has_length ? change : 0.0;
  }
  for (const auto& [name, offset] : params.joint_offsets) values.joint_offsets[name] = offset;
  for (const auto& [name, change] : params.link_length_changes) {
    const Joint& joint = nominal.joints()[nominal.JointIndex(name)];
    if (change != 0 && joint.origin.translation().norm() <= 1e-12)
      Throw("kinematic error: joint '{}' has no origin translation to lengthen by {} m", name, change);
    values.link_length_changes[name] = change;
  }
  return values;
}

RobotModel ApplyKinematicError(const RobotModel& nominal, const KinematicErrorParams& params) {
  const KinematicErrorValues values = ResolveKinematicError(nominal, params);
  if (!params.enabled) return nominal;
  RobotModel model = nominal;
  for (Joint& joint : model.mutable_joints()) {
    if (joint.type != JointType::kRevolute) continue;
    // Zero offset: the joint reads q where the true joint is at q + offset.
    joint.origin.linear() = joint.origin.linear() * AxisAngle(joint.axis, values.joint_offsets.at(joint.name));
    // Link length: the origin translation grows along its own direction.
    const Vector3 t = joint.origin.translation();
    const double norm = t.norm();
    if (norm > 1e-12) joint.origin.translation() = t * ((norm + values.link_length_changes.at(joint.name)) / norm);
  }
  model.urdf_xml_ = model.ToUrdf();
  return model;
}

nlohmann::json ToJson(const KinematicErrorParams& params) {
  nlohmann::json offsets = nlohmann::json::object(), lengths = nlohmann::json::object();
  for (const auto& [name, value] : params.joint_offsets) offsets[name] = value / kDegToRad;
  for (const auto& [name, value] : params.link_length_changes) lengths[name] = value * 1000;
  return {{"enabled", params.enabled},
          {"seed", params.seed},
          {"joint_offset_std_deg", params.joint_offset_std / kDegToRad},
          {"link_length_std_mm", params.link_length_std * 1000},
          {"joint_offsets_deg", offsets},
          {"link_length_changes_mm", lengths}};
}

}  // namespace vsrrt
