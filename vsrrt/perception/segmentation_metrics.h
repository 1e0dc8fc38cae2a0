#pragma once
// Scoring a segmentation against ground truth (plain data, so the simulator, labelled PCDs and
// hand-made tests all use it): box IoU matching, coverage of true object points by the obstacle
// boxes, per-object recall, table precision/recall and plane errors, arm points left by the self-filter.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/perception/oriented_box.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmenter.h"

namespace vsrrt {

/// One true object.
struct GroundTruthObject {
  std::string name;
  std::optional<OrientedBox> box;  ///< Its true box (unknown for labelled recordings).
  /// A cylinder's box (diameter x diameter x height) has no yaw of its own: its IoU is taken with the
  /// box turned to the predicted box's yaw about the box z axis.
  bool yaw_free = false;
};

/// Ground truth of one view.
struct SegmentationGroundTruth {
  static constexpr int kOther = -1;  ///< Anything else (floor, walls, unlabelled).
  static constexpr int kTable = -2;
  static constexpr int kRobot = -3;
  std::vector<GroundTruthObject> objects;
  /// Per point of the segmented cloud: index into `objects`, or kOther / kTable / kRobot. Empty = unknown.
  std::vector<int> point_truth;
  std::optional<Vector3> table_normal;     ///< True unit normal of the table top.
  std::optional<Vector3> table_top_point;  ///< A point on the true table top (e.g. its centre) [m].
};

/// Ground truth from mOSD labels: 0 = NaN (kOther), 1-9 = table, 20.. = object parts, each label its
/// own object (disjoint parts of one object carry different labels, see the dataset's README), named
/// "label_<n>", in increasing label order. Other labels (10-19) count as kOther.
SegmentationGroundTruth GroundTruthFromMosdLabels(const std::vector<std::uint32_t>& labels);

/// How one true object fared.
struct ObjectScore {
  std::string name;
  int num_points = 0;       ///< Its finite points (0 when point truth is unknown).
  bool visible = true;      ///< Enough points to be scored (always true without point truth).
  double best_iou = 0;      ///< IoU of its matched predicted box (the fitted, unpadded oriented box); -1 unknown.
  int matched_id = -1;      ///< Obstacle id of the one-to-one match (IoU >= threshold), or -1.
  double recall = 0;        ///< Fraction of its points in its best cluster (the cluster holding most of them).
  double covered = 0;       ///< Fraction of its points inside some obstacle box (published, padded).
};

/// All scores of one view; fields that need unknown ground truth are NaN (JSON null).
struct SegmentationMetrics {
  int objects_total = 0;                ///< Visible true objects (see ScoreOptions::min_visible_points).
  int objects_hidden = 0;               ///< True objects with too few visible points (not scored for IoU).
  int objects_matched = 0;              ///< One-to-one matches with IoU >= threshold (greedy by IoU).
  double mean_iou = 0;                  ///< Mean over visible true objects of the matched IoU (0 when unmatched).
  double object_points_covered = 0;     ///< True object points inside some obstacle box (table included).
  double object_points_in_object_boxes = 0;  ///< The same, counting object boxes only.
  double arm_points_left = 0;           ///< True robot points that reached the self-filter and survived it.
  double arm_points_in_objects = 0;     ///< True robot points that ended up in an object cluster.
  int robot_clusters = 0;               ///< Object clusters whose points are mostly true robot points.
  double table_precision = 0, table_recall = 0;
  double table_normal_error_deg = 0, table_height_error_mm = 0;
  std::vector<ObjectScore> per_object;
  StepTimes times;
  nlohmann::json ToJson() const;
};

/// Options of ScoreSegmentation.
struct ScoreOptions {
  double iou_threshold = 0.5;   ///< A true object is matched by a box with at least this IoU.
  /// With point truth: objects with fewer finite points than this are hidden (occluded or out of
  /// view) and are not counted in objects_total / objects_matched / mean_iou.
  int min_visible_points = 50;
};

/// Scores `result` (from segmenting `cloud`) against `truth`.
/// @throws vsrrt::Error when truth.point_truth is given with a size other than cloud.size() or
/// result's per-point arrays do not match the cloud.
SegmentationMetrics ScoreSegmentation(const PointCloud& cloud, const SegmentationResult& result,
                                      const SegmentationGroundTruth& truth, const ScoreOptions& options = {});

/// Fraction of points[indices] inside at least one of `boxes` (grown by margin [m]); 1 when empty.
double FractionInsideBoxes(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                           const std::vector<OrientedBox>& boxes, double margin = 0);

/// IoU of a true object's box with a predicted box (yaw-free objects turned to the prediction's yaw).
double ObjectIoU(const GroundTruthObject& truth, const OrientedBox& predicted);

}  // namespace vsrrt
