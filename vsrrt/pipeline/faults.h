#pragma once
// The fault matrix (docs/RELIABILITY.md): faults injected into a simulated mission, each a field of the
// mission config's `faults:` section. Every fault is off by default. They act where the true robot is
// simulated, never in the software under test: scene faults change what the Simulator is built from
// (ApplySceneFaults); the robot's own faults are SimulatedRobot's (simulated_robot.h): the wrist
// intrinsics it reports, a frozen wrist camera, and actuators (Simulator::SetActuatorFaults) that lag, are
// biased or stick from the first command on. A mission on a robot over ROS does not apply them.

#include <array>
#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// The faults of one run; the defaults are none.
struct FaultParams {
  /// The pedestal camera's true pose vs the one the software believes: [dx, dy, dz] [m], [rx, ry, rz] [deg]
  /// (X_WC_reported = X_WC * X_error, as DepthCameraSpec::calibration_error).
  std::array<double, 6> pedestal_camera_pose_error{};
  /// 0: the scene's depth noise as it is; k > 0: the noise model on with its sigmas times k.
  double depth_noise_scale = 0;
  /// Fraction of the pedestal depth pixels dropped (NaN), in [0, 1).
  double depth_dropout = 0;
  /// The wrist camera's focal lengths as the software believes them, off by this fraction (0.05: +5 %).
  double wrist_intrinsics_error = 0;
  /// From this servo image on, the wrist camera delivers the same frame (a frozen driver); -1: never.
  int wrist_image_frozen_after = -1;
  /// Added to every joint position target [deg] once execution starts.
  double actuator_bias_deg = 0;
  /// First-order lag of the joint position targets, time constant [s]; 0: none.
  double actuator_lag_s = 0;
  /// This joint's actuator holds its target from the start of execution; empty: none.
  std::string stuck_joint;
  /// The goal moved 2 m above where it was: out of the arm's reach.
  bool unreachable_goal = false;

  /// @throws vsrrt::Error naming the field when a value is out of range.
  void Validate() const;
  /// Reads the `faults` section. @throws vsrrt::Error naming `context` and the field.
  static FaultParams FromYaml(const YAML::Node& node, const std::string& context);
  nlohmann::json ToJson() const;
  /// The actuator faults for Simulator::SetActuatorFaults.
  ActuatorFaults actuator() const;
};

/// Applies the scene faults (pedestal camera pose error, depth noise and dropout, unreachable goal).
void ApplySceneFaults(const FaultParams& faults, Scene* scene);

/// The intrinsics the software believes: fx, fy off by wrist_intrinsics_error.
CameraIntrinsics BelievedWristIntrinsics(const FaultParams& faults, const CameraIntrinsics& truth);

/// The largest joint step over what its velocity limit allows in one period: max_i |dq_i| / (v_i * period)
/// over joints with a positive limit. Above 1 the command jumped. @pre dq and velocity the same size.
double StepVelocityRatio(const VectorX& dq, const VectorX& velocity, double period);

}  // namespace vsrrt
