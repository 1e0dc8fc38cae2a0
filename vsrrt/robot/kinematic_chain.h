#pragma once
// A serial chain of a RobotModel (default: the left arm, base to left_hand_camera): forward
// kinematics, the geometric Jacobian and inverse kinematics, all in the chain's base frame.

#include <random>
#include <string>
#include <vector>

#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// Serial chain from `base_link` to `tip_link`; fixed joints are folded into constant transforms.
class KinematicChain {
 public:
  /// @throws vsrrt::Error when either link is unknown or tip is not below base.
  KinematicChain(const RobotModel& model, const std::string& base_link = "base",
                 const std::string& tip_link = "left_hand_camera");

  int num_joints() const;
  const std::vector<std::string>& joint_names() const;
  const VectorX& lower() const;     ///< [rad]
  const VectorX& upper() const;     ///< [rad]
  const VectorX& velocity() const;  ///< [rad/s]

  /// X_BT: pose of the tip in the base frame. @pre q.size() == num_joints()
  Pose ForwardKinematics(const VectorX& q) const;

  /// Poses of each joint frame (after its rotation), then the tip: num_joints()+1 poses, in base.
  std::vector<Pose> JointFrames(const VectorX& q) const;

  /// 6xN geometric Jacobian of the tip, rows [v; w] in the base frame, v of the tip origin.
  Matrix6X Jacobian(const VectorX& q) const;

  /// FK and Jacobian in one pass (the fast path for IK and servo).
  void ForwardKinematicsAndJacobian(const VectorX& q, Pose* X_BT, Matrix6X* J) const;

  /// True when every q[i] is finite and within [lower, upper] (tolerance [rad]).
  bool WithinLimits(const VectorX& q, double tolerance = 0) const;

  /// @throws vsrrt::Error naming the joint, its value and its limits when q is outside or not finite,
  /// or naming the size mismatch.
  void CheckPosition(const VectorX& q) const;
  // ... implementation details are the helper's choice
};

}  // namespace vsrrt
