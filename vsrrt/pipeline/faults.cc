#include "vsrrt/pipeline/faults.h"

#include <algorithm>
#include <cmath>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/split_mix64.h"

namespace vsrrt {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

void CheckFinite(double v, const char* name) {
  if (!std::isfinite(v)) Throw("faults.{} = {} must be finite", name, v);
}

// A direction uniform on the unit sphere.
Vector3 UniformDirection(SplitMix64& draw) {
  const double z = 2 * draw.Uniform() - 1, phi = 2 * M_PI * draw.Uniform(), rho = std::sqrt(std::max(0.0, 1 - z * z));
  return Vector3(rho * std::cos(phi), rho * std::sin(phi), z);
}

}  // namespace

Pose PedestalPoseErrorForSeed(double t_m, double r_deg, std::uint64_t seed) {
  SplitMix64 draw(seed * 0x2545f4914f6cdd1dull + 0x5851f42d4c957f2dull);
  const Vector3 t = t_m * UniformDirection(draw);
  const Vector3 axis = UniformDirection(draw);
  Pose X = MakePose(t);
  X.linear() = Eigen::AngleAxisd(r_deg * kDeg, axis).toRotationMatrix();
  return X;
}

void FaultParams::Validate() const {
  for (double v : pedestal_camera_pose_error) CheckFinite(v, "pedestal_camera_pose_error");
  for (double v : pedestal_camera_pose_error_random)
    if (!(v >= 0) || !std::isfinite(v)) Throw("faults.pedestal_camera_pose_error_random = {} must be >= 0", v);
  if (!(depth_noise_scale >= 0) || !std::isfinite(depth_noise_scale))
    Throw("faults.depth_noise_scale = {} must be >= 0", depth_noise_scale);
  if (!(depth_dropout >= 0 && depth_dropout < 1)) Throw("faults.depth_dropout = {} must be in [0, 1)", depth_dropout);
  if (!(std::abs(wrist_intrinsics_error) < 0.5))
    Throw("faults.wrist_intrinsics_error = {} must be in (-0.5, 0.5)", wrist_intrinsics_error);
  if (wrist_image_frozen_after < -1) Throw("faults.wrist_image_frozen_after = {} must be >= -1", wrist_image_frozen_after);
  CheckFinite(actuator_bias_deg, "actuator_bias_deg");
  if (!(actuator_lag_s >= 0) || !std::isfinite(actuator_lag_s))
    Throw("faults.actuator_lag_s = {} must be >= 0", actuator_lag_s);
  if (depth_frames_dropped < 0) Throw("faults.depth_frames_dropped = {} must be >= 0", depth_frames_dropped);
  const WristOccluderFault& o = wrist_occluder;
  CheckFinite(o.start_s, "wrist_occluder.start_s");
  if (!(o.transit_s > 0) || !std::isfinite(o.transit_s))
    Throw("faults.wrist_occluder.transit_s = {} must be > 0", o.transit_s);
  if (!(o.duration_s >= 2 * o.transit_s) || !std::isfinite(o.duration_s))
    Throw("faults.wrist_occluder.duration_s = {} must be >= 2 x transit_s ({})", o.duration_s, 2 * o.transit_s);
  if (!(o.coverage > 0 && o.coverage <= 1)) Throw("faults.wrist_occluder.coverage = {} must be in (0, 1]", o.coverage);
  if (!(o.distance_m > 0.02) || !std::isfinite(o.distance_m))
    Throw("faults.wrist_occluder.distance_m = {} must be > 0.02", o.distance_m);
}

