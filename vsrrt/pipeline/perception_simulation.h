#pragma once
// Perception on the simulated Baxter, scored against ground truth (where sim and perception meet):
//   render:  the pedestal RGB-D camera (metric depth, the scene's noise model);
//   segment: Segmenter::SegmentDepth with the REPORTED camera pose (true pose * calibration error),
//            the self-filter from the NOMINAL model at the encoder joint positions (what a real robot knows);
//   truth:   a SyntheticScene of the simulator's truth (table slab, objects, the TRUE robot's collision
//            shapes at the same joint positions) labels every depth point by its nearest true surface;
//   score:   ScoreSegmentation (box IoU, coverage, arm points left, table errors) plus the obstacle
//            boxes that reach into the true robot's body.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/pipeline/robot_interface.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// Options of a perception run in simulation; plain data with documented defaults.
struct PerceptionSimulationOptions {
  ScoreOptions score;             ///< IoU threshold, least visible points of a scored object.
  double truth_margin = 0.005;    ///< A depth point is labelled by a true surface within this [m] (GroundTruthForCloud).
  double robot_sample_spacing = 0.01;  ///< Grid spacing [m] of the points sampled inside the true robot's shapes.
  /// @throws vsrrt::Error naming the field and value (non-positive margin or spacing, bad score options).
  void Validate() const;
  /// Every field, for run records.
  nlohmann::json ToJson() const;
};

/// The simulator's ground truth as a scene of primitives: the table's top slab (its pose and size from
/// Simulator::Table(), legs below it), every object (box, or upright cylinder of diameter size.x and
/// height size.z) at its true pose, and the TRUE robot's collision shapes at the encoder joint positions
/// (truth kRobot). The floor is at scene().floor_z.
SyntheticScene SimulationTruthScene(const Simulator& sim);

/// Obstacles of `obstacles` whose box (as published, padded) holds part of the body of `truth`'s robot:
/// a point of a grid of spacing `spacing` [m] inside some kRobot shape lies inside the box. Tables
/// included (a table box on the arm is as bad as an object box).
/// @throws vsrrt::Error when spacing is not > 0.
int CountObstaclesOnRobot(const std::vector<Obstacle>& obstacles, const SyntheticScene& truth, double spacing);

/// Joint positions (the full model's q) with the left arm (scene.robot.arm_chain_base .. arm_chain_tip)
/// at the NOMINAL model's IK solution for the wrist-camera goal scene.goal_X_WC, the other joints at
/// the simulator's current encoder values: the arm reaches over the table into the pedestal camera's
/// view (in the default "neutral" pose both arms are out of it). nullopt when the IK fails.
std::optional<VectorX> ArmOverTablePositions(const Simulator& sim);

/// One perception run in simulation.
struct PerceptionSimulationResult {
  RgbdImage image;                       ///< The pedestal camera's render (rgb only, or empty, from a cloud).
  CameraIntrinsics intrinsics;
  Pose X_WC_reported = Pose::Identity(); ///< Handed to perception (with the calibration error).
  Pose X_WC_true = Pose::Identity();     ///< MuJoCo's optical frame (X_WC_reported when the truth is unknown).
  /// The pose segmentation used: X_WC_reported, or the self-calibration's correction of it.
  Pose X_WC_used = Pose::Identity();
  /// Set when segmentation.self_calibrate_camera asked for it (depth frames only).
  std::optional<CameraCalibrationResult> calibration;
  VectorX q;                             ///< Encoder joint positions used by the self-filter [rad].
  PointCloud cloud;                      ///< The world-frame cloud perception built (reported pose), with rgb.
  PointCloud cloud_true;                 ///< The same pixels back-projected with the true pose (scored).
  SegmentationResult segmentation;
  SyntheticScene truth_scene;
  SegmentationGroundTruth truth;         ///< Per pixel (point of `cloud` and `cloud_true`).
  SegmentationMetrics metrics;
  int obstacles_on_robot = 0;            ///< CountObstaclesOnRobot of the published obstacles.
  /// True robot points that reached the self-filter (in the crop box, not below the table): the
  /// denominator of metrics.arm_points_left (0 when the arms are out of view).
  int arm_points_reached = 0;
  double render_ms = 0;                  ///< Wall-clock time of the render [ms] (reports only).
  PerceptionSimulationOptions options;   ///< How it was scored.
  bool scored = true;                    ///< The frame came with its ground truth (else no metrics).

  /// {calibration's ToJson, error_before_mm / _deg (reported vs true), error_after_mm / _deg (used vs
  /// true; null without ground truth)}, or null when no self-calibration ran.
  nlohmann::json CalibrationJson() const;
  /// metrics.ToJson() plus obstacles_on_robot, arm_points_reached, objects_detected, the render time
  /// (time_ms.render), the camera poses and the scoring options; without ground truth only
  /// objects_detected, the render time and the reported camera pose (the rest null).
  nlohmann::json MetricsJson() const;
};

/// The pedestal camera's view in `sim` now: the render (metric depth, the scene's noise model), the
/// intrinsics, the reported and true poses, the encoder q and the truth scene (SimulationTruthScene).
PedestalFrame CapturePedestalFrame(Simulator& sim);

/// Segments a pedestal frame with what the robot knows (the reported pose, the nominal `model` at the
/// frame's encoder q: the self-filter) and, when the frame has its truth, scores it (see the file
/// comment). A frame's depth image goes through Segmenter::SegmentDepth, its cloud (camera frame)
/// through TransformCloud and Segmenter::Segment: the same points either way.
/// @throws vsrrt::Error on invalid options, or as Segmenter::SegmentDepth and ScoreSegmentation.
PerceptionSimulationResult SegmentPedestalFrame(PedestalFrame frame, Segmenter& segmenter, const RobotModel& model,
                                                const PerceptionSimulationOptions& options = {});

/// Renders `sim`'s pedestal camera, segments the view with `segmenter` (nominal model, encoder q,
/// reported camera pose) and scores it against the simulator's truth (see the file comment).
/// @throws vsrrt::Error on invalid options, or as Segmenter::SegmentDepth and ScoreSegmentation.
PerceptionSimulationResult SegmentInSimulation(Simulator& sim, Segmenter& segmenter,
                                               const PerceptionSimulationOptions& options = {});

}  // namespace vsrrt
