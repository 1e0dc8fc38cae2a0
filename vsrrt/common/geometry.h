#pragma once
// Geometry types shared by every stage (Eigen), and small conversions between them.
// Conventions: X_AB is the pose of frame B in frame A; p_AP a point P in A; angles in [rad].

#include <cmath>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vsrrt {

using Pose = Eigen::Isometry3d;  ///< Rigid transform X_AB.
using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using VectorX = Eigen::VectorXd;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

inline constexpr double kRadToDeg = 180.0 / M_PI;  ///< Degrees per radian.
inline constexpr double kDegToRad = M_PI / 180.0;  ///< Radians per degree.

/// Rotation from roll-pitch-yaw [rad], URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(const Vector3& rpy);

/// Roll-pitch-yaw [rad] of a rotation, URDF convention (inverse of RotationFromRpy).
Vector3 RpyFromRotation(const Eigen::Matrix3d& R);

/// Pose from a translation [m] and roll-pitch-yaw [rad].
Pose MakePose(const Vector3& xyz, const Vector3& rpy = Vector3::Zero());

/// Rotation about a unit axis by an angle [rad].
Eigen::Matrix3d AxisAngle(const Vector3& axis, double angle);

/// Translation distance [m] between two poses.
double PositionError(const Pose& a, const Pose& b);

/// Rotation angle [rad] of a^-1 b (geodesic distance of the orientations), in [0, pi].
double OrientationError(const Pose& a, const Pose& b);

/// Twist-like 6-vector error [v; w] taking `from` to `to`, both expressed in the common frame:
/// v = p_to - p_from [m], w = axis * angle of R_to R_from^T [rad].
Vector6 PoseError(const Pose& from, const Pose& to);

/// True when every coefficient of the pose is finite and its rotation is orthonormal (1e-6).
bool IsValidPose(const Pose& X);

/// "[x, y, z]" with 6 digits, for messages.
std::string ToString(const Vector3& v);

/// "xyz [x, y, z] rpy [r, p, y]" for messages.
std::string ToString(const Pose& X);

}  // namespace vsrrt
