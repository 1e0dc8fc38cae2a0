#include "vsrrt/planning/trajectory.h"

#include <algorithm>
#include <cmath>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {

TimingParams ParseTimingParams(const YAML::Node& node, const std::string& context) {
  TimingParams p;
  if (!node || node.IsNull()) return p;
  CheckFields(node,
              {"velocity_scale", "acceleration_scale", "default_acceleration", "default_velocity", "max_acceleration",
               "control_rate_hz", "max_blend_deviation", "check_resolution_m"},
              context);
  p.velocity_scale = ReadFieldOr(node, "velocity_scale", context, p.velocity_scale);
  p.acceleration_scale = ReadFieldOr(node, "acceleration_scale", context, p.acceleration_scale);
  p.default_acceleration = ReadFieldOr(node, "default_acceleration", context, p.default_acceleration);
  p.default_velocity = ReadFieldOr(node, "default_velocity", context, p.default_velocity);
  p.control_rate_hz = ReadFieldOr(node, "control_rate_hz", context, p.control_rate_hz);
  p.max_blend_deviation = ReadFieldOr(node, "max_blend_deviation", context, p.max_blend_deviation);
  p.check_resolution_m = ReadFieldOr(node, "check_resolution_m", context, p.check_resolution_m);
  if (node["max_acceleration"]) {
    if (!node["max_acceleration"].IsMap()) Throw("{}: 'max_acceleration' must be a map joint: rad/s^2", context);
    for (const auto& kv : node["max_acceleration"]) p.max_acceleration[kv.first.as<std::string>()] = kv.second.as<double>();
  }
  return p;
}

nlohmann::json ToJson(const TimingParams& p) {
  return {{"velocity_scale", p.velocity_scale},         {"acceleration_scale", p.acceleration_scale},
          {"default_acceleration", p.default_acceleration}, {"default_velocity", p.default_velocity},
          {"max_acceleration", p.max_acceleration},     {"control_rate_hz", p.control_rate_hz},
          {"max_blend_deviation", p.max_blend_deviation},
          {"check_resolution_m", p.check_resolution_m}};
}

void JointLimitsFor(const RobotModel& model, const TimingParams& p, VectorX* max_velocity, VectorX* max_acceleration) {
  if (!(p.velocity_scale > 0 && p.velocity_scale <= 1))
    Throw("timing: velocity_scale = {} must be in (0, 1]", p.velocity_scale);
  if (!(p.acceleration_scale > 0 && p.acceleration_scale <= 1))
    Throw("timing: acceleration_scale = {} must be in (0, 1]", p.acceleration_scale);
  if (!(p.default_acceleration > 0) || !std::isfinite(p.default_acceleration))
    Throw("timing: default_acceleration = {} rad/s^2 must be > 0", p.default_acceleration);
  if (!(p.default_velocity > 0) || !std::isfinite(p.default_velocity))
    Throw("timing: default_velocity = {} rad/s must be > 0", p.default_velocity);
  const int n = model.num_movable();
  max_velocity->resize(n);
  max_acceleration->resize(n);
  const auto names = model.movable_joint_names();
  for (const auto& [name, value] : p.max_acceleration) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      Throw("timing: max_acceleration names joint '{}', which is not a movable joint of '{}'", name, model.name());
    if (!(value > 0) || !std::isfinite(value)) Throw("timing: max_acceleration of '{}' = {} must be > 0", name, value);
  }
  for (int k = 0; k < n; ++k) {
    const Joint& j = model.joints()[model.movable_joints()[k]];
    const double v = j.velocity > 0 && std::isfinite(j.velocity) ? j.velocity : p.default_velocity;
    const auto it = p.max_acceleration.find(j.name);
    const double a = it != p.max_acceleration.end() ? it->second : p.default_acceleration;
    (*max_velocity)[k] = v * p.velocity_scale;
    (*max_acceleration)[k] = a * p.acceleration_scale;
  }
}

Trajectory::Trajectory(std::vector<Piece> pieces, std::vector<double> waypoint_times)
    : pieces_(std::move(pieces)), waypoint_times_(std::move(waypoint_times)) {}

