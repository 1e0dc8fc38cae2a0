#pragma once
// The image-based visual servoing law on point features (ViSP's vpServo, eye in hand):
// v_c = -lambda L^+ (s - s*), with s, s* normalized image coordinates and L the interaction matrix of
// the points evaluated at the desired or current features (or their mean). No ViSP type leaks out.

#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/servo/servo_params.h"

namespace vsrrt {

/// One matched point: where it is now and where it should be, in normalized image coordinates of the
/// optical frame (x = (u - cx) / fx, y = (v - cy) / fy after undistortion), and its depth estimate.
struct PointPair {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();       ///< Current (x, y) [-].
  Eigen::Vector2d s_star = Eigen::Vector2d::Zero();  ///< Desired (x, y) [-].
  double Z_star = 0.3;  ///< Depth [m] of the point at the desired pose (also used for L at the current features).
};

/// The camera twist the law asks for.
struct IbvsLawResult {
  Vector6 v_c = Vector6::Zero();  ///< [v; w] of the camera optical frame, in that frame [m/s; rad/s].
  double gain = 0;                ///< lambda used [1/s] (the adaptive gain's value when enabled).
  int rank = 0;                   ///< Rank of the interaction matrix (6 for a well-spread set of >= 3 points).
  double error_norm = 0;          ///< |s - s*| over all points (normalized units).
};

/// v_c = -lambda L^+ (s - s*) for the pairs, with the interaction matrix `params.interaction` and the
/// gain of `params` (constant, or ViSP's adaptive gain), through vpServo (EYEINHAND_CAMERA, pseudo-inverse).
/// @pre pairs.size() >= 3, every value finite, every Z_star > 0.
/// @throws vsrrt::Error naming the offending pair or count, or on an error inside ViSP.
IbvsLawResult ComputeIbvsLaw(const std::vector<PointPair>& pairs, const ServoParams& params);

/// The 2N x 6 interaction matrix of the points, rows (x_i, y_i) in pair order, evaluated at s (when
/// `at_desired` is false) or s* with depths Z_star; for tests and diagnostics (computed by ViSP).
/// @throws vsrrt::Error as ComputeIbvsLaw.
Eigen::MatrixXd InteractionMatrix(const std::vector<PointPair>& pairs, bool at_desired);

}  // namespace vsrrt
