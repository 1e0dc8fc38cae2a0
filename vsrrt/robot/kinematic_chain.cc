#include "vsrrt/robot/kinematic_chain.h"

#include <algorithm>
#include <cmath>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// Uniform in [0, 1) from the raw 64 bits (the same on every standard library, unlike
// std::uniform_real_distribution).
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

KinematicChain::KinematicChain(const RobotModel& model, const std::string& base_link, const std::string& tip_link)
    : base_link_(base_link), tip_link_(tip_link), num_model_movable_(model.num_movable()) {
  const int base = model.LinkIndex(base_link);
  const int tip = model.LinkIndex(tip_link);

  // The joints from the tip up to the base, then reversed.
  std::vector<int> path;
  int link = tip;
  while (link != base) {
    const int j = model.links()[link].parent_joint;
    if (j < 0) Throw("cannot make a chain from '{}' to '{}': '{}' is not below '{}'", base_link, tip_link, tip_link, base_link);
    path.push_back(j);
    link = model.joints()[j].parent_link;
  }
  std::reverse(path.begin(), path.end());

  // Fold fixed joints into constant transforms; map every joint axis onto z.
  const auto& movable = model.movable_joints();
  Frame acc;
  std::vector<double> lower, upper, velocity;
  for (int j : path) {
    const Joint& joint = model.joints()[j];
    if (joint.type == JointType::kPrismatic)
      Throw("cannot make a chain from '{}' to '{}': joint '{}' is prismatic (chains hold revolute joints only)",
            base_link, tip_link, joint.name);
    const Frame origin{joint.origin.linear(), joint.origin.translation()};
    acc.p += acc.R * origin.p;
    acc.R = acc.R * origin.R;
    if (joint.type != JointType::kRevolute) continue;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
    if ((joint.axis - Vector3::UnitZ()).norm() > 1e-15)
      A = Eigen::Quaterniond::FromTwoVectors(Vector3::UnitZ(), joint.axis).toRotationMatrix();
    acc.R = acc.R * A;
    fixed_.push_back(acc);
    align_.push_back(A);
    acc = Frame{A.transpose(), Vector3::Zero()};
    joint_names_.push_back(joint.name);
    movable_indices_.push_back(static_cast<int>(std::find(movable.begin(), movable.end(), j) - movable.begin()));
    lower.push_back(joint.lower);
    upper.push_back(joint.upper);
    velocity.push_back(joint.velocity);
  }
  fixed_.push_back(acc);
  if (num_joints() > kMaxJoints)
    Throw("chain '{}' -> '{}' has {} revolute joints; at most {} are supported", base_link, tip_link, num_joints(),
          kMaxJoints);
  lower_ = Eigen::Map<const VectorX>(lower.data(), num_joints());
  upper_ = Eigen::Map<const VectorX>(upper.data(), num_joints());
  velocity_ = Eigen::Map<const VectorX>(velocity.data(), num_joints());

  // Reach: rotations keep lengths, so the tip is at most the sum of the later translations away.
  p_first_ = fixed_[0].p;
  for (size_t i = 1; i < fixed_.size(); ++i) reach_ += fixed_[i].p.norm();
}

int KinematicChain::num_joints() const { return static_cast<int>(joint_names_.size()); }
const std::vector<std::string>& KinematicChain::joint_names() const { return joint_names_; }
const VectorX& KinematicChain::lower() const { return lower_; }
const VectorX& KinematicChain::upper() const { return upper_; }
const VectorX& KinematicChain::velocity() const { return velocity_; }

void KinematicChain::Evaluate(const double* q, Pose* X_BT, double* J) const {
  const int n = num_joints();
  Vector3 z[kMaxJoints], o[kMaxJoints];
  Eigen::Matrix3d R = fixed_[0].R;
  Vector3 p = fixed_[0].p;
  for (int i = 0; i < n; ++i) {
    // R <- R Rz(q_i): only the first two columns change.
    const double s = std::sin(q[i]), c = std::cos(q[i]);
    z[i] = R.col(2);
    o[i] = p;
    const Vector3 x = R.col(0), y = R.col(1);
    R.col(0) = c * x + s * y;
    R.col(1) = c * y - s * x;
    const Frame& f = fixed_[i + 1];
    p.noalias() += R * f.p;
    R = R * f.R;
  }
  if (X_BT) {
    X_BT->linear() = R;
    X_BT->translation() = p;
    X_BT->makeAffine();
  }
  if (J) {
    for (int i = 0; i < n; ++i) {
      Eigen::Map<Vector6> column(J + 6 * i);
      column.head<3>() = z[i].cross(p - o[i]);
      column.tail<3>() = z[i];
    }
  }
}