FaultParams FaultParams::FromYaml(const YAML::Node& node, const std::string& context) {
  FaultParams f;
  if (!node || node.IsNull()) return f;
  CheckFields(node,
              {"pedestal_camera_pose_error", "pedestal_camera_pose_error_random", "depth_noise_scale", "depth_dropout", "wrist_intrinsics_error",
               "wrist_image_frozen_after", "actuator_bias_deg", "actuator_lag_s", "stuck_joint", "unreachable_goal",
               "wrist_occluder", "texture_less_target", "depth_frames_dropped"},
              context);
  const auto pose_error = ReadFieldOr<std::vector<double>>(node, "pedestal_camera_pose_error", context, {});
  if (!pose_error.empty() && pose_error.size() != 6)
    Throw("{}: field 'pedestal_camera_pose_error' has {} numbers, expected 6 ([dx, dy, dz] m, [rx, ry, rz] deg)",
          context, pose_error.size());
  for (size_t i = 0; i < pose_error.size(); ++i) f.pedestal_camera_pose_error[i] = pose_error[i];
  const auto drawn = ReadFieldOr<std::vector<double>>(node, "pedestal_camera_pose_error_random", context, {});
  if (!drawn.empty() && drawn.size() != 2)
    Throw("{}: field 'pedestal_camera_pose_error_random' has {} numbers, expected 2 ([t] m, [r] deg)", context,
          drawn.size());
  for (size_t i = 0; i < drawn.size(); ++i) f.pedestal_camera_pose_error_random[i] = drawn[i];
  f.depth_noise_scale = ReadFieldOr(node, "depth_noise_scale", context, f.depth_noise_scale);
  f.depth_dropout = ReadFieldOr(node, "depth_dropout", context, f.depth_dropout);
  f.wrist_intrinsics_error = ReadFieldOr(node, "wrist_intrinsics_error", context, f.wrist_intrinsics_error);
  f.wrist_image_frozen_after = ReadFieldOr(node, "wrist_image_frozen_after", context, f.wrist_image_frozen_after);
  f.actuator_bias_deg = ReadFieldOr(node, "actuator_bias_deg", context, f.actuator_bias_deg);
  f.actuator_lag_s = ReadFieldOr(node, "actuator_lag_s", context, f.actuator_lag_s);
  f.stuck_joint = ReadFieldOr(node, "stuck_joint", context, f.stuck_joint);
  f.unreachable_goal = ReadFieldOr(node, "unreachable_goal", context, f.unreachable_goal);
  f.texture_less_target = ReadFieldOr(node, "texture_less_target", context, f.texture_less_target);
  f.depth_frames_dropped = ReadFieldOr(node, "depth_frames_dropped", context, f.depth_frames_dropped);
  if (const YAML::Node o = node["wrist_occluder"]; o && !o.IsNull()) {
    const std::string c = context + ": wrist_occluder";
    CheckFields(o, {"start_s", "duration_s", "transit_s", "coverage", "distance_m"}, c);
    WristOccluderFault& w = f.wrist_occluder;
    w.start_s = ReadFieldOr(o, "start_s", c, 0.0);
    w.duration_s = ReadFieldOr(o, "duration_s", c, w.duration_s);
    w.transit_s = ReadFieldOr(o, "transit_s", c, w.transit_s);
    w.coverage = ReadFieldOr(o, "coverage", c, w.coverage);
    w.distance_m = ReadFieldOr(o, "distance_m", c, w.distance_m);
  }
  WithErrorContext(context, [&] { f.Validate(); });
  return f;
}

nlohmann::json FaultParams::ToJson() const {
  return {{"pedestal_camera_pose_error", pedestal_camera_pose_error},
          {"pedestal_camera_pose_error_random", pedestal_camera_pose_error_random},
          {"depth_noise_scale", depth_noise_scale},
          {"depth_dropout", depth_dropout},
          {"wrist_intrinsics_error", wrist_intrinsics_error},
          {"wrist_image_frozen_after", wrist_image_frozen_after},
          {"actuator_bias_deg", actuator_bias_deg},
          {"actuator_lag_s", actuator_lag_s},
          {"stuck_joint", stuck_joint},
          {"unreachable_goal", unreachable_goal},
          {"wrist_occluder", {{"start_s", wrist_occluder.start_s},
                              {"duration_s", wrist_occluder.duration_s},
                              {"transit_s", wrist_occluder.transit_s},
                              {"coverage", wrist_occluder.coverage},
                              {"distance_m", wrist_occluder.distance_m}}},
          {"texture_less_target", texture_less_target},
          {"depth_frames_dropped", depth_frames_dropped}};
}

