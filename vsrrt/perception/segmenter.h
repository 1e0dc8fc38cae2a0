#pragma once
// The perception stage (paper section III-A): a depth image or a cloud -> crop -> RANSAC table plane
// -> table box -> self-filter (arm capsules) -> Euclidean clusters -> boxes ==> obstacles.
//
//   Segmenter segmenter(LoadSegmentationParams("perception.yaml"));
//   SegmentationResult r = segmenter.SegmentDepth(depth_m, intrinsics, X_WC, &robot_model, &q);
//   if (r.ok()) planning_scene.ReplaceObstacles(r.obstacles);

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/box_fitting.h"
#include "vsrrt/perception/obstacle.h"
#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/oriented_box.h"
#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/perception/self_filter.h"

namespace vsrrt {

class RobotModel;

/// How a segmentation ended.
enum class SegmentationStatus {
  kOk,                      ///< A table plane was found (zero objects is still kOk).
  kEmptyCloud,              ///< The input has no points, or none with finite coordinates.
  kAllCropped,              ///< Every finite point lies outside the crop box.
  kNoPlane,                 ///< No plane with enough inliers (within the normal constraint).
  kInvalidPose,             ///< The camera pose is not finite or not a rotation.
  kInvalidJointPositions,   ///< A joint position for the self-filter is not finite.
};

std::string to_string(SegmentationStatus status);

/// What each point became (per input point, in input order).
enum class PointLabel : std::uint8_t {
  kInvalid,     ///< Non-finite coordinates.
  kCropped,     ///< Outside the crop box.
  kTable,       ///< Plane inlier.
  kBelowTable,  ///< Below the plane by more than below_margin (table edge, legs, floor).
  kRobot,       ///< Removed by the self-filter.
  kObject,      ///< In a kept cluster (see SegmentationResult::cluster).
  kNoise,       ///< In a cluster dropped for its size.
};

/// Wall-clock time of each step [ms] (measured, for reports; never asserted). SegmentDepth crops in the
/// back-projection's pass: its crop time is in to_cloud_ms (crop_ms 0).
struct StepTimes {
  double to_cloud_ms = 0, crop_ms = 0, plane_ms = 0, table_ms = 0, self_filter_ms = 0, cluster_ms = 0,
         boxes_ms = 0, total_ms = 0;
  nlohmann::json ToJson() const;
};

/// Everything a segmentation found, in the input cloud's frame (the world for depth images).
struct SegmentationResult {
  SegmentationStatus status = SegmentationStatus::kOk;
  std::string message;                  ///< Why, when status != kOk.
  bool ok() const { return status == SegmentationStatus::kOk; }

  Plane table_plane;                    ///< Oriented up.
  OrientedBox table_box;                ///< The table obstacle.
  int table_inliers = 0;                ///< Points labelled kTable.
  std::vector<ObjectCluster> objects;   ///< By decreasing size; objects[k].id == k + 1.
  std::vector<Obstacle> obstacles;      ///< Replace-all: the table (id 0), then one box per object.
  std::vector<Capsule> robot_capsules;  ///< The self-filter's capsules (radius without padding).

  std::vector<PointLabel> labels;       ///< Per input point.
  std::vector<int> cluster;             ///< Per input point: index into objects, or -1.
  int num_points = 0, num_finite = 0, num_in_crop = 0, num_robot = 0, num_noise = 0;
  StepTimes times;

  /// Summary (status, plane, boxes, counts, times) without the per-point arrays.
  nlohmann::json ToJson() const;
};

/// The pixels of a segmentation's cloud (`cloud`, the one it segmented) the camera self-calibration may
/// register (1) or not (0): not the table, nothing below its plane's inlier band (floor, legs, the
/// table's edge), no invalid point. Without a plane (status != kOk): every finite point. With
/// `keep_below_plane` only the table's points and its plane's band are left out: what lies below (the
/// floor, the robot's pedestal) is kept, for a registration that has the floor in its target.
std::vector<std::uint8_t> RegistrationMask(const PointCloud& cloud, const SegmentationResult& r,
                                           double plane_band_m, bool keep_below_plane = false);

/// The segmentation pipeline. Keeps scratch buffers between calls (not thread-safe; one per thread).
class Segmenter {
 public:
  /// @throws vsrrt::Error when params fail SegmentationParams::Validate().
  explicit Segmenter(SegmentationParams params = {});

  const SegmentationParams& params() const { return params_; }

