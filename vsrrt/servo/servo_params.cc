#include "vsrrt/servo/servo_params.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

void RequirePositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0) Throw("{} = {} must be finite and > 0", name, value);
}

void RequireNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0) Throw("{} = {} must be finite and >= 0", name, value);
}

// The scalar fields, for the unknown-field check of FromYaml.
const std::set<std::string>& KnownFields() {
  static const std::set<std::string> kFields = {
      "features", "matching", "reject_outliers", "outlier_mad_factor", "outlier_floor_px", "interaction", "depth_source", "desired_depth", "gain", "adaptive_gain",
      "gain_at_zero", "gain_at_infinity", "gain_slope_at_zero", "control_period", "max_linear_speed",
      "max_angular_speed", "joint_velocity_fraction", "singular_value_threshold", "max_damping",
      "joint_limit_margin", "convergence_threshold_px", "max_iterations", "too_few_matches_patience",
      "occlusion_hold_s", "divergence_patience", "divergence_growth", "divergence_blowup"};
  return kFields;
}

}  // namespace

std::string to_string(InteractionMatrixType type) {
  switch (type) {
    case InteractionMatrixType::kDesired: return "desired";
    case InteractionMatrixType::kCurrent: return "current";
    case InteractionMatrixType::kMean: return "mean";
  }
  return "unknown";
}

InteractionMatrixType ParseInteractionMatrixType(const std::string& name) {
  if (name == "desired") return InteractionMatrixType::kDesired;
  if (name == "current") return InteractionMatrixType::kCurrent;
  if (name == "mean") return InteractionMatrixType::kMean;
  Throw("unknown interaction matrix type '{}': valid are desired, current, mean", name);
}

std::string to_string(DepthSource source) {
  switch (source) {
    case DepthSource::kConstant: return "constant";
    case DepthSource::kReferenceDepth: return "reference_depth";
  }
  return "unknown";
}

DepthSource ParseDepthSource(const std::string& name) {
  if (name == "constant") return DepthSource::kConstant;
  if (name == "reference_depth") return DepthSource::kReferenceDepth;
  Throw("unknown depth source '{}': valid are constant, reference_depth", name);
}

FeatureParams ServoParams::DefaultFeatures() {
  FeatureParams p;
  p.detector = "surf";
  p.surf_hessian_threshold = 100;
  return p;
}

MatchParams ServoParams::DefaultMatching() {
  MatchParams p;
  p.ratio = 0.5;
  p.min_matches = 8;
  return p;
}

void ServoParams::Validate() const {
  features.Validate();
  matching.Validate();
  if (matching.min_matches < 3)
    Throw("matching.min_matches = {} must be >= 3 (the IBVS law needs 3 points for 6 degrees of freedom)",
          matching.min_matches);
  RequirePositive(outlier_mad_factor, "outlier_mad_factor");
  RequireNonNegative(outlier_floor_px, "outlier_floor_px");
  RequirePositive(desired_depth, "desired_depth");
  RequirePositive(gain, "gain");
  RequirePositive(gain_at_infinity, "gain_at_infinity");
  RequirePositive(gain_at_zero, "gain_at_zero");
  if (gain_at_zero < gain_at_infinity)
    Throw("gain_at_zero = {} must be >= gain_at_infinity = {}", gain_at_zero, gain_at_infinity);
  RequirePositive(gain_slope_at_zero, "gain_slope_at_zero");
  RequirePositive(control_period, "control_period");
  RequirePositive(max_linear_speed, "max_linear_speed");
  RequirePositive(max_angular_speed, "max_angular_speed");
  if (!std::isfinite(joint_velocity_fraction) || joint_velocity_fraction <= 0 || joint_velocity_fraction > 1)
    Throw("joint_velocity_fraction = {} must be in (0, 1]", joint_velocity_fraction);
  RequirePositive(singular_value_threshold, "singular_value_threshold");
  RequireNonNegative(max_damping, "max_damping");
  RequireNonNegative(joint_limit_margin, "joint_limit_margin");
  RequirePositive(convergence_threshold_px, "convergence_threshold_px");
  if (max_iterations < 1) Throw("max_iterations = {} must be >= 1", max_iterations);
  if (too_few_matches_patience < 1) Throw("too_few_matches_patience = {} must be >= 1", too_few_matches_patience);
  RequireNonNegative(occlusion_hold_s, "occlusion_hold_s");
  if (divergence_patience < 1) Throw("divergence_patience = {} must be >= 1", divergence_patience);
  if (!std::isfinite(divergence_growth) || divergence_growth <= 1)
    Throw("divergence_growth = {} must be finite and > 1", divergence_growth);
  if (!std::isfinite(divergence_blowup) || divergence_blowup <= 1)
    Throw("divergence_blowup = {} must be finite and > 1", divergence_blowup);
}

