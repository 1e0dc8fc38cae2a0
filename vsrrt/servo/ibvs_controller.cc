#include "vsrrt/servo/ibvs_controller.h"

#include <algorithm>
#include <cmath>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

void CheckJointVector(const KinematicChain& chain, const VectorX& q, const char* what) {
  if (q.size() != chain.num_joints())
    Throw("servo: {} has {} values, the chain '{}' -> '{}' has {} joints", what, q.size(), chain.base_link(),
          chain.tip_link(), chain.num_joints());
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) Throw("servo: {}: joint '{}' = {} is not finite", what, chain.joint_names()[i], q[i]);
}

// Hampel's X84 rule: median + max(k 1.4826 MAD, floor).
double OutlierThreshold(std::vector<double> errors, const ServoParams& params) {
  if (errors.empty()) return INFINITY;
  auto median = [](std::vector<double>& v) {
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + mid, v.end());
    double m = v[mid];
    if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
    return m;
  };
  const double med = median(errors);
  for (double& e : errors) e = std::abs(e - med);
  const double mad = median(errors);
  return med + std::max(params.outlier_mad_factor * 1.4826 * mad, params.outlier_floor_px);
}

}  // namespace

std::string to_string(ServoStatus status) {
  switch (status) {
    case ServoStatus::kRunning: return "running";
    case ServoStatus::kConverged: return "converged";
    case ServoStatus::kTooFewMatches: return "too_few_matches";
    case ServoStatus::kDiverging: return "diverging";
    case ServoStatus::kIterationLimit: return "iteration_limit";
  }
  return "unknown";
}

IbvsController::IbvsController(ServoReference reference, const KinematicChain& chain, const ServoParams& params,
                               const Pose& X_TC)
    : reference_(std::move(reference)), chain_(chain), params_(params), X_TC_(X_TC), extractor_(params.features) {
  params_.Validate();
  if (!IsValidPose(X_TC_)) Throw("servo: the hand-camera transform X_TC is not a rigid transform: {}", ToString(X_TC_));
  CheckIntrinsics(reference_.intrinsics, "servo reference");
  CheckImageFits(reference_.image, reference_.intrinsics, "servo reference");
  // Describe the reference as the live images will be described.
  if (reference_.features.empty() || reference_.feature_params.ToJson() != extractor_.params().ToJson() ||
      reference_.features.image_width != reference_.image.width ||
      reference_.features.image_height != reference_.image.height)
    reference_ = MakeServoReference(std::move(reference_.image), reference_.intrinsics, params_.features,
                                    std::move(reference_.mask), std::move(reference_.depth));
  // The reference features' rays and depths, once (every image's matches read them).
  std::vector<Eigen::Vector2d> uv;
  uv.reserve(reference_.features.keypoints.size());
  for (const Keypoint& k : reference_.features.keypoints) {
    uv.emplace_back(k.x, k.y);
    reference_Z_.push_back(DepthAt(k));
  }
  reference_xy_ = reference_.intrinsics.PixelsToNormalized(uv);
}

void IbvsController::Reset(const VectorX& q_command) {
  CheckJointVector(chain_, q_command, "initial command");
  q_command_ = chain_.Clamp(q_command);
  started_ = true;
  finished_ = false;
  status_ = ServoStatus::kRunning;
  iteration_ = 0;
  too_few_in_a_row_ = 0;
  held_images_ = 0;
  ride_images_ = 0;
  moving_target_.reset();
  growing_in_a_row_ = 0;
  first_error_px_ = -1;
  best_error_px_ = -1;
}

ServoStep IbvsController::Hold(ServoStep step) const {
  step.motion = JointMotion{};
  step.motion.q_dot = VectorX::Zero(chain_.num_joints());
  step.motion.q_next = q_command_;
  step.camera_twist.setZero();
  step.law = IbvsLawResult{};
  step.q_command = q_command_;
  return step;
}

