#pragma once
// Helpers shared by the robot tests: the Baxter model, typical configurations, random draws.

#include <filesystem>
#include <random>
#include <string>

#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/robot_model.h"
#include "vsrrt/robot/test/shared_data.h"

namespace vsrrt::test {

/// models/baxter/baxter.urdf, loaded once.
inline const RobotModel& Baxter() {
  static const RobotModel model = RobotModel::FromUrdfFile(VSRRT_BAXTER_URDF);
  return model;
}

/// The reference URDF of the recorded data, or "" when the shared data folder is missing.
inline std::string ReferenceUrdfPath() {
  const std::string path = std::string(VSRRT_SHARED_DATA_DIR) + "/baxter/baxter.urdf";
  return std::filesystem::exists(path) ? path : std::string();
}

/// Baxter's untucked "ready" pose of the left arm (s0 s1 e0 e1 w0 w1 w2) [rad].
inline VectorX LeftReady() {
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  return q;
}

/// The camera looking straight down at (x, y, z) in the base frame: optical z = -z_W, x = y_W,
/// y = x_W (the top of the image towards the robot; then the hand's x points forward).
inline Pose LookingDown(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0,  //
      1, 0, 0,            //
      0, 0, -1;
  X.translation() = Vector3(x, y, z);
  return X;
}

}  // namespace vsrrt::test
