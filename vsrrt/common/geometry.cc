#include "vsrrt/common/geometry.h"

#include <cmath>

#include <fmt/format.h>

namespace vsrrt {

Eigen::Matrix3d RotationFromRpy(const Vector3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

Vector3 RpyFromRotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin(p).
  const double c = std::hypot(R(0, 0), R(1, 0));
  const double pitch = std::atan2(-R(2, 0), c);
  if (c < 1e-9) {
    // Gimbal lock (pitch = +-pi/2): only roll -+ yaw is defined; put it all in roll.
    return {std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0};
  }
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Pose MakePose(const Vector3& xyz, const Vector3& rpy) {
  Pose X = Pose::Identity();
  X.linear() = RotationFromRpy(rpy);
  X.translation() = xyz;
  return X;
}

Eigen::Matrix3d AxisAngle(const Vector3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

double PositionError(const Pose& a, const Pose& b) { return (a.translation() - b.translation()).norm(); }

double OrientationError(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Vector6 PoseError(const Pose& from, const Pose& to) {
  Vector6 e;
  e.head<3>() = to.translation() - from.translation();
  const Eigen::AngleAxisd aa(to.linear() * from.linear().transpose());
  e.tail<3>() = aa.axis() * aa.angle();
  return e;
}

bool IsValidPose(const Pose& X) {
  if (!X.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = X.linear();
  return (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0;
}

std::string ToString(const Vector3& v) { return fmt::format("[{:.6g}, {:.6g}, {:.6g}]", v.x(), v.y(), v.z()); }

std::string ToString(const Pose& X) {
  return fmt::format("xyz {} rpy {}", ToString(Vector3(X.translation())), ToString(RpyFromRotation(X.linear())));
}

}  // namespace vsrrt
