#pragma once
// Every parameter of the segmentation pipeline, in one plain struct per step, with documented defaults,
// loadable from YAML and printed into run records (ToJson).
//
// Two presets: the defaults are for clouds in the world frame W of docs/frames.md (the robot's base,
// z up, table top near z = -0.19 m, as the default scene has it; a robot config overrides them); CameraFramePreset() is for clouds in a camera's optical frame
// (e.g. recorded PCD files): no crop box, and the plane is not constrained to a direction (the
// dominant plane's normal is oriented towards the sensor instead). A YAML file may start from either
// with `preset: world` or `preset: camera`.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/camera_self_calibration.h"

namespace vsrrt {

/// Step 1: keep points inside a box of the input frame.
struct CropParams {
  bool enabled = true;               ///< false: keep every finite point.
  Vector3 min{0.25, -1.0, -0.45};    ///< Lower corner [m] (default: in front of the robot, above the floor).
  Vector3 max{1.60, 1.0, 0.50};      ///< Upper corner [m] (below the robot's head).
};

/// How the dominant plane is found.
enum class PlaneMethod {
  kFast,  ///< Our RANSAC: hypotheses scored on a random subsample, then least-squares refinement on all points.
  kPcl,   ///< PCL's SACSegmentation (RANSAC, SACMODEL_PERPENDICULAR_PLANE / SACMODEL_PLANE) on all points.
};

/// Step 2: RANSAC for the table plane.
struct PlaneParams {
  PlaneMethod method = PlaneMethod::kFast;
  double distance_threshold = 0.01;   ///< Inlier band half-width [m].
  bool constrain_normal = true;       ///< Require the normal within max_normal_angle_deg of expected_normal.
  Vector3 expected_normal{0, 0, 1};   ///< "Up" in the input frame (gravity estimate); also orients the normal.
  double max_normal_angle_deg = 10;   ///< [deg]
  int max_iterations = 500;           ///< RANSAC hypotheses at most (fewer when the adaptive bound is met).
  double probability = 0.999;         ///< Desired probability of drawing one all-inlier sample.
  int sample_size = 4000;             ///< kFast: points the hypotheses are scored on.
  int refine_iterations = 3;          ///< kFast: least-squares refits on all inliers after RANSAC.
  int min_inliers = 500;              ///< Fewer inliers than this: no plane (status kNoPlane).
  double below_margin = 0.01;         ///< Points further than this below the plane [m] are dropped (table edge, legs).
  std::uint64_t seed = 0;             ///< RNG seed (results are deterministic for a seed).
};

/// Table obstacle built from the plane inliers.
struct TableParams {
  double thickness = 0.04;  ///< Box height below the top surface [m].
  double padding = 0.0;     ///< Added to each side of the inliers' rectangle [m].
};

/// One arm for the self-filter: the chain of links from `base_link` to `tip_link` in the nominal model.
struct ArmChainSpec {
  std::string base_link;
  std::string tip_link;
};

/// Step 3: drop points near the robot's arms (capsules around the segments joining consecutive joint
/// origins of each arm, from the nominal model at the current joint positions; the paper's method).
struct SelfFilterParams {
  bool enabled = true;
  std::vector<ArmChainSpec> arms;  ///< The robot's arms (its robot config names them); none: nothing is removed.
  /// true: each capsule's radius covers the collision shapes of the link it runs through (from the
  /// model); false (or a link without shapes): `radius` (or link_radius[link]).
  bool radius_from_model = true;
  double radius = 0.07;                        ///< [m] fallback radius.
  std::map<std::string, double> link_radius;   ///< Per-link radius [m], overriding the two above.
  /// Added to every radius [m]: covers the nominal model's error (in simulation the true hand's
  /// surface is up to 5.6 cm from the nominal one at a finger tip, seeds 0-49) with the capsules' slack.
  double padding = 0.05;
  double tip_extension = 0.0;                  ///< Extends the last segment beyond the tip link origin [m].
  /// true (with radius_from_model): the hand below the tip link (gripper base, each finger) gets one
  /// capsule per link, fitted along its shapes' principal axis, instead of one capsule over the whole
  /// subtree, whose radius (the open fingers' span) would reach far past the finger tips.
  bool hand_link_capsules = true;
};

/// How clusters are found.
enum class ClusterMethod {
  kAuto,       ///< kOrganized for organized clouds, kKdTree otherwise.
  kOrganized,  ///< Image-space neighbours (per-row and per-column scans) with the 3D tolerance.
  kKdTree,     ///< PCL's EuclideanClusterExtraction with a k-d tree.
};

/// Step 4: Euclidean clustering of the remaining points.
struct ClusterParams {
  ClusterMethod method = ClusterMethod::kAuto;
  double tolerance = 0.02;  ///< Points closer than this [m] are in the same cluster.
  int min_size = 50;        ///< Smaller clusters are dropped (noise) [points].
  int max_size = 1000000;   ///< Larger clusters are dropped (PCL's semantics) [points].
  int max_pixel_gap = 12;   ///< kOrganized: how far [px] a scan looks past masked or far pixels for a neighbour.
};

/// Which box of a cluster becomes its obstacle.
enum class ObstacleBoxType {
  kOriented,     ///< Yawed about the table normal (minimum-area rectangle of the footprint).
  kAxisAligned,  ///< Aligned with the input frame's axes.
};

/// Step 5: boxes around clusters.
struct BoxParams {
  double padding = 0.01;           ///< Added to every side of the published obstacle [m] (the fitted box has none).
  bool extend_to_table = true;     ///< Boxes reach down to the table top so nothing hides under an object.
  ObstacleBoxType obstacle = ObstacleBoxType::kOriented;
  double hull_bin = 0.002;         ///< Footprint hull bucketing [m] (the yaw's hull is within this of the true hull).
  /// Fraction of a cluster's points allowed outside each side (and the top) of its fitted box, so
  /// depth noise does not inflate it; the published (padded) box still contains every point.
  double trim_fraction = 0.002;
};

/// What the objects above the table become for planning (YAML `obstacles: boxes | hulls | octomap`).
enum class ObstacleModel {
  kBoxes,    ///< One padded box per cluster (the paper's; `box`).
  kHulls,    ///< The convex hull of each cluster's points and of their feet on the table plane (the unseen
             ///< back of a partial view is filled down to the table), padded by box.padding (rounded).
  kOctomap,  ///< One OctoMap occupancy map, as MoveIt's occupancy map updater keeps: every point above the
             ///< table band that is not the robot, inserted with rays cast from the sensor; its occupied
             ///< voxels' outer surface, padded by box.padding. Unseen space is free, as in MoveIt.
};

/// The occupancy map of ObstacleModel::kOctomap.
struct OctomapParams {
  double resolution = 0.02;  ///< Leaf voxel edge [m].
  double max_range = -1;     ///< Rays longer than this [m] are cut (-1: no limit).
};

/// Which pipeline turns the cloud into obstacles (the Segmenter dispatches on it). Both crop, self-filter
/// and fit boxes the same way and produce the same Obstacle boxes; they differ in the plane and clusters.
enum class SegmentationMethod {
  kFast,   ///< This project's: `plane.method` and `cluster.method` as set (defaults: our RANSAC, image-space scans).
  kPaper,  ///< The paper's (Sec. III-A): PCL's SACSegmentation RANSAC plane and EuclideanClusterExtraction
           ///< with a k-d tree, on every point (`plane.method` and `cluster.method` are not used).
};

/// All parameters of the pipeline.
struct SegmentationParams {
  std::string preset = "world";  ///< "world" (these defaults) or "camera" (CameraFramePreset()).
  SegmentationMethod method = SegmentationMethod::kFast;  ///< YAML `method: fast | paper`.
  CropParams crop;
  PlaneParams plane;
  TableParams table;
  SelfFilterParams self_filter;
  ClusterParams cluster;
  BoxParams box;
  ObstacleModel obstacles = ObstacleModel::kBoxes;  ///< YAML `obstacles`; the table is a box in every model.
  OctomapParams octomap;
  /// Correct the camera's pose before segmenting by registering the robot's own model points to the cloud
  /// (CalibrateCameraFromRobot; YAML `self_calibrate_camera`, its parameters `camera_calibration`).
  bool self_calibrate_camera = false;
  CameraSelfCalibrationParams camera_calibration;

