#pragma once
// Time parameterization of a joint-space path: linear segments with parabolic blends (LSPB) through
// the waypoints, per-joint velocity and acceleration limits, all joints synchronized per segment.
// A blend at a waypoint is centred on it and cuts the corner inside the triangle (entry point,
// waypoint, exit point), so the trajectory stays within the joint limits; the collision-aware variant
// stops exactly at any waypoint whose blend would collide.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/planning/planning_scene.h"

namespace vsrrt {

/// Limits and rates for timing. Velocity limits come from the model's URDF (<limit velocity>).
struct TimingParams {
  double velocity_scale = 1.0;       ///< Fraction (0, 1] of the velocity limits used.
  double acceleration_scale = 1.0;   ///< Fraction (0, 1] of the acceleration limits used.
  double default_acceleration = 2.0;  ///< Acceleration limit of joints not in max_acceleration [rad/s^2].
  double default_velocity = 1.0;     ///< Velocity limit of joints whose model limit is 0 / absent [rad/s].
  std::map<std::string, double> max_acceleration;  ///< Per-joint acceleration limits by name [rad/s^2].
  double max_blend_deviation = 0.1;  ///< Largest per-joint distance of a blend from its waypoint [rad].
  double control_rate_hz = 100;      ///< Rate of Trajectory::Sample() for the controller [Hz].
  double check_resolution_m = 0.005; ///< Collision check spacing of blends (max robot point motion) [m].
};

/// Reads TimingParams from YAML (fields as in the struct). @throws vsrrt::Error naming the field.
TimingParams ParseTimingParams(const YAML::Node& node, const std::string& context);

/// JSON of the parameters (for run records).
nlohmann::json ToJson(const TimingParams& params);

/// Velocity [rad/s] and acceleration [rad/s^2] limits of every movable joint (full q order), scaled.
/// @throws vsrrt::Error on a scale outside (0, 1], a non-positive limit or an unknown joint name.
void JointLimitsFor(const RobotModel& model, const TimingParams& params, VectorX* max_velocity,
                    VectorX* max_acceleration);

/// One sample of a trajectory.
struct TrajectoryPoint {
  double t = 0;  ///< [s]
  VectorX q;     ///< [rad]
  VectorX v;     ///< [rad/s]
  VectorX a;     ///< [rad/s^2]
};

/// A piecewise-quadratic joint trajectory starting and ending at rest.
class Trajectory {
 public:
  /// One piece: q(t) = q0 + v0 (t - t0) + a (t - t0)^2 / 2 for t in [t0, t1].
  struct Piece {
    double t0 = 0, t1 = 0;
    VectorX q0, v0, a;
    int waypoint = -1;    ///< Waypoint whose blend this piece is; -1 for a straight piece.
    bool corner = false;  ///< True for a blend between two moving segments (it cuts the corner).
  };
  Trajectory() = default;
  explicit Trajectory(std::vector<Piece> pieces, std::vector<double> waypoint_times);

  /// Duration [s] (0 for an empty trajectory).
  double duration() const { return pieces_.empty() ? 0.0 : pieces_.back().t1; }
  int dim() const { return pieces_.empty() ? 0 : static_cast<int>(pieces_.front().q0.size()); }
  bool empty() const { return pieces_.empty(); }
  const std::vector<Piece>& pieces() const { return pieces_; }
  /// Time [s] of each input waypoint: its blend's centre (within the deviation limit of it), or the
  /// moment the trajectory rests on it (first, last and stop waypoints).
  const std::vector<double>& waypoint_times() const { return waypoint_times_; }

  /// State at time t [s], clamped to [0, duration()]. @pre !empty()
  TrajectoryPoint Evaluate(double t) const;
  /// Samples at `rate_hz` from 0, plus the final state. @throws vsrrt::Error when rate_hz <= 0.
  std::vector<TrajectoryPoint> Sample(double rate_hz) const;

 private:
  std::vector<Piece> pieces_;
  std::vector<double> waypoint_times_;
};

/// LSPB through `waypoints` (each a joint vector of the same size as the limits): each segment at the
/// fastest common speed the velocity limits allow, a blend of constant acceleration at each waypoint
/// (at the start and end: from and to rest), segments slowed down until consecutive blends do not
/// overlap and until each blend passes within `max_deviation` [rad] (per joint) of its waypoint.
/// `stop_at[i]` (optional, per waypoint) makes the trajectory come to rest exactly at waypoint i.
/// Consecutive duplicate waypoints are merged.
/// @throws vsrrt::Error on sizes that do not match, non-finite values or non-positive limits.
Trajectory TimeParameterize(const std::vector<VectorX>& waypoints, const VectorX& max_velocity,
                            const VectorX& max_acceleration, const std::vector<bool>& stop_at = {},
                            double max_deviation = 0.1);

/// TimeParameterize with the model's limits, then every blend is checked at params.check_resolution_m
/// with `is_free` (full configurations); a waypoint whose blend collides becomes a stop (exact corner)
/// and the path is timed again. The straight parts follow the path, which the planner has checked.
/// `stops` (optional) receives the waypoints that had to stop.
Trajectory TimeParameterizeCollisionFree(const RobotCollisionModel& model, const std::vector<VectorX>& path,
                                         const TimingParams& params,
                                         const std::function<bool(const VectorX&)>& is_free,
                                         std::vector<int>* stops = nullptr);

/// JSON {"duration_s", "rate_hz", "t": [...], "q": [[...]...]} of the samples at `rate_hz` (q only).
nlohmann::json ToJson(const Trajectory& trajectory, double rate_hz);

}  // namespace vsrrt