  /// Segments a cloud, read in place (any frame; params are in that frame). `robot_capsules` (same frame, radius
  /// without padding) drive the self-filter; empty or params.self_filter.enabled == false skips it.
  SegmentationResult Segment(const PointCloudView& cloud, const std::vector<Capsule>& robot_capsules = {});

  /// As above with the self-filter's capsules from the nominal `model` at joint positions `q` (the
  /// cloud must be in the model's root frame = world).
  /// @throws vsrrt::Error when q.size() differs from the model's movable joints or an arm link is unknown.
  SegmentationResult Segment(const PointCloudView& cloud_W, const RobotModel& model, const VectorX& q);

  /// Back-projects a metric depth image [m] (NaN = none) from a camera at X_WC in the world and
  /// segments it; with `model` and `q` (both or neither) the self-filter runs. A non-finite or
  /// non-rotation X_WC gives kInvalidPose. The cloud is kept: cloud().
  /// @throws vsrrt::Error when the depth image's size differs from the intrinsics, or as Segment.
  SegmentationResult SegmentDepth(const ImageF& depth_m, const CameraIntrinsics& intrinsics, const Pose& X_WC,
                                  const RobotModel* model = nullptr, const VectorX* q = nullptr);

  /// The world-frame cloud built by the last SegmentDepth call.
  const PointCloud& cloud() const { return cloud_; }
  /// Index of the first point with an infinite coordinate among the points the last Segment() call
  /// looked at (segmentation treats it as no point, like NaN), or -1 when none; for callers whose
  /// contract makes infinity an error (the Python module) without a second pass over the cloud.
  std::ptrdiff_t first_infinite_point() const { return first_infinite_; }

 private:
  using Clock = std::chrono::steady_clock;
  // A result of n points, every one kInvalid, no cluster.
  static SegmentationResult EmptyResult(std::size_t n);
  // The self-filter's capsules of `model` at q (none when it is disabled); false with `r` reset to
  // kInvalidJointPositions when q is not finite. @throws vsrrt::Error when q has the wrong size.
  bool ArmCapsulesAt(const RobotModel& model, const VectorX& q, std::vector<Capsule>* capsules,
                     SegmentationResult& r) const;
  // The steps of Segment(), in order; each fills its part of `r` (labels, counts, its time).
  // Finite points in the crop box -> candidates_, the rest kCropped (counts in r).
  void SelectCandidates(const PointCloudView& cloud, SegmentationResult& r);
  // SegmentDepth's first step: the depth image -> cloud_ (world frame) and, in the same pass,
  // SelectCandidates' candidates_, labels and counts.
  void BackProjectAndCrop(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC, SegmentationResult& r);
  // The steps after the crop, from `t_start` (total_ms).
  SegmentationResult SegmentCandidates(const PointCloudView& cloud, const std::vector<Capsule>& robot_capsules,
                                       Clock::time_point t_start, SegmentationResult& r);
  // False (status set) when the cloud is empty, all NaN or all cropped.
  bool CheckCandidates(std::size_t n, SegmentationResult& r) const;
  // The table plane among candidates_; when none is found, status kNoPlane with the reason.
  PlaneFit FitTablePlane(const PointCloudView& cloud, SegmentationResult& r) const;
  // candidates_ -> table_ (inlier band), kBelowTable, or rest_ (everything above).
  void SplitAtPlane(PointSpan pts, const Plane& plane, SegmentationResult& r);
  // Drops points inside the padded capsules from table_ and rest_.
  void RemoveRobotPoints(PointSpan pts, const std::vector<Capsule>& robot_capsules,
                         SegmentationResult& r);
  // Euclidean clusters of rest_ (image-space scans or PCL's k-d tree); the rest is kNoise.
  Clusters ClusterRest(const PointCloudView& cloud, SegmentationResult& r);
  // The table obstacle (when table_ is not empty), then one box (or hull) per cluster, or the occupancy
  // map of the clusters' points seen from `sensor_origin`.
  void AddObstacles(PointSpan pts, const Vector3& sensor_origin, const Plane& plane,
                    const Clusters& clusters, SegmentationResult& r) const;

  SegmentationParams params_;
  PointCloud cloud_;
  CameraIntrinsics rays_intrinsics_;
  std::vector<Eigen::Vector2f> rays_;
  std::vector<int> candidates_, table_, rest_;
  std::ptrdiff_t first_infinite_ = -1;
  std::vector<std::uint8_t> mask_;
  OrganizedClusterer clusterer_;
};

}  // namespace vsrrt
