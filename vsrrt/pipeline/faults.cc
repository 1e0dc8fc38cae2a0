#include "vsrrt/pipeline/faults.h"

#include <cmath>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

void CheckFinite(double v, const char* name) {
  if (!std::isfinite(v)) Throw("faults.{} = {} must be finite", name, v);
}

}  // namespace

void FaultParams::Validate() const {
  for (double v : pedestal_camera_pose_error) CheckFinite(v, "pedestal_camera_pose_error");
  if (!(depth_noise_scale >= 0) || !std::isfinite(depth_noise_scale))
    Throw("faults.depth_noise_scale = {} must be >= 0", depth_noise_scale);
  if (!(depth_dropout >= 0 && depth_dropout < 1)) Throw("faults.depth_dropout = {} must be in [0, 1)", depth_dropout);
  if (!(std::abs(wrist_intrinsics_error) < 0.5))
    Throw("faults.wrist_intrinsics_error = {} must be in (-0.5, 0.5)", wrist_intrinsics_error);
  if (wrist_image_frozen_after < -1) Throw("faults.wrist_image_frozen_after = {} must be >= -1", wrist_image_frozen_after);
  CheckFinite(actuator_bias_deg, "actuator_bias_deg");
  if (!(actuator_lag_s >= 0) || !std::isfinite(actuator_lag_s))
    Throw("faults.actuator_lag_s = {} must be >= 0", actuator_lag_s);
}

FaultParams FaultParams::FromYaml(const YAML::Node& node, const std::string& context) {
  FaultParams f;
  if (!node || node.IsNull()) return f;
  CheckFields(node,
              {"pedestal_camera_pose_error", "depth_noise_scale", "depth_dropout", "wrist_intrinsics_error",
               "wrist_image_frozen_after", "actuator_bias_deg", "actuator_lag_s", "stuck_joint", "unreachable_goal"},
              context);
  const auto pose_error = ReadFieldOr<std::vector<double>>(node, "pedestal_camera_pose_error", context, {});
  if (!pose_error.empty() && pose_error.size() != 6)
    Throw("{}: field 'pedestal_camera_pose_error' has {} numbers, expected 6 ([dx, dy, dz] m, [rx, ry, rz] deg)",
          context, pose_error.size());
  for (size_t i = 0; i < pose_error.size(); ++i) f.pedestal_camera_pose_error[i] = pose_error[i];
  f.depth_noise_scale = ReadFieldOr(node, "depth_noise_scale", context, f.depth_noise_scale);
  f.depth_dropout = ReadFieldOr(node, "depth_dropout", context, f.depth_dropout);
  f.wrist_intrinsics_error = ReadFieldOr(node, "wrist_intrinsics_error", context, f.wrist_intrinsics_error);
  f.wrist_image_frozen_after = ReadFieldOr(node, "wrist_image_frozen_after", context, f.wrist_image_frozen_after);
  f.actuator_bias_deg = ReadFieldOr(node, "actuator_bias_deg", context, f.actuator_bias_deg);
  f.actuator_lag_s = ReadFieldOr(node, "actuator_lag_s", context, f.actuator_lag_s);
  f.stuck_joint = ReadFieldOr(node, "stuck_joint", context, f.stuck_joint);
  f.unreachable_goal = ReadFieldOr(node, "unreachable_goal", context, f.unreachable_goal);
  WithErrorContext(context, [&] { f.Validate(); });
  return f;
}

nlohmann::json FaultParams::ToJson() const {
  return {{"pedestal_camera_pose_error", pedestal_camera_pose_error},
          {"depth_noise_scale", depth_noise_scale},
          {"depth_dropout", depth_dropout},
          {"wrist_intrinsics_error", wrist_intrinsics_error},
          {"wrist_image_frozen_after", wrist_image_frozen_after},
          {"actuator_bias_deg", actuator_bias_deg},
          {"actuator_lag_s", actuator_lag_s},
          {"stuck_joint", stuck_joint},
          {"unreachable_goal", unreachable_goal}};
}

ActuatorFaults FaultParams::actuator() const {
  return ActuatorFaults{actuator_bias_deg * kDeg, actuator_lag_s, stuck_joint};
}

void ApplySceneFaults(const FaultParams& faults, Scene* scene) {
  const auto& e = faults.pedestal_camera_pose_error;
  scene->depth_camera.calibration_error =
      scene->depth_camera.calibration_error * MakePose({e[0], e[1], e[2]}, Vector3(e[3], e[4], e[5]) * kDeg);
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