double IbvsController::DepthAt(const Keypoint& k) const {
  if (params_.depth_source != DepthSource::kReferenceDepth || reference_.depth.empty()) return params_.desired_depth;
  const int u = std::clamp(int(std::lround(k.x)), 0, reference_.depth.width - 1);
  const int v = std::clamp(int(std::lround(k.y)), 0, reference_.depth.height - 1);
  const float z = reference_.depth.at(u, v);
  return std::isfinite(z) && z > 0 ? double(z) : params_.desired_depth;
}

IbvsController::Desired IbvsController::DesiredOf(int reference_index) const {
  const Keypoint& b = reference_.features.keypoints[std::size_t(reference_index)];
  Desired d{{b.x, b.y}, reference_xy_[std::size_t(reference_index)], reference_Z_[std::size_t(reference_index)]};
  if (!moving_target_) return d;
  const Eigen::Vector3d p_D = *moving_target_ * (d.Z * Eigen::Vector3d(d.xy.x(), d.xy.y(), 1));
  const std::optional<Eigen::Vector2d> px = reference_.intrinsics.Project(p_D);
  if (!px) {
    d.visible = false;
    return d;
  }
  return {*px, p_D.head<2>() / p_D.z(), p_D.z(), true};
}

void IbvsController::SetMovingTarget(const Pose& X_DG) {
  if (!IsValidPose(X_DG)) Throw("servo: the moving target's pose is not a rigid transform: {}", ToString(X_DG));
  moving_target_ = X_DG;
}

void IbvsController::ClearMovingTarget() {
  if (!moving_target_) return;
  moving_target_.reset();
  first_error_px_ = best_error_px_ = -1;
  growing_in_a_row_ = 0;
  too_few_in_a_row_ = 0;
}

void IbvsController::AdvanceCommand(const VectorX& dq) {
  CheckJointVector(chain_, dq, "feedforward increment");
  if (!started_) Throw("servo: AdvanceCommand before the run started (Reset or Step)");
  q_command_ = chain_.Clamp(q_command_ + dq);
}

