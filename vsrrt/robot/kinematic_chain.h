#pragma once
// A serial chain of a RobotModel (from a base link to a tip link): forward
// kinematics, the geometric Jacobian and inverse kinematics, all in the chain's base frame.
// Inverse kinematics lives in inverse_kinematics.h.

#include <random>
#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// Serial chain from `base_link` to `tip_link`; fixed joints are folded into constant transforms.
/// The chain copies what it needs from the model (it does not refer to the model afterwards).
/// FK and Jacobian cost well under 1 us for a 7-joint arm and do not allocate when the outputs
/// already have their size.
class KinematicChain {
 public:
  /// Largest number of revolute joints a chain may have (fixed-capacity buffers in IK).
  static constexpr int kMaxJoints = 16;

  /// @throws vsrrt::Error when either link is unknown, tip is not below base, or the chain has more
  /// than kMaxJoints revolute joints.
  KinematicChain(const RobotModel& model, const std::string& base_link, const std::string& tip_link);

  int num_joints() const;                               ///< Revolute joints from base to tip.
  const std::vector<std::string>& joint_names() const;  ///< Their names, base to tip (q order).
  const VectorX& lower() const;     ///< [rad]
  const VectorX& upper() const;     ///< [rad]
  const VectorX& velocity() const;  ///< [rad/s]
  const std::string& base_link() const { return base_link_; }  ///< Frame B of every result.
  const std::string& tip_link() const { return tip_link_; }    ///< Frame T whose pose FK gives.
  /// For each chain joint, its position in the model's full q (RobotModel::movable_joints() order).
  const std::vector<int>& movable_indices() const { return movable_indices_; }

  /// X_BT: pose of the tip in the base frame. Positions outside the limits are evaluated too.
  /// @throws vsrrt::Error when q.size() != num_joints() (as do the other evaluations).
  Pose ForwardKinematics(const VectorX& q) const;

  /// Poses of each joint frame (after its rotation), then the tip: num_joints()+1 poses, in base.
  std::vector<Pose> JointFrames(const VectorX& q) const;

  /// 6xN geometric Jacobian of the tip, rows [v; w] in the base frame, v of the tip origin.
  Matrix6X Jacobian(const VectorX& q) const;

  /// FK and Jacobian in one pass (the fast path for IK and servo). Either output may be null.
  /// Allocates only when *J does not already have size 6 x num_joints().
  void ForwardKinematicsAndJacobian(const VectorX& q, Pose* X_BT, Matrix6X* J) const;

  /// As above into any 6 x num_joints() column-major block (e.g. a fixed-size Eigen matrix); never
  /// allocates. Pass a zero-column J to skip the Jacobian. @pre q.size() == num_joints()
  void ForwardKinematicsAndJacobian(const Eigen::Ref<const VectorX>& q, Pose* X_BT,
                                    Eigen::Ref<Matrix6X> J) const;

  /// True when every q[i] is finite and within [lower, upper] (tolerance [rad]).
  bool WithinLimits(const VectorX& q, double tolerance = 0) const;

  /// @throws vsrrt::Error naming the joint, its value and its limits when q is outside or not finite,
  /// or naming the size mismatch.
  void CheckPosition(const VectorX& q) const;

  /// q with each entry clamped to [lower, upper]. @pre q.size() == num_joints()
  VectorX Clamp(const VectorX& q) const;

  /// The middle of every joint's range [rad] (0 for an unlimited joint).
  VectorX MidPosition() const;

  /// A uniformly random position within the limits (unlimited joints: [-pi, pi]) [rad].
  VectorX RandomPosition(std::mt19937_64& rng) const;

  /// The chain's positions taken out of a full model q. @throws vsrrt::Error on a size mismatch.
  VectorX FromModelPositions(const VectorX& q_model) const;

  /// Upper bound [m] of the distance from the first joint's origin to the tip over all q.
  double reach() const { return reach_; }
  /// Origin of the first joint in the base frame [m] (fixed: it does not move with q).
  const Vector3& first_joint_position() const { return p_first_; }

 private:
  // A rigid transform kept as rotation + translation (cheaper than a 4x4 product).
  struct Frame {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Vector3 p = Vector3::Zero();
  };
  void Evaluate(const double* q, Pose* X_BT, double* J) const;

  std::string base_link_, tip_link_;
  std::vector<std::string> joint_names_;
  std::vector<int> movable_indices_;
  int num_model_movable_ = 0;
  VectorX lower_, upper_, velocity_;
  // Joint i's axis is mapped onto z: fixed_[i] takes the previous (axis-aligned) joint frame, or the
  // base for i = 0, to the axis-aligned frame of joint i; fixed_[n] goes on to the tip.
  std::vector<Frame> fixed_;
  // align_[i]: the axis-aligned frame of joint i in its URDF joint frame (identity for z axes).
  std::vector<Eigen::Matrix3d> align_;
  double reach_ = 0;
  Vector3 p_first_ = Vector3::Zero();
};

}  // namespace vsrrt