ServoParams ServoParams::FromYaml(const YAML::Node& node, const std::string& context) {
  ServoParams p;
  if (!node || node.IsNull()) return p;
  CheckFields(node, KnownFields(), context);
  // Nested blocks start from the servo defaults (not the struct defaults), overridden by the file.
  if (node["features"]) p.features = FeatureParams::FromYaml(OverlayYaml(DefaultFeatures().ToJson(), node["features"], context + ": features"), context + ": features");
  if (node["matching"]) p.matching = MatchParams::FromYaml(OverlayYaml(DefaultMatching().ToJson(), node["matching"], context + ": matching"), context + ": matching");
  WithErrorContext(context, [&] {
    if (node["interaction"]) p.interaction = ParseInteractionMatrixType(ReadField<std::string>(node, "interaction", context));
    if (node["depth_source"]) p.depth_source = ParseDepthSource(ReadField<std::string>(node, "depth_source", context));
  });
  p.reject_outliers = ReadFieldOr(node, "reject_outliers", context, p.reject_outliers);
  p.outlier_mad_factor = ReadFieldOr(node, "outlier_mad_factor", context, p.outlier_mad_factor);
  p.outlier_floor_px = ReadFieldOr(node, "outlier_floor_px", context, p.outlier_floor_px);
  p.desired_depth = ReadFieldOr(node, "desired_depth", context, p.desired_depth);
  p.gain = ReadFieldOr(node, "gain", context, p.gain);
  p.adaptive_gain = ReadFieldOr(node, "adaptive_gain", context, p.adaptive_gain);
  p.gain_at_zero = ReadFieldOr(node, "gain_at_zero", context, p.gain_at_zero);
  p.gain_at_infinity = ReadFieldOr(node, "gain_at_infinity", context, p.gain_at_infinity);
  p.gain_slope_at_zero = ReadFieldOr(node, "gain_slope_at_zero", context, p.gain_slope_at_zero);
  p.control_period = ReadFieldOr(node, "control_period", context, p.control_period);
  p.max_linear_speed = ReadFieldOr(node, "max_linear_speed", context, p.max_linear_speed);
  p.max_angular_speed = ReadFieldOr(node, "max_angular_speed", context, p.max_angular_speed);
  p.joint_velocity_fraction = ReadFieldOr(node, "joint_velocity_fraction", context, p.joint_velocity_fraction);
  p.singular_value_threshold = ReadFieldOr(node, "singular_value_threshold", context, p.singular_value_threshold);
  p.max_damping = ReadFieldOr(node, "max_damping", context, p.max_damping);
  p.joint_limit_margin = ReadFieldOr(node, "joint_limit_margin", context, p.joint_limit_margin);
  p.convergence_threshold_px = ReadFieldOr(node, "convergence_threshold_px", context, p.convergence_threshold_px);
  p.max_iterations = ReadFieldOr(node, "max_iterations", context, p.max_iterations);
  p.too_few_matches_patience = ReadFieldOr(node, "too_few_matches_patience", context, p.too_few_matches_patience);
  p.occlusion_hold_s = ReadFieldOr(node, "occlusion_hold_s", context, p.occlusion_hold_s);
  p.divergence_patience = ReadFieldOr(node, "divergence_patience", context, p.divergence_patience);
  p.divergence_growth = ReadFieldOr(node, "divergence_growth", context, p.divergence_growth);
  p.divergence_blowup = ReadFieldOr(node, "divergence_blowup", context, p.divergence_blowup);
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

nlohmann::json ServoParams::ToJson() const {
  return {{"features", features.ToJson()},
          {"matching", matching.ToJson()},
          {"reject_outliers", reject_outliers},
          {"outlier_mad_factor", outlier_mad_factor},
          {"outlier_floor_px", outlier_floor_px},
          {"interaction", to_string(interaction)},
          {"depth_source", to_string(depth_source)},
          {"desired_depth", desired_depth},
          {"gain", gain},
          {"adaptive_gain", adaptive_gain},
          {"gain_at_zero", gain_at_zero},
          {"gain_at_infinity", gain_at_infinity},
          {"gain_slope_at_zero", gain_slope_at_zero},
          {"control_period", control_period},
          {"max_linear_speed", max_linear_speed},
          {"max_angular_speed", max_angular_speed},
          {"joint_velocity_fraction", joint_velocity_fraction},
          {"singular_value_threshold", singular_value_threshold},
          {"max_damping", max_damping},
          {"joint_limit_margin", joint_limit_margin},
          {"convergence_threshold_px", convergence_threshold_px},
          {"max_iterations", max_iterations},
          {"too_few_matches_patience", too_few_matches_patience},
          {"occlusion_hold_s", occlusion_hold_s},
          {"divergence_patience", divergence_patience},
          {"divergence_growth", divergence_growth},
          {"divergence_blowup", divergence_blowup}};
}

int TooFewMatchesPatience(const ServoParams& params) {
  if (!(params.occlusion_hold_s > 0)) return params.too_few_matches_patience;
  // Rounded up, but not past a whole number of periods by rounding error (1.0 s at 1/30 s: 30 images).
  const double periods = params.occlusion_hold_s / params.control_period;
  return std::max(params.too_few_matches_patience, int(std::ceil(periods - 1e-9 * periods)));
}

}  // namespace vsrrt