ServoStep IbvsController::Step(const ImageU8& image, const VectorX& q_measured) {
  CheckImageFits(image, reference_.intrinsics, "servo live image");
  CheckJointVector(chain_, q_measured, "measured joint positions");
  if (!started_) Reset(q_measured);

  ServoStep step;
  if (finished_) {
    step.status = status_;
    step.finished = true;
    step.iteration = iteration_;
    return Hold(step);
  }
  step.iteration = ++iteration_;
  if (moving_target_) ++ride_images_;
  auto finish = [&](ServoStatus status) {
    status_ = status;
    finished_ = status != ServoStatus::kRunning && status != ServoStatus::kTooFewMatches;
    step.status = status;
    step.finished = finished_;
    return Hold(step);
  };

  // Too few matches: the arm holds; the run ends after the patience (an occlusion's hold, when set).
  auto too_few = [&] {
    ServoStep held = finish(ServoStatus::kTooFewMatches);
    if (moving_target_) return held;  // the feedforward goes on; the target may not be in view yet
    ++held_images_;
    ++too_few_in_a_row_;
    if (too_few_in_a_row_ >= TooFewMatchesPatience(params_)) {
      finished_ = true;
      held.finished = true;
    }
    return held;
  };

  // Features of the live image, matched to the reference (live = query, reference = train).
  const Features live = extractor_.Extract(image, reference_.mask);
  step.live_keypoints = int(live.keypoints.size());
  const MatchResult matched = MatchFeatures(live, reference_.features, params_.matching);
  step.match_counts = matched.counts;
  step.matches = matched.ok() ? int(matched.matches.size()) : 0;
  if (!matched.ok()) {
    return too_few();
  }

  // Image errors of the matches (against where the desired view sees each reference feature), and the
  // outlier rule on them. A feature behind a moving target's desired camera is left out.
  std::vector<std::size_t> seen;
  std::vector<Desired> desired;
  std::vector<double> errors;
  for (std::size_t i = 0; i < matched.matches.size(); ++i) {
    const Desired d = DesiredOf(matched.matches[i].train_idx);
    if (!d.visible) continue;
    const Keypoint& a = live.keypoints[matched.matches[i].query_idx];
    seen.push_back(i);
    desired.push_back(d);
    errors.push_back(std::hypot(double(a.x) - d.px.x(), double(a.y) - d.px.y()));
  }
  const std::size_t n_seen = seen.size();
  step.outlier_threshold_px = params_.reject_outliers ? OutlierThreshold(errors, params_) : INFINITY;
  std::vector<std::size_t> order;  // inliers first, then outliers, each in match order
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t k = 0; k < n_seen; ++k)
      if ((errors[k] <= step.outlier_threshold_px) == (pass == 0)) order.push_back(k);

  // Point features of the inliers.
  std::vector<PointPair> pairs;
  pairs.reserve(n_seen);
  double sum = 0, sum_sq = 0, max_err = 0;
  for (std::size_t k : order) {
    const Keypoint& a = live.keypoints[matched.matches[seen[k]].query_idx];
    step.current_px.emplace_back(a.x, a.y);
    step.desired_px.emplace_back(desired[k].px.cast<float>());
    if (errors[k] > step.outlier_threshold_px) continue;
    sum += errors[k];
    sum_sq += errors[k] * errors[k];
    max_err = std::max(max_err, errors[k]);
    PointPair p;
    p.s = reference_.intrinsics.PixelToNormalized(Eigen::Vector2d(a.x, a.y));
    p.s_star = desired[k].xy;
    p.Z_star = desired[k].Z;
    pairs.push_back(p);
  }
  step.inliers = int(pairs.size());
  if (step.inliers < params_.matching.min_matches) {
    return too_few();
  }
  if (too_few_in_a_row_ > 0 && params_.occlusion_hold_s > 0) {
    // Resumed after a hold: the view it resumes on is not the one the divergence rule measured.
    first_error_px_ = best_error_px_ = -1;
    growing_in_a_row_ = 0;
  }
  too_few_in_a_row_ = 0;
  const double n = double(pairs.size());
  step.mean_error_px = sum / n;
  step.normalized_error = sum_sq / n;
  step.max_error_px = max_err;

  // Stopping rules (once the target stands still): converged, blown up or growing; then out of iterations.
  if (!moving_target_) {
    if (step.mean_error_px < params_.convergence_threshold_px) return finish(ServoStatus::kConverged);
    if (first_error_px_ < 0) first_error_px_ = step.mean_error_px;
    if (best_error_px_ < 0 || step.mean_error_px < best_error_px_) best_error_px_ = step.mean_error_px;
    if (step.mean_error_px > params_.divergence_blowup * first_error_px_) return finish(ServoStatus::kDiverging);
    growing_in_a_row_ = step.mean_error_px > params_.divergence_growth * best_error_px_ ? growing_in_a_row_ + 1 : 0;
    if (growing_in_a_row_ >= params_.divergence_patience) return finish(ServoStatus::kDiverging);
  }
  // Held images (an occlusion) do not count towards the limit when the servo holds through occlusion, nor do
  // the images of a ride (the trajectory's time, not the servo's).
  const int moving = (params_.occlusion_hold_s > 0 ? iteration_ - held_images_ : iteration_) - ride_images_;
  if (!moving_target_ && moving >= params_.max_iterations) return finish(ServoStatus::kIterationLimit);

  // The law, its speed caps (uniform, so the direction is kept), and the joints.
  step.law = ComputeIbvsLaw(pairs, params_);
  Vector6 v_c = step.law.v_c;
  const double lin = v_c.head<3>().norm(), ang = v_c.tail<3>().norm();
  double cap = 1;
  if (lin > params_.max_linear_speed) cap = std::min(cap, params_.max_linear_speed / lin);
  if (ang > params_.max_angular_speed) cap = std::min(cap, params_.max_angular_speed / ang);
  v_c *= cap;
  step.camera_twist = v_c;
  step.motion = MapCameraTwistToJoints(chain_, q_measured, q_command_, X_TC_, v_c, params_.control_period, params_);
  q_command_ = step.motion.q_next;
  step.q_command = q_command_;
  status_ = ServoStatus::kRunning;
  step.status = ServoStatus::kRunning;
  return step;
}

}  // namespace vsrrt
