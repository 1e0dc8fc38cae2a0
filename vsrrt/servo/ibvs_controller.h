#pragma once
// The visual servo controller on plain data: each live wrist image is matched to the reference, the
// matches become point features s (live) and s* (reference), the IBVS law gives the camera twist, and
// the nominal model's Jacobian maps it to the joint positions to command for the next control period.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/servo/ibvs_law.h"
#include "vsrrt/servo/joint_motion.h"
#include "vsrrt/servo/masked_feature_extractor.h"
#include "vsrrt/servo/matcher.h"
#include "vsrrt/servo/servo_params.h"
#include "vsrrt/servo/servo_reference.h"

namespace vsrrt {

/// Where a servo run stands after an image.
enum class ServoStatus {
  kRunning,         ///< A motion was commanded; send q_command and bring the next image.
  kConverged,       ///< The mean feature error is below the threshold: the arm holds still. Final.
  kTooFewMatches,   ///< Fewer matches than matching.min_matches: the arm holds still (final after the patience).
  kDiverging,       ///< The error grew for divergence_patience images, or blew up: the arm holds still. Final.
  kIterationLimit,  ///< max_iterations images without converging: the arm holds still. Final.
};

/// "running", "converged", "too_few_matches", "diverging", "iteration_limit".
std::string to_string(ServoStatus status);

/// What one image gave.
struct ServoStep {
  ServoStatus status = ServoStatus::kRunning;
  bool finished = false;   ///< The run is over (status is final); further Steps hold still until Reset.
  int iteration = 0;       ///< 1-based number of this image in the run.
  int live_keypoints = 0;  ///< Keypoints found in the live image (within the reference's mask).
  int matches = 0;         ///< Matches live -> reference kept by the matcher.
  int inliers = 0;         ///< Of those, used by the law (after the outlier rule; = matches without it).
  MatchCounts match_counts;  ///< Survivors of each matching stage.
  double mean_error_px = 0;      ///< Mean |p - p*| over the inliers [px] (0 when there are none).
  double normalized_error = 0;   ///< The paper's: sum |p - p*|^2 / inliers [px^2].
  double max_error_px = 0;       ///< Largest |p - p*| of an inlier [px].
  double outlier_threshold_px = 0;  ///< Errors above this were dropped [px] (infinite without the rule).
  std::vector<Eigen::Vector2f> current_px;  ///< Matched live keypoints [px], inliers first.
  std::vector<Eigen::Vector2f> desired_px;  ///< The reference keypoints they matched [px], same order.
  IbvsLawResult law;                ///< The camera twist asked for (zero when holding still).
  Vector6 camera_twist = Vector6::Zero();  ///< v_c after the speed caps [m/s; rad/s], camera frame.
  JointMotion motion;               ///< Joint motion (q_dot zero when holding still).
  VectorX q_command;                ///< Joint positions to command now [rad], chain order.
};

/// Image-based visual servo of a camera on a serial chain. Not thread-safe.
class IbvsController {
 public:
  /// `chain`: the NOMINAL model's chain from the base to the tip carrying the camera; `X_TC`: the camera
  /// optical frame in the tip frame (identity when the tip is the camera). The reference's features are
  /// recomputed when they were extracted with other parameters than params.features.
  /// @throws vsrrt::Error on invalid parameters, intrinsics, reference image or mask, or a non-rigid X_TC.
  IbvsController(ServoReference reference, const KinematicChain& chain, const ServoParams& params,
                 const Pose& X_TC = Pose::Identity());

  /// Starts a run: the integration of q starts at `q_command` [rad] (chain order; clamped into the limits).
  /// @throws vsrrt::Error on a wrong size or a non-finite value (naming the joint).
  void Reset(const VectorX& q_command);

  /// Processes one live image taken at the measured joint positions `q_measured` [rad] (chain order);
  /// the first Step after construction starts a run at q_measured when Reset was not called.
  /// @throws vsrrt::Error when the image does not fit the intrinsics (size, channels) or q_measured
  /// has the wrong size or a non-finite value (naming the joint). Too few matches is a status, not an error.
  ServoStep Step(const ImageU8& image, const VectorX& q_measured);

  /// Servoing along a moving target (the trajectory's feedforward during execution): `X_DG` is the reference
  /// camera's pose in the camera pose desired at the next image. Each reference feature, at its depth (DepthAt),
  /// is moved into that view and the law corrects the camera towards the desired one, on top of the motion
  /// the caller adds (AdvanceCommand). While the target moves, too few matches hold the correction without
  /// ending the run, and neither convergence, the divergence rule nor the iteration limit is tested (a ride's
  /// images do not count towards max_iterations). Reset ends it.
  void SetMovingTarget(const Pose& X_DG);
  /// The target stopped (at the reference view): the stopping rules apply again, the divergence rule re-based.
  void ClearMovingTarget();
  bool moving_target() const { return moving_target_.has_value(); }
  /// Adds a feedforward joint increment (chain order) to the integrated command, kept inside the limits.
  void AdvanceCommand(const VectorX& dq);

  const ServoReference& reference() const { return reference_; }  ///< The reference in use.
  const ServoParams& params() const { return params_; }           ///< The parameters in use.
  const KinematicChain& chain() const { return chain_; }           ///< The nominal chain.
  int iterations() const { return iteration_; }                    ///< Images processed in this run.
  bool finished() const { return finished_; }                      ///< A final status was reached.
  ServoStatus status() const { return status_; }                   ///< The last status.
  const VectorX& q_command() const { return q_command_; }          ///< The last command [rad] (empty before a run).

 private:
  // Where a reference feature is to be seen: pixel, normalized coordinates and depth in the desired view.
  struct Desired {
    Eigen::Vector2d px, xy;
    double Z = 0;
    bool visible = true;  // in front of the desired camera
  };
  ServoStep Hold(ServoStep step) const;
  double DepthAt(const Keypoint& k) const;
  Desired DesiredOf(int reference_index) const;

  ServoReference reference_;
  KinematicChain chain_;
  ServoParams params_;
  Pose X_TC_;
  MaskedFeatureExtractor extractor_;
  std::vector<Eigen::Vector2d> reference_xy_;  // normalized coordinates of each reference keypoint
  std::vector<double> reference_Z_;            // and its depth (DepthAt)

  bool started_ = false;
  bool finished_ = false;
  ServoStatus status_ = ServoStatus::kRunning;
  int iteration_ = 0;
  int too_few_in_a_row_ = 0;
  int held_images_ = 0;  // images with too few matches in this run (not counting a ride's)
  int ride_images_ = 0;  // images taken while the target moved
  int growing_in_a_row_ = 0;
  double first_error_px_ = -1;
  double best_error_px_ = -1;
  std::optional<Pose> moving_target_;
  VectorX q_command_;
};

}  // namespace vsrrt