Pose KinematicChain::ForwardKinematics(const VectorX& q) const {
  if (q.size() != num_joints()) CheckPosition(q);
  Pose X;
  Evaluate(q.data(), &X, nullptr);
  return X;
}

Matrix6X KinematicChain::Jacobian(const VectorX& q) const {
  if (q.size() != num_joints()) CheckPosition(q);
  Matrix6X J(6, num_joints());
  Evaluate(q.data(), nullptr, J.data());
  return J;
}

void KinematicChain::ForwardKinematicsAndJacobian(const VectorX& q, Pose* X_BT, Matrix6X* J) const {
  if (q.size() != num_joints()) CheckPosition(q);
  if (J) J->resize(6, num_joints());
  Evaluate(q.data(), X_BT, J ? J->data() : nullptr);
}

void KinematicChain::ForwardKinematicsAndJacobian(const Eigen::Ref<const VectorX>& q, Pose* X_BT,
                                                  Eigen::Ref<Matrix6X> J) const {
  if (q.size() != num_joints()) Throw("chain '{}' -> '{}' needs {} joint values, got {}", base_link_, tip_link_,
                                      num_joints(), q.size());
  if (J.cols() != 0 && (J.cols() != num_joints() || J.outerStride() != 6))
    Throw("chain '{}' -> '{}': the Jacobian block must be 6 x {} and contiguous, got 6 x {}", base_link_, tip_link_,
          num_joints(), J.cols());
  Evaluate(q.data(), X_BT, J.cols() ? J.data() : nullptr);
}

std::vector<Pose> KinematicChain::JointFrames(const VectorX& q) const {
  if (q.size() != num_joints()) CheckPosition(q);
  const int n = num_joints();
  std::vector<Pose> frames;
  frames.reserve(n + 1);
  Eigen::Matrix3d R = fixed_[0].R;
  Vector3 p = fixed_[0].p;
  for (int i = 0; i < n; ++i) {
    R = R * Eigen::AngleAxisd(q[i], Vector3::UnitZ()).toRotationMatrix();
    Pose X = Pose::Identity();
    X.linear() = R * align_[i].transpose();
    X.translation() = p;
    frames.push_back(X);
    p += R * fixed_[i + 1].p;
    R = R * fixed_[i + 1].R;
  }
  Pose X_BT = Pose::Identity();
  X_BT.linear() = R;
  X_BT.translation() = p;
  frames.push_back(X_BT);
  return frames;
}

bool KinematicChain::WithinLimits(const VectorX& q, double tolerance) const {
  if (q.size() != num_joints()) return false;
  for (int i = 0; i < num_joints(); ++i)
    if (!std::isfinite(q[i]) || q[i] < lower_[i] - tolerance || q[i] > upper_[i] + tolerance) return false;
  return true;
}

void KinematicChain::CheckPosition(const VectorX& q) const {
  if (q.size() != num_joints())
    Throw("chain '{}' -> '{}' needs {} joint values, got {}", base_link_, tip_link_, num_joints(), q.size());
  for (int i = 0; i < num_joints(); ++i) {
    if (!std::isfinite(q[i])) Throw("joint '{}' = {} is not finite", joint_names_[i], q[i]);
    if (q[i] < lower_[i] || q[i] > upper_[i])
      Throw("joint '{}' = {:.6g} rad is outside [{:.6g}, {:.6g}]", joint_names_[i], q[i], lower_[i], upper_[i]);
  }
}

VectorX KinematicChain::Clamp(const VectorX& q) const {
  if (q.size() != num_joints()) CheckPosition(q);
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

VectorX KinematicChain::MidPosition() const {
  VectorX q(num_joints());
  for (int i = 0; i < num_joints(); ++i)
    q[i] = std::isfinite(lower_[i]) && std::isfinite(upper_[i]) ? 0.5 * (lower_[i] + upper_[i]) : 0.0;
  return q;
}

VectorX KinematicChain::RandomPosition(std::mt19937_64& rng) const {
  VectorX q(num_joints());
  for (int i = 0; i < num_joints(); ++i) {
    const double lo = std::isfinite(lower_[i]) ? lower_[i] : -M_PI;
    const double hi = std::isfinite(upper_[i]) ? upper_[i] : M_PI;
    q[i] = lo + (hi - lo) * Uniform01(rng);
  }
  return q;
}

VectorX KinematicChain::FromModelPositions(const VectorX& q_model) const {
  if (q_model.size() != num_model_movable_)
    Throw("chain '{}' -> '{}': the model has {} movable joints, got {} values", base_link_, tip_link_,
          num_model_movable_, q_model.size());
  VectorX q(num_joints());
  for (int i = 0; i < num_joints(); ++i) q[i] = q_model[movable_indices_[i]];
  return q;
}

}  // namespace vsrrt