TrajectoryPoint Trajectory::Evaluate(double t) const {
  if (pieces_.empty()) Throw("Trajectory::Evaluate on an empty trajectory");
  t = std::clamp(t, 0.0, duration());
  // Last piece starting at or before t.
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double x, const Piece& p) { return x < p.t0; });
  const Piece& p = it == pieces_.begin() ? pieces_.front() : *(it - 1);
  const double dt = std::min(t, p.t1) - p.t0;
  TrajectoryPoint out;
  out.t = t;
  out.q = p.q0 + p.v0 * dt + 0.5 * p.a * dt * dt;
  out.v = p.v0 + p.a * dt;
  out.a = p.a;
  return out;
}

std::vector<TrajectoryPoint> Trajectory::Sample(double rate_hz) const {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) Throw("Trajectory::Sample: rate = {} Hz must be > 0", rate_hz);
  std::vector<TrajectoryPoint> out;
  if (pieces_.empty()) return out;
  const double T = duration();
  const long n = static_cast<long>(std::floor(T * rate_hz + 1e-9));
  for (long k = 0; k <= n; ++k) out.push_back(Evaluate(static_cast<double>(k) / rate_hz));
  if (out.back().t < T - 1e-12) out.push_back(Evaluate(T));
  return out;
}

namespace {

// Rest-to-rest LSPB through p[0..N] (no consecutive duplicates), appended from time t_start.
// `times` receives the blend-centre time of each waypoint.
void TimeRestToRest(const std::vector<VectorX>& p, const std::vector<int>& index, const VectorX& vmax,
                    const VectorX& amax, double max_deviation, double t_start, std::vector<Trajectory::Piece>* pieces,
                    std::vector<double>* times) {
  const int N = static_cast<int>(p.size()) - 1;
  const int d = static_cast<int>(vmax.size());
  if (N == 0) {
    times->push_back(t_start);
    return;
  }
  std::vector<VectorX> delta(N);
  std::vector<double> T(N);
  for (int i = 0; i < N; ++i) {
    delta[i] = p[i + 1] - p[i];
    T[i] = 0;
    for (int j = 0; j < d; ++j) T[i] = std::max(T[i], std::abs(delta[i][j]) / vmax[j]);
  }
  // Velocity of segment i; the virtual segments before and after are at rest.
  const auto velocity = [&](int i) -> VectorX { return (i < 0 || i >= N) ? VectorX(VectorX::Zero(d)) : VectorX(delta[i] / T[i]); };
  const auto blend = [&](int i) {
    const VectorX dv = velocity(i) - velocity(i - 1);
    double tb = 0;
    for (int j = 0; j < d; ++j) tb = std::max(tb, std::abs(dv[j]) / amax[j]);
    return tb;
  };
  // Slow segments down until the two blends on each fit inside it, and each corner blend stays within
  // max_deviation of its waypoint (the deviation there is |v_out - v_in| tb / 8, which falls as 1 / T^2).
  for (int pass = 0; pass < 100000; ++pass) {
    bool changed = false;
    for (int i = 0; i < N; ++i) {
      const double need = 0.5 * blend(i) + 0.5 * blend(i + 1);
      if (need > T[i] * (1 + 1e-12)) {
        T[i] = std::max(T[i] * 1.001, std::sqrt(T[i] * need));
        changed = true;
      }
    }
    for (int i = 1; i < N; ++i) {
      const double deviation = (velocity(i) - velocity(i - 1)).cwiseAbs().maxCoeff() * blend(i) / 8;
      if (deviation > max_deviation * (1 + 1e-12)) {
        const double f = std::max(1.001, std::sqrt(deviation / max_deviation));
        T[i - 1] *= f;
        T[i] *= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  std::vector<double> tb(N + 1);
  for (int i = 0; i <= N; ++i) tb[i] = blend(i);
  // Virtual waypoint times tau; the trajectory starts half a blend before tau_0.
  std::vector<double> tau(N + 1);
  tau[0] = t_start + 0.5 * tb[0];
  for (int i = 0; i < N; ++i) tau[i + 1] = tau[i] + T[i];
  for (int i = 0; i <= N; ++i) {
    // Corner blends are centred on their waypoint; at the ends the trajectory rests on it.
    times->push_back(i == 0 ? t_start : i == N ? tau[N] + 0.5 * tb[N] : tau[i]);
    const VectorX v_in = velocity(i - 1), v_out = velocity(i);
    if (tb[i] > 0) {
      Trajectory::Piece b;
      b.t0 = tau[i] - 0.5 * tb[i];
      b.t1 = tau[i] + 0.5 * tb[i];
      b.q0 = p[i] - v_in * (0.5 * tb[i]);
      b.v0 = v_in;
      b.a = (v_out - v_in) / tb[i];
      b.waypoint = index[i];
      b.corner = i > 0 && i < N;
      pieces->push_back(b);
    }
    if (i < N) {
      Trajectory::Piece s;
      s.t0 = tau[i] + 0.5 * tb[i];
      s.t1 = tau[i + 1] - 0.5 * tb[i + 1];
      s.q0 = p[i] + v_out * (0.5 * tb[i]);
      s.v0 = v_out;
      s.a = VectorX::Zero(d);
      if (s.t1 > s.t0) pieces->push_back(s);
    }
  }
}

}  // namespace

namespace {

// The timing for a given set of stops (inputs already checked).
Trajectory TimeWithStops(const std::vector<VectorX>& waypoints, const VectorX& vmax, const VectorX& amax,
                         const std::vector<bool>& stop_at, double max_deviation) {
  const int d = static_cast<int>(vmax.size());
  // Split at stops (and merge duplicates); each part is timed from rest to rest.
  std::vector<Trajectory::Piece> pieces;
  std::vector<VectorX> part{waypoints[0]};
  std::vector<int> part_index{0};
  std::vector<double> all_times(waypoints.size(), 0.0);
  double t = 0;
  const auto flush = [&]() {
    std::vector<double> part_times;
    TimeRestToRest(part, part_index, vmax, amax, max_deviation, t, &pieces, &part_times);
    for (std::size_t k = 0; k < part_index.size(); ++k) all_times[part_index[k]] = part_times[k];
    if (!pieces.empty()) t = pieces.back().t1;
  };
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    if ((waypoints[i] - part.back()).cwiseAbs().maxCoeff() <= 1e-12) {
      all_times[i] = -1;  // filled below with its twin's time
      continue;
    }
    part.push_back(waypoints[i]);
    part_index.push_back(static_cast<int>(i));
    if (!stop_at.empty() && stop_at[i] && i + 1 < waypoints.size()) {
      flush();
      part = {waypoints[i]};
      part_index = {static_cast<int>(i)};
    }
  }
  flush();
  for (std::size_t i = 1; i < all_times.size(); ++i)
    if (all_times[i] < 0) all_times[i] = all_times[i - 1];
  if (pieces.empty()) {
    // All waypoints equal: a zero-length trajectory at rest.
    Trajectory::Piece rest;
    rest.q0 = waypoints[0];
    rest.v0 = VectorX::Zero(d);
    rest.a = VectorX::Zero(d);
    pieces.push_back(rest);
  }
  return Trajectory(std::move(pieces), std::move(all_times));
}

}  // namespace

Trajectory TimeParameterize(const std::vector<VectorX>& waypoints, const VectorX& vmax, const VectorX& amax,
                            const std::vector<bool>& stop_at, double max_deviation) {
  if (!(max_deviation > 0)) Throw("TimeParameterize: max_deviation = {} rad must be > 0", max_deviation);
  const int d = static_cast<int>(vmax.size());
  if (amax.size() != d) Throw("TimeParameterize: {} velocity limits but {} acceleration limits", d, amax.size());
  for (int j = 0; j < d; ++j)
    if (!(vmax[j] > 0) || !(amax[j] > 0) || !std::isfinite(vmax[j]) || !std::isfinite(amax[j]))
      Throw("TimeParameterize: joint {} has non-positive limits (velocity {}, acceleration {})", j, vmax[j], amax[j]);
  if (!stop_at.empty() && stop_at.size() != waypoints.size())
    Throw("TimeParameterize: stop_at has {} entries for {} waypoints", stop_at.size(), waypoints.size());
  if (waypoints.empty()) return {};
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (waypoints[i].size() != d) Throw("TimeParameterize: waypoint {} has {} values, expected {}", i, waypoints[i].size(), d);
    if (!waypoints[i].allFinite()) Throw("TimeParameterize: waypoint {} has a non-finite value", i);
  }
  // Blend everywhere, then stop at waypoints where that is faster (sharp corners at speed), greedily;
  // never slower than stopping at every waypoint.
  std::vector<bool> stop = stop_at.empty() ? std::vector<bool>(waypoints.size(), false) : stop_at;
  Trajectory best = TimeWithStops(waypoints, vmax, amax, stop, max_deviation);
  for (std::size_t i = 1; i + 1 < waypoints.size(); ++i) {
    if (stop[i]) continue;
    stop[i] = true;
    Trajectory trial = TimeWithStops(waypoints, vmax, amax, stop, max_deviation);
    if (trial.duration() < best.duration() - 1e-12) best = std::move(trial);
    else stop[i] = false;
  }
  Trajectory all = TimeWithStops(waypoints, vmax, amax, std::vector<bool>(waypoints.size(), true), max_deviation);
  return all.duration() < best.duration() - 1e-12 ? all : best;
}

Trajectory TimeParameterizeCollisionFree(const RobotCollisionModel& model, const std::vector<VectorX>& path,
                                         const TimingParams& params, const std::function<bool(const VectorX&)>& is_free,
                                         std::vector<int>* stops) {
  if (!(params.check_resolution_m > 0)) Throw("timing: check_resolution_m = {} m must be > 0", params.check_resolution_m);
  VectorX vmax, amax;
  JointLimitsFor(model.robot(), params, &vmax, &amax);
  std::vector<bool> stop(path.size(), false);
  if (stops) stops->clear();
  for (std::size_t round = 0; round <= path.size(); ++round) {
    Trajectory traj = TimeParameterize(path, vmax, amax, stop, params.max_blend_deviation);
    if (traj.empty()) return traj;
    // Check every corner blend; the rest blends at stops and ends stay on the path's segments.
    bool changed = false;
    for (const auto& piece : traj.pieces()) {
      if (!piece.corner || stop[piece.waypoint]) continue;
      // Each joint's speed is at most max(|v_in|, |v_out|) during the blend: bound the robot's motion.
      const VectorX v1 = piece.v0 + piece.a * (piece.t1 - piece.t0);
      double bound = 0;
      for (int k = 0; k < model.num_joints(); ++k)
        bound += std::max(std::abs(piece.v0[k]), std::abs(v1[k])) * (piece.t1 - piece.t0) * model.lever_arm(k);
      const int n = std::max(2, static_cast<int>(std::ceil(bound / params.check_resolution_m)));
      for (int k = 0; k <= n; ++k) {
        const VectorX q = traj.Evaluate(piece.t0 + (piece.t1 - piece.t0) * k / n).q;
        if (!is_free(q)) {
          stop[piece.waypoint] = true;
          changed = true;
          if (stops) stops->push_back(piece.waypoint);
          break;
        }
      }
    }
    if (!changed) return traj;
  }
  return TimeParameterize(path, vmax, amax, std::vector<bool>(path.size(), true));
}

nlohmann::json ToJson(const Trajectory& trajectory, double rate_hz) {
  nlohmann::json t = nlohmann::json::array(), q = nlohmann::json::array();
  for (const auto& s : trajectory.Sample(rate_hz)) {
    t.push_back(s.t);
    q.push_back(std::vector<double>(s.q.data(), s.q.data() + s.q.size()));
  }
  return {{"duration_s", trajectory.duration()}, {"rate_hz", rate_hz}, {"t", t}, {"q", q}};
}

}  // namespace vsrrt