ActuatorFaults FaultParams::actuator() const {
  return ActuatorFaults{actuator_bias_deg * kDeg, actuator_lag_s, stuck_joint};
}

void ApplySceneFaults(const FaultParams& faults, Scene* scene) {
  const auto& e = faults.pedestal_camera_pose_error;
  scene->depth_camera.calibration_error =
      scene->depth_camera.calibration_error * MakePose({e[0], e[1], e[2]}, Vector3(e[3], e[4], e[5]) * kDeg);
  if (const auto& r = faults.pedestal_camera_pose_error_random; r[0] > 0 || r[1] > 0)
    scene->depth_camera.calibration_error =
        scene->depth_camera.calibration_error * PedestalPoseErrorForSeed(r[0], r[1], scene->seed);
  DepthNoise& noise = scene->depth_camera.noise;
  if (faults.depth_noise_scale > 0) {
    noise.enabled = true;
    noise.sigma_base *= faults.depth_noise_scale;
    noise.sigma_quadratic *= faults.depth_noise_scale;
  }
  if (faults.depth_dropout > 0) {
    noise.enabled = true;
    noise.dropout = faults.depth_dropout;
  }
  if (faults.unreachable_goal) scene->goal_X_WC.translation().z() += 2.0;
  if (faults.texture_less_target) {
    bool found = false;
    for (SceneObject& o : scene->objects)
      if (o.name == scene->target) o.flat_colour = found = true;
    if (!found) Throw("faults.texture_less_target: the scene has no target object ('{}')", scene->target);
  }
  if (faults.wrist_occluder.enabled()) {
    scene->occluder.enabled = true;
    scene->occluder.size = OccluderSize(faults.wrist_occluder, scene->wrist_camera.intrinsics);
    scene->occluder.texture_seed = std::uint32_t(scene->seed * 7919u + 104729u);
  }
}

namespace {
// Half the view's width and height [m] at `distance` in front of a camera (the larger side of the
// principal point).
Eigen::Vector2d HalfView(const CameraIntrinsics& k, double distance) {
  const double half_w = std::max(k.cx, k.width - k.cx) / k.fx, half_h = std::max(k.cy, k.height - k.cy) / k.fy;
  return distance * Eigen::Vector2d(half_w, half_h);
}
}  // namespace

Vector3 OccluderSize(const WristOccluderFault& fault, const CameraIntrinsics& intrinsics) {
  const Eigen::Vector2d half = HalfView(intrinsics, fault.distance_m);
  return {2.8 * half.x(), 3.2 * half.y(), 0.005};
}

std::optional<Pose> OccluderPoseAt(const WristOccluderFault& fault, const Pose& X_WG, const CameraIntrinsics& intrinsics,
                                   double t) {
  if (!fault.enabled()) return std::nullopt;
  const double u = t - fault.start_s;
  if (u < 0 || u > fault.duration_s) return std::nullopt;
  const double c = fault.coverage * std::clamp(std::min(u, fault.duration_s - u) / fault.transit_s, 0.0, 1.0);
  const double hv = HalfView(intrinsics, fault.distance_m).x();
  const double leading_edge = hv * (2.6 * c - 1.3);
  const double width = OccluderSize(fault, intrinsics).x();
  Pose X_GO = Pose::Identity();
  X_GO.translation() = Vector3(leading_edge - width / 2, 0, fault.distance_m);
  return X_WG * X_GO;
}

CameraIntrinsics BelievedWristIntrinsics(const FaultParams& faults, const CameraIntrinsics& truth) {
  CameraIntrinsics believed = truth;
  believed.fx *= 1 + faults.wrist_intrinsics_error;
  believed.fy *= 1 + faults.wrist_intrinsics_error;
  return believed;
}

double StepVelocityRatio(const VectorX& dq, const VectorX& velocity, double period) {
  double ratio = 0;
  for (int i = 0; i < dq.size(); ++i)
    if (velocity[i] > 0) ratio = std::max(ratio, std::abs(dq[i]) / (velocity[i] * period));
  return ratio;
}

}  // namespace vsrrt
