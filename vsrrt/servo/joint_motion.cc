#include "vsrrt/servo/joint_motion.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

void CheckJoints(const KinematicChain& chain, const VectorX& q, const char* what) {
  if (q.size() != chain.num_joints())
    Throw("{} has {} values, the chain '{}' -> '{}' has {} joints", what, q.size(), chain.base_link(),
          chain.tip_link(), chain.num_joints());
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) Throw("{}: joint '{}' = {} is not finite", what, chain.joint_names()[i], q[i]);
}

}  // namespace

Vector6 CameraTwistToTipTwist(const Pose& X_BT, const Pose& X_TC, const Vector6& v_c) {
  const Eigen::Matrix3d R_BC = X_BT.linear() * X_TC.linear();
  const Vector3 w_B = R_BC * v_c.tail<3>();
  const Vector3 v_C_B = R_BC * v_c.head<3>();
  // p_T - p_C in base: the tip origin seen from the camera origin.
  const Vector3 p_CT_B = -(X_BT.linear() * X_TC.translation());
  Vector6 out;
  out.head<3>() = v_C_B + w_B.cross(p_CT_B);
  out.tail<3>() = w_B;
  return out;
}

Eigen::MatrixXd DampedPseudoInverse(const Eigen::MatrixXd& J, double threshold, double max_damping, double* mu_out,
                                    double* sigma_min_out) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double sigma_min = sigma.size() > 0 ? sigma[sigma.size() - 1] : 0.0;
  double mu2 = 0;
  if (sigma_min < threshold) {
    const double r = sigma_min / threshold;
    mu2 = (1 - r * r) * max_damping * max_damping;
  }
  Eigen::VectorXd inv(sigma.size());
  for (int i = 0; i < sigma.size(); ++i) {
    const double d = sigma[i] * sigma[i] + mu2;
    inv[i] = d > 1e-300 ? sigma[i] / d : 0.0;  // an exact zero singular value without damping: dropped
  }
  if (mu_out) *mu_out = std::sqrt(mu2);
  if (sigma_min_out) *sigma_min_out = sigma_min;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

JointMotion MapCameraTwistToJoints(const KinematicChain& chain, const VectorX& q_measured, const VectorX& q_from,
                                   const Pose& X_TC, const Vector6& v_c, double dt, const ServoParams& params) {
  CheckJoints(chain, q_measured, "measured joint positions");
  CheckJoints(chain, q_from, "commanded joint positions");
  if (!v_c.allFinite()) Throw("camera twist [{}, {}, {}, {}, {}, {}] is not finite", v_c[0], v_c[1], v_c[2], v_c[3], v_c[4], v_c[5]);
  if (!std::isfinite(dt) || dt <= 0) Throw("control period dt = {} s must be > 0", dt);

  JointMotion m;
  Pose X_BT;
  Matrix6X J;
  chain.ForwardKinematicsAndJacobian(q_measured, &X_BT, &J);
  m.tip_twist = CameraTwistToTipTwist(X_BT, X_TC, v_c);
  // Joint clamping: a joint whose step would cross its limit band is locked (its Jacobian column
  // removed) and the twist is solved again with the others, so a redundant arm keeps moving the camera
  // as asked instead of losing the clipped joint's share of the motion.
  const int n = chain.num_joints();
  std::vector<bool> locked(n, false);
  VectorX q_dot = VectorX::Zero(n);
  double scale = 1;
  for (int pass = 0; pass <= n; ++pass) {
    Eigen::MatrixXd J_free = J;
    for (int i = 0; i < n; ++i)
      if (locked[i]) J_free.col(i).setZero();
    const Eigen::MatrixXd J_pinv = DampedPseudoInverse(J_free, params.singular_value_threshold, params.max_damping,
                                                       &m.damping, &m.min_singular_value);
    q_dot = J_pinv * m.tip_twist;
    // Uniform scaling keeps the direction of motion (and so the camera's straight-line image motion).
    scale = 1;
    for (int i = 0; i < n; ++i) {
      const double limit = params.joint_velocity_fraction * chain.velocity()[i];
      if (limit > 0 && std::abs(q_dot[i]) * scale > limit) scale = limit / std::abs(q_dot[i]);
    }
    bool newly_locked = false;
    for (int i = 0; i < n; ++i) {
      if (locked[i]) continue;
      const double next = q_from[i] + q_dot[i] * scale * dt;
      if ((q_dot[i] < 0 && next < chain.lower()[i] + params.joint_limit_margin) ||
          (q_dot[i] > 0 && next > chain.upper()[i] - params.joint_limit_margin)) {
        locked[i] = true;
        newly_locked = true;
      }
    }
    if (!newly_locked) break;
    m.joint_limited = true;
  }
  q_dot *= scale;
  m.velocity_scale = scale;

  // Integrate, then keep inside the limits (a joint already past the margin may not go further out).
  m.q_next = q_from + q_dot * dt;
  for (int i = 0; i < n; ++i) {
    double lo = chain.lower()[i] + params.joint_limit_margin;
    double hi = chain.upper()[i] - params.joint_limit_margin;
    if (lo > hi) lo = hi = 0.5 * (chain.lower()[i] + chain.upper()[i]);
    lo = std::min(lo, std::max(q_from[i], chain.lower()[i]));
    hi = std::max(hi, std::min(q_from[i], chain.upper()[i]));
    const double clamped = std::clamp(m.q_next[i], lo, hi);
    if (clamped != m.q_next[i]) m.joint_limited = true;
    m.q_next[i] = clamped;
  }
  m.q_dot = (m.q_next - q_from) / dt;
  return m;
}

}  // namespace vsrrt