  /// Defaults for clouds in a camera's optical frame: crop off, plane direction unconstrained.
  static SegmentationParams CameraFramePreset();

  /// Reads parameters from YAML: `preset` picks the base, then every present field overrides it.
  /// @throws vsrrt::Error naming `context`, the field and the value on unknown fields or bad values.
  static SegmentationParams FromYaml(const YAML::Node& node, const std::string& context);

  /// Checks ranges (positive thresholds, min <= max, unit-able normal...).
  /// @throws vsrrt::Error naming the field and its value.
  void Validate() const;

  /// Every field, for run records; with method kPaper, plane.method and cluster.method are written as
  /// the ones that run (pcl, kdtree), so the record reads back as the same pipeline.
  nlohmann::json ToJson() const;
};

/// Loads a YAML parameter file (see SegmentationParams::FromYaml).
/// @throws vsrrt::Error naming the file, field and value.
SegmentationParams LoadSegmentationParams(const std::string& path);

/// The method named `name` ("fast" or "paper"). @throws vsrrt::Error naming the value and the valid names.
SegmentationMethod ParseSegmentationMethod(const std::string& name);

/// "fast" or "paper".
std::string to_string(SegmentationMethod method);
/// "fast" or "pcl".
std::string to_string(PlaneMethod method);
/// "auto", "organized" or "kdtree".
std::string to_string(ClusterMethod method);
/// The model named `name` ("boxes", "hulls" or "octomap"). @throws vsrrt::Error naming the value and the valid names.
ObstacleModel ParseObstacleModel(const std::string& name);
/// "boxes", "hulls" or "octomap".
std::string to_string(ObstacleModel model);
/// "oriented" or "axis_aligned".
std::string to_string(ObstacleBoxType type);

}  // namespace vsrrt
