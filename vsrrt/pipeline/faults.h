#pragma once
// The fault matrix (docs/RELIABILITY.md): faults injected into a simulated mission, each a field of the
// mission config's `faults:` section. Every fault is off by default. They act where the true robot is
// simulated, never in the software under test: scene faults change what the Simulator is built from
// (ApplySceneFaults); the robot's own faults are SimulatedRobot's (simulated_robot.h): the wrist
// intrinsics it reports, a frozen wrist camera, and actuators (Simulator::SetActuatorFaults) that lag, are
// biased or stick from the first command on. A mission on a robot over ROS does not apply them.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// An object passing between the wrist camera and what it looks at (issue 15 (d), the fault matrix's
/// "object entering the wrist view"): scene.occluder, a thin textured slab, slides in across the goal
/// view along the goal camera's x axis at distance_m in front of it, covers `coverage` of the image
/// width, and slides out again. Times are from the first image of the servo's wrist stream.
struct WristOccluderFault {
  double start_s = -1;     ///< When it starts to slide in [s]; < 0: no occluder.
  double duration_s = 1.0; ///< From the start of its slide in to the end of its slide out [s]; @pre >= 2 transit_s.
  double transit_s = 0.2;  ///< Each slide, in and out [s]; @pre > 0.
  double coverage = 1.0;   ///< Fraction of the goal view's width it covers at most (1: all of it); @pre in (0, 1].
  double distance_m = 0.1; ///< In front of the goal camera along its optical axis [m]; @pre > 0.02.
  bool enabled() const { return start_s >= 0; }
};

/// The faults of one run; the defaults are none.
struct FaultParams {
  /// The pedestal camera's true pose vs the one the software believes: [dx, dy, dz] [m], [rx, ry, rz] [deg]
  /// (X_WC_reported = X_WC * X_error, as DepthCameraSpec::calibration_error).
  std::array<double, 6> pedestal_camera_pose_error{};
  /// A pedestal camera pose error of exactly [t, r] ([m], [deg]; YAML `pedestal_camera_pose_error_random`):
  /// a translation of length t and a turn of r about the camera's centre, their directions drawn from the
  /// scene's seed (one error per seeded scene; see PedestalPoseErrorForSeed); composed after the fixed one.
  std::array<double, 2> pedestal_camera_pose_error_random{};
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
  /// The object passing through the wrist view (`wrist_occluder: {start_s, duration_s, transit_s,
  /// coverage, distance_m}`); none by default.
  WristOccluderFault wrist_occluder;
  /// The target object (scene.target) painted one flat colour: its texture gone.
  bool texture_less_target = false;
  /// The first n pedestal frames are lost: every depth pixel NaN (no return), as a dropped frame.
  int depth_frames_dropped = 0;

  /// @throws vsrrt::Error naming the field when a value is out of range.
  void Validate() const;
  /// Reads the `faults` section. @throws vsrrt::Error naming `context` and the field.
  static FaultParams FromYaml(const YAML::Node& node, const std::string& context);
  nlohmann::json ToJson() const;
  /// The actuator faults for Simulator::SetActuatorFaults.
  ActuatorFaults actuator() const;
};

/// The error of `pedestal_camera_pose_error_random` = [t_m, r_deg] for a scene seed: the translation's and
/// the rotation axis's directions uniform on the sphere (a SplitMix64 stream of the seed, the same on every
/// platform), lengths exactly t_m [m] and r_deg [deg].
Pose PedestalPoseErrorForSeed(double t_m, double r_deg, std::uint64_t seed);

/// Applies the scene faults (pedestal camera pose error, depth noise and dropout, unreachable goal, the
/// texture-less target, and the occluder's slab for wrist_occluder).
void ApplySceneFaults(const FaultParams& faults, Scene* scene);

/// The occluder's full extents [m] for a camera of `intrinsics`: 2.8 x 3.2 times the view's half width
/// and height at distance_m, 5 mm thick.
Vector3 OccluderSize(const WristOccluderFault& fault, const CameraIntrinsics& intrinsics);

/// Where the occluder is `t` [s] after the wrist stream's start, in world, for the goal camera pose
/// X_WG: centred on the goal camera's optical axis at distance_m (its leading edge at x = hv (2.6 c - 1.3),
/// hv the view's half width there, c the coverage now: 0 outside the view, 1 past its far side); nullopt
/// before start_s and after start_s + duration_s (it is parked).
std::optional<Pose> OccluderPoseAt(const WristOccluderFault& fault, const Pose& X_WG, const CameraIntrinsics& intrinsics,
                                   double t);

/// The intrinsics the software believes: fx, fy off by wrist_intrinsics_error.
CameraIntrinsics BelievedWristIntrinsics(const FaultParams& faults, const CameraIntrinsics& truth);

/// The largest joint step over what its velocity limit allows in one period: max_i |dq_i| / (v_i * period)
/// over joints with a positive limit. Above 1 the command jumped. @pre dq and velocity the same size.
double StepVelocityRatio(const VectorX& dq, const VectorX& velocity, double period);

}  // namespace vsrrt
