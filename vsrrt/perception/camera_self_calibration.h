#pragma once
// The pedestal camera's pose from the robot's own points (issue 15 (b)): the nominal model's collision
// surfaces at the encoder joint positions, sampled with their normals, are registered to the depth
// cloud by PCL's point-to-plane ICP; the rigid correction T (world frame) moves the cloud built with the
// believed pose onto the model, so the camera really is at X_WC = T * X_WC_believed. The robot's base
// links sit where the model says; its arms only roughly (the kinematic error), so the links to use are
// the robot config's choice. Links fixed to the base seen from the side only (a torso, a column) leave the
// height free: `floor` adds the plane the robot stands on. No PCL type leaves the .cc.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// Parameters of the registration; plain data with documented defaults.
struct CameraSelfCalibrationParams {
  /// Links whose collision surfaces are registered (their names come from the robot config); empty:
  /// every link with collision shapes.
  std::vector<std::string> links;
  double model_spacing = 0.01;   ///< Spacing of the points sampled on the model's surfaces [m]; @pre > 0.
  int cloud_stride = 3;          ///< One depth pixel in stride x stride is used; @pre >= 1.
  /// ICP's maximum correspondence distance [m], stage by stage (coarse to fine): 3 cm and 3 deg at 1.5 m
  /// move points up to ~11 cm, so the first stage reaches past that. @pre positive, at least one.
  std::vector<double> correspondence_distances{0.15, 0.08, 0.04, 0.02, 0.01, 0.005};
  int iterations_per_stage = 20;  ///< ICP iterations at most per stage; @pre >= 1.
  /// Fewer cloud points near the model (near the links, with the floor) at the last stage: refused; @pre >= 6.
  int min_correspondences = 300;
  /// The result is refused (the believed pose kept) when it moves the camera farther than this [m] or turns
  /// it by more [deg]: a registration that ran away, not a calibration. @pre > 0.
  double max_translation_m = 0.10;
  double max_rotation_deg = 10;
  /// Also register the floor the robot stands on: the horizontal plane (world z up) through the lowest
  /// point of the chosen links (Baxter's pedestal foot). Fixed links seen only from the side (a torso,
  /// a column) have no face that fixes the height; the floor does. Use with a mask that keeps the floor.
  bool floor = false;
  double floor_spacing = 0.02;   ///< Spacing of the floor's target points [m]; @pre > 0.
  /// Pairs farther than this x the median pair distance are dropped at each ICP iteration (PCL's
  /// CorrespondenceRejectorMedianDistance); 0: none. @pre >= 0.
  double median_factor = 3.0;
  /// Refused before ICP when the pairs fix some direction of the pose this much worse than the best one
  /// (PointToPlaneConditioning: smallest over largest eigenvalue of the point-to-plane normal matrix);
  /// @pre in [0, 1).
  double min_conditioning = 1e-6;

  /// @throws vsrrt::Error naming the field and value.
  void Validate() const;
  /// Reads the fields by name. @throws vsrrt::Error naming `context` and the field.
  static CameraSelfCalibrationParams FromYaml(const YAML::Node& node, const std::string& context);
  nlohmann::json ToJson() const;
};

/// How a self-calibration ended.
enum class CameraCalibrationStatus {
  kOk,               ///< The correction was found and applied.
  kNoModelPoints,    ///< The chosen links have no collision surface facing the camera.
  kTooFewPoints,     ///< Too few cloud points near the model (the robot is not in view).
  kRejected,         ///< The points do not fix the pose, or ICP's correction exceeds the limits (believed pose kept).
};

/// "ok", "no_model_points", "too_few_points" or "rejected".
std::string to_string(CameraCalibrationStatus status);

/// What the registration found.
struct CameraCalibrationResult {
  CameraCalibrationStatus status = CameraCalibrationStatus::kOk;
  std::string message;                    ///< Why, when not kOk.
  bool ok() const { return status == CameraCalibrationStatus::kOk; }
  Pose X_WC_believed = Pose::Identity();  ///< The pose given.
  Pose X_WC = Pose::Identity();           ///< The corrected pose (X_WC_believed when not kOk).
  Pose correction = Pose::Identity();     ///< T, world frame: X_WC = T * X_WC_believed.
  int model_points = 0;                   ///< Model surface points facing the camera.
  int floor_points = 0;                   ///< Of the target, points on the floor (params.floor).
  double floor_z = NAN;                   ///< The floor's height [m] when params.floor, else NaN.
  int cloud_points = 0;                   ///< Cloud points given to ICP (near the model).
  int correspondences = 0;                ///< Cloud points within the last stage's distance after the fit.
  /// Of them, those whose nearest target point is on the links (not the floor): at least
  /// params.min_correspondences, or the result is refused (the floor alone leaves x, y and yaw free).
  int link_correspondences = 0;
  /// How well the first stage's pairs fix the pose (smallest / largest eigenvalue, 0 when not computed).
  double conditioning = 0;
  double rms_m = 0;                       ///< Their RMS distance to the model points [m].
  double time_ms = 0;                     ///< Wall-clock time [ms] (reports only).
  /// {status, message, correction: {translation_mm, rotation_deg (axis-angle vector)}, X_WC, counts, rms}.
  nlohmann::json ToJson() const;
};

/// Points on the collision surfaces of `links` (empty: all) of `model` at joint positions q, in the
/// model's root frame (world), each with its outward unit normal, about `spacing` [m] apart.
/// @throws vsrrt::Error naming a link the model does not have, or when q has the wrong size.
void SampleRobotSurface(const RobotModel& model, const VectorX& q, const std::vector<std::string>& links,
                        double spacing, std::vector<Vector3>* points, std::vector<Vector3>* normals);

/// Registers the depth image's points (camera believed at X_WC_believed) to the model's surface at q.
/// `usable` (per pixel, row-major; null: every pixel) says which pixels may be registered: leave out the
/// table and the floor (RegistrationMask), planes along which point-to-plane ICP would slide.
/// @throws vsrrt::Error on invalid params, a depth image whose size differs from the intrinsics, or as
/// SampleRobotSurface.
CameraCalibrationResult CalibrateCameraFromRobot(const ImageF& depth_m, const CameraIntrinsics& intrinsics,
                                                 const Pose& X_WC_believed, const RobotModel& model, const VectorX& q,
                                                 const CameraSelfCalibrationParams& params = {},
                                                 const std::vector<std::uint8_t>* usable = nullptr);

}  // namespace vsrrt
