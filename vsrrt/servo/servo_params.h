#pragma once
// Parameters of the image-based visual servo: features, matching, the IBVS law (ViSP), the mapping of
// the camera twist to joint velocities, and the stopping rules. Plain data with documented defaults,
// loadable from YAML and printed into every run record.

#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/servo/features.h"
#include "vsrrt/servo/matcher.h"

namespace vsrrt {

/// Where the interaction matrix of the IBVS law is evaluated (ViSP's vpServo::vpServoIteractionMatrixType).
enum class InteractionMatrixType {
  kDesired,  ///< At the desired features s* with the depths Z* (the paper's choice; constant for a fixed match set).
  kCurrent,  ///< At the current features s with the depth estimates Z* (the true depths are unknown).
  kMean,     ///< The mean of the two.
};

/// "desired", "current", "mean".
std::string to_string(InteractionMatrixType type);
/// Parses "desired", "current" or "mean". @throws vsrrt::Error naming the value and the valid ones.
InteractionMatrixType ParseInteractionMatrixType(const std::string& name);

/// Where the depth Z* of each point feature comes from.
enum class DepthSource {
  kConstant,        ///< ServoParams::desired_depth for every point (a rough guess, as in the paper).
  kReferenceDepth,  ///< The reference's depth image at the point (the goal geometry); desired_depth where it has none.
};

/// "constant", "reference_depth".
std::string to_string(DepthSource source);
/// Parses "constant" or "reference_depth". @throws vsrrt::Error naming the value and the valid ones.
DepthSource ParseDepthSource(const std::string& name);

/// Everything the servo controller needs to know besides the reference and the robot model.
/// The defaults servo the default robot's simulated wrist camera (640 x 400, 30 Hz) onto its goal view.
struct ServoParams {
  /// Detector. Default: SURF at the paper's settings (threshold 100, 4 octaves, 2 layers; see DefaultFeatures).
  FeatureParams features = DefaultFeatures();
  /// Matching. Default: brute-force kNN, Lowe's ratio 0.5 (the paper's recommendation), at least 8 matches.
  MatchParams matching = DefaultMatching();

  // ---- outliers -----------------------------------------------------------------------------
  /// Drop matches whose image error |p - p*| exceeds median + max(outlier_mad_factor x 1.4826 MAD,
  /// outlier_floor_px) over the matches (Hampel's X84 rule): wrong matches land hundreds of pixels away
  /// and would dominate both the law and the mean error.
  bool reject_outliers = true;
  double outlier_mad_factor = 3.5;  ///< k of the rule (3.5 sigma); @pre > 0.
  double outlier_floor_px = 2.0;    ///< Errors up to median + this are always kept [px]; @pre >= 0.

  // ---- the IBVS law --------------------------------------------------------------------------
  InteractionMatrixType interaction = InteractionMatrixType::kDesired;  ///< Where L is evaluated.
  DepthSource depth_source = DepthSource::kConstant;                    ///< Where Z* comes from.
  double desired_depth = 0.3;  ///< Z* [m] for every point (kConstant) or where the depth image has none; @pre > 0.
  /// Constant gain lambda [1/s] of v_c = -lambda L^+ (s - s*) (when adaptive_gain is false); @pre > 0.
  double gain = 2.0;
  /// ViSP's adaptive gain lambda(x) = (l0 - linf) exp(-slope x / (l0 - linf)) + linf, x = |e|_inf in
  /// normalized image coordinates: large far away is risky, so the gain grows as the error shrinks.
  bool adaptive_gain = false;
  double gain_at_zero = 4.0;        ///< l0 [1/s]; @pre >= gain_at_infinity > 0.
  double gain_at_infinity = 1.5;    ///< linf [1/s].
  double gain_slope_at_zero = 60;   ///< lambda'(0) [1/s per normalized unit]; @pre > 0.

  // ---- camera twist to joints ----------------------------------------------------------------
  double control_period = 1.0 / 30;  ///< dt [s] between images; q_command += q_dot dt; @pre > 0.
  double max_linear_speed = 0.10;    ///< Cap on |v| of the camera [m/s] (scales the twist uniformly); @pre > 0.
  double max_angular_speed = 0.5;    ///< Cap on |w| of the camera [rad/s] (scales the twist uniformly); @pre > 0.
  /// Joint velocities are scaled uniformly to stay within this fraction of the URDF velocity limits; @pre in (0, 1].
  double joint_velocity_fraction = 0.5;
  /// Damped pseudo-inverse of the arm Jacobian: damping grows from 0 as the smallest singular value drops
  /// below this [m/rad-mixed units]; @pre > 0.
  double singular_value_threshold = 0.05;
  double max_damping = 0.05;        ///< Damping mu at a singularity: sigma / (sigma^2 + mu^2); @pre >= 0.
  double joint_limit_margin = 1e-3;  ///< Commands stay this far inside the joint limits [rad]; @pre >= 0.

  // ---- stopping rules ------------------------------------------------------------------------
  double convergence_threshold_px = 0.5;  ///< Converged when the mean feature error drops below this [px]; @pre > 0.
  int max_iterations = 200;               ///< Images processed before kIterationLimit; @pre >= 1.
  /// Consecutive images with too few matches (the arm holds still meanwhile) before kTooFewMatches ends
  /// the run; @pre >= 1.
  int too_few_matches_patience = 3;
  /// Servoing through occlusion (issue 15 (d)): when > 0, too few matches holds the arm (zero velocity)
  /// for up to this long [s] before kTooFewMatches ends the run (TooFewMatchesPatience), the held images
  /// do not count towards max_iterations, and when enough matches come back the divergence rule starts
  /// again from the view it resumes on. 0 (the default): too_few_matches_patience alone; @pre >= 0.
  double occlusion_hold_s = 0;
  /// kDiverging when the mean error stays above divergence_growth x its best so far for this many
  /// consecutive images; @pre >= 1.
  int divergence_patience = 20;
  double divergence_growth = 1.25;  ///< See divergence_patience; @pre > 1.
  /// kDiverging at once when the mean error exceeds this multiple of the first image's; @pre > 1.
  double divergence_blowup = 3.0;

  /// SURF with the paper's settings (hessian threshold 100, 4 octaves of 2 layers, 64 values, oriented).
  static FeatureParams DefaultFeatures();
  /// Brute force, ratio 0.5, min_matches 8.
  static MatchParams DefaultMatching();

  /// Checks every value (and the nested features and matching). @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads the fields present in `node` (others keep their defaults): `features: {...}`, `matching: {...}`
  /// and the scalar fields above by name; `interaction` and `depth_source` as strings.
  /// @throws vsrrt::Error naming `context` and the field on a bad value or an unknown field.
  static ServoParams FromYaml(const YAML::Node& node, const std::string& context);
  /// All fields, for run records (FromYaml reads it back).
  nlohmann::json ToJson() const;
};

/// Consecutive images with too few matches before kTooFewMatches ends a run: too_few_matches_patience,
/// or occlusion_hold_s / control_period (rounded up) when that is longer.
int TooFewMatchesPatience(const ServoParams& params);

}  // namespace vsrrt
