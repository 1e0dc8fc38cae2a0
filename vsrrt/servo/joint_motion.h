#pragma once
// From a camera twist to joint motion: the twist of the camera optical frame C is moved to the chain's
// tip T through the hand-camera transform X_TC and expressed in the chain's base B, then
// q_dot = J^+ [v_T; w] with the (nominal) Jacobian and a damped pseudo-inverse near singularities,
// scaled uniformly into the joint velocity limits, integrated over dt and kept inside the joint limits.

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/servo/servo_params.h"

namespace vsrrt {

/// The twist [v_T; w] of the tip origin, in the base frame [m/s; rad/s], of a camera twist v_c
/// ([v; w] of C in C), given the tip pose X_BT and the camera pose in the tip X_TC.
Vector6 CameraTwistToTipTwist(const Pose& X_BT, const Pose& X_TC, const Vector6& v_c);

/// A damped pseudo-inverse of J (m x n): sum_i sigma_i / (sigma_i^2 + mu^2) v_i u_i^T, with
/// mu^2 = (1 - (sigma_min / threshold)^2) max_damping^2 when sigma_min < threshold, else 0 (exact).
/// `mu_out` and `sigma_min_out` (may be null) receive mu and the smallest singular value.
/// @pre threshold > 0, max_damping >= 0.
Eigen::MatrixXd DampedPseudoInverse(const Eigen::MatrixXd& J, double threshold, double max_damping,
                                    double* mu_out = nullptr, double* sigma_min_out = nullptr);

/// The joint motion for one control period.
struct JointMotion {
  VectorX q_dot;              ///< Applied joint velocities [rad/s], chain order: (q_next - q_from) / dt.
  VectorX q_next;             ///< q_from + q_dot dt, within [lower + margin, upper - margin] [rad].
  Vector6 tip_twist = Vector6::Zero();  ///< [v_T; w] asked of the tip, base frame [m/s; rad/s].
  double velocity_scale = 1;  ///< Uniform factor (<= 1) applied to keep within the joint velocity limits.
  double damping = 0;         ///< mu of the pseudo-inverse (0 away from singularities).
  double min_singular_value = 0;  ///< Smallest singular value of the Jacobian.
  bool joint_limited = false;     ///< A joint limit clipped the step.
};

/// Maps the camera twist v_c ([v; w] of C in C [m/s; rad/s]) to joint motion: Jacobian and tip pose at
/// `q_measured`, integration from `q_from` (the previous command) over `dt` [s], velocity limits
/// `params.joint_velocity_fraction` x the chain's, damping and joint-limit margin from `params`.
/// A joint whose step would cross its limit band is locked (its Jacobian column removed) and the twist
/// solved again with the others (joint clamping), so the redundant arm still moves the camera as asked;
/// a joint already within the margin of a limit is never pushed further towards it.
/// @throws vsrrt::Error when a vector has the wrong size or a value is not finite (naming the joint),
/// or dt <= 0.
JointMotion MapCameraTwistToJoints(const KinematicChain& chain, const VectorX& q_measured, const VectorX& q_from,
                                   const Pose& X_TC, const Vector6& v_c, double dt, const ServoParams& params);

}  // namespace vsrrt
