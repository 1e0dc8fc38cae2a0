#include "vsrrt/perception/segmentation_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

OrientedBox ToBox(const Obstacle& o) {
  OrientedBox b;
  b.X_FB = o.X_FB;
  b.size = o.size;
  return b;
}

}  // namespace

SegmentationGroundTruth GroundTruthFromMosdLabels(const std::vector<std::uint32_t>& labels) {
  SegmentationGroundTruth truth;
  std::map<std::uint32_t, int> objects;
  for (std::uint32_t l : labels)
    if (l >= 20) objects[l] = 0;
  for (auto& [label, index] : objects) {
    index = int(truth.objects.size());
    truth.objects.push_back({fmt::format("label_{}", label), std::nullopt, false});
  }
  truth.point_truth.resize(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::uint32_t l = labels[i];
    truth.point_truth[i] = l >= 1 && l <= 9 ? SegmentationGroundTruth::kTable
                           : l >= 20        ? objects[l]
                                            : SegmentationGroundTruth::kOther;
  }
  return truth;
}

double FractionInsideBoxes(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                           const std::vector<OrientedBox>& boxes, double margin) {
  if (indices.empty()) return 1.0;
  std::vector<Pose> inv;
  for (const auto& b : boxes) inv.push_back(b.X_FB.inverse());
  int inside = 0;
  for (int i : indices) {
    const Vector3 p = points[i].cast<double>();
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const Vector3 q = inv[k] * p;
      if ((q.array().abs() <= boxes[k].size.array() / 2 + margin).all()) {
        ++inside;
        break;
      }
    }
  }
  return double(inside) / double(indices.size());
}

double ObjectIoU(const GroundTruthObject& truth, const OrientedBox& predicted) {
  if (!truth.box) return kNaN;
  OrientedBox t = *truth.box;
  if (truth.yaw_free) {
    // Keep the true z axis; take the predicted x axis projected onto the true box's xy plane.
    const Vector3 z = t.X_FB.linear().col(2);
    Vector3 x = predicted.X_FB.linear().col(0);
    x -= x.dot(z) * z;
    if (x.norm() < 1e-9) x = predicted.X_FB.linear().col(1) - predicted.X_FB.linear().col(1).dot(z) * z;
    x.normalize();
    t.X_FB.linear() << x, z.cross(x), z;
  }
  return BoxIoU(t, predicted);
}

SegmentationMetrics ScoreSegmentation(const PointCloud& cloud, const SegmentationResult& result,
                                      const SegmentationGroundTruth& truth, const ScoreOptions& options) {
  using GT = SegmentationGroundTruth;
  SegmentationMetrics m;
  m.times = result.times;
  const std::size_t n = cloud.size();
  const bool have_points = !truth.point_truth.empty();
  if (have_points && truth.point_truth.size() != n)
    Throw("ScoreSegmentation: ground truth has {} point labels, the cloud has {} points", truth.point_truth.size(), n);
  if (result.labels.size() != n || result.cluster.size() != n)
    Throw("ScoreSegmentation: the result has {} point labels, the cloud has {} points", result.labels.size(), n);
  const int num_objects = int(truth.objects.size());
  m.per_object.resize(num_objects);
  for (int k = 0; k < num_objects; ++k) m.per_object[k].name = truth.objects[k].name;

  // True points of each kind.
  std::vector<std::vector<int>> object_points(num_objects);
  std::vector<int> robot_points;
  int table_true = 0, table_pred = 0, table_both = 0;
  if (have_points) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!IsFinitePoint(cloud.points[i])) continue;
      const int t = truth.point_truth[i];
      const bool pred_table = result.labels[i] == PointLabel::kTable;
      table_pred += pred_table;
      if (t == GT::kTable) {
        ++table_true;
        table_both += pred_table;
      } else if (t == GT::kRobot) {
        robot_points.push_back(int(i));
      } else if (t >= 0) {
        if (t >= num_objects) Throw("ScoreSegmentation: point {} names object {} of {}", i, t, num_objects);
        object_points[t].push_back(int(i));
      }
    }
    for (int k = 0; k < num_objects; ++k) {
      m.per_object[k].num_points = int(object_points[k].size());
      m.per_object[k].visible = int(object_points[k].size()) >= options.min_visible_points;
    }
  }
  for (const auto& s : m.per_object) {
    m.objects_total += s.visible;
    m.objects_hidden += !s.visible;
  }

  // Box IoU of the visible objects: greedy one-to-one matching by decreasing IoU.
  bool have_boxes = num_objects > 0;
  for (const auto& o : truth.objects) have_boxes = have_boxes && o.box.has_value();
  if (have_boxes) {
    struct Pair { double iou; int truth, pred; };
    std::vector<Pair> pairs;
    for (int k = 0; k < num_objects; ++k) {
      if (!m.per_object[k].visible) continue;
      for (int j = 0; j < int(result.objects.size()); ++j) {
        const double iou = ObjectIoU(truth.objects[k], result.objects[j].oriented);
        if (iou > 0) pairs.push_back({iou, k, j});
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
      return a.iou != b.iou ? a.iou > b.iou : (a.truth != b.truth ? a.truth < b.truth : a.pred < b.pred);
    });
    std::vector<bool> truth_used(num_objects, false), pred_used(result.objects.size(), false);
    double sum = 0;
    for (const Pair& p : pairs) {
      if (truth_used[p.truth] || pred_used[p.pred]) continue;
      truth_used[p.truth] = pred_used[p.pred] = true;
      m.per_object[p.truth].best_iou = p.iou;
      if (p.iou >= options.iou_threshold) {
        m.per_object[p.truth].matched_id = result.objects[p.pred].id;
        ++m.objects_matched;
      }
      sum += p.iou;
    }
    m.mean_iou = m.objects_total > 0 ? sum / m.objects_total : kNaN;
  } else {
    m.mean_iou = kNaN;
    for (auto& s : m.per_object) s.best_iou = -1;
  }

  // Per-point scores.
  std::vector<OrientedBox> all_boxes, object_boxes;
  for (const auto& o : result.obstacles) {
    all_boxes.push_back(ToBox(o));
    if (o.kind == ObstacleKind::kObject) object_boxes.push_back(ToBox(o));
  }
  if (have_points) {
    m.table_precision = table_pred > 0 ? double(table_both) / table_pred : kNaN;
    m.table_recall = table_true > 0 ? double(table_both) / table_true : kNaN;
    std::vector<int> all_object_points;
    for (int k = 0; k < num_objects; ++k) {
      ObjectScore& s = m.per_object[k];
      const auto& pts = object_points[k];
      std::map<int, int> per_cluster;
      for (int i : pts)
        if (result.cluster[i] >= 0) ++per_cluster[result.cluster[i]];
      int best = 0;
      for (const auto& [c, count] : per_cluster) best = std::max(best, count);
      s.recall = pts.empty() ? kNaN : double(best) / double(pts.size());
      s.covered = pts.empty() ? kNaN : FractionInsideBoxes(cloud.points, pts, all_boxes);
      all_object_points.insert(all_object_points.end(), pts.begin(), pts.end());
    }
    m.object_points_covered = all_object_points.empty() ? kNaN : FractionInsideBoxes(cloud.points, all_object_points, all_boxes);
    m.object_points_in_object_boxes =
        all_object_points.empty() ? kNaN : FractionInsideBoxes(cloud.points, all_object_points, object_boxes);

    // Arm points: of those that reached the self-filter (not NaN, cropped or below the table).
    int reached = 0, survived = 0, in_objects = 0;
    for (int i : robot_points) {
      const PointLabel l = result.labels[i];
      if (l == PointLabel::kInvalid || l == PointLabel::kCropped || l == PointLabel::kBelowTable) continue;
      ++reached;
      survived += l != PointLabel::kRobot;
      in_objects += l == PointLabel::kObject;
    }
    m.arm_points_left = reached > 0 ? double(survived) / reached : (robot_points.empty() ? kNaN : 0.0);
    m.arm_points_in_objects = reached > 0 ? double(in_objects) / reached : (robot_points.empty() ? kNaN : 0.0);

    // Clusters made mostly of robot points.
    std::vector<int> robot_in(result.objects.size(), 0), total_in(result.objects.size(), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int c = result.cluster[i];
      if (c < 0 || c >= int(result.objects.size())) continue;
      ++total_in[c];
      robot_in[c] += truth.point_truth[i] == GT::kRobot;
    }
    for (std::size_t c = 0; c < result.objects.size(); ++c) m.robot_clusters += 2 * robot_in[c] > total_in[c];
  } else {
    m.table_precision = m.table_recall = m.object_points_covered = m.object_points_in_object_boxes = kNaN;
    m.arm_points_left = m.arm_points_in_objects = kNaN;
    for (auto& s : m.per_object) s.recall = s.covered = kNaN;
  }

  // Table plane.
  m.table_normal_error_deg =
      truth.table_normal && result.ok() ? AngleBetweenDeg(*truth.table_normal, result.table_plane.normal) : kNaN;
  m.table_height_error_mm = truth.table_top_point && result.ok()
                                ? 1000.0 * std::abs(result.table_plane.SignedDistance(*truth.table_top_point))
                                : kNaN;
  return m;
}

nlohmann::json SegmentationMetrics::ToJson() const {
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& s : per_object)
    objects.push_back({{"name", s.name},
                       {"num_points", s.num_points},
                       {"visible", s.visible},
                       {"best_iou", s.best_iou >= 0 ? Num(s.best_iou) : nlohmann::json(nullptr)},
                       {"matched_id", s.matched_id},
                       {"recall", Num(s.recall)},
                       {"covered", Num(s.covered)}});
  return {{"objects_total", objects_total},
          {"objects_hidden", objects_hidden},
          {"objects_matched", objects_matched},
          {"mean_iou", Num(mean_iou)},
          {"object_points_covered", Num(object_points_covered)},
          {"object_points_in_object_boxes", Num(object_points_in_object_boxes)},
          {"arm_points_left", Num(arm_points_left)},
          {"arm_points_in_objects", Num(arm_points_in_objects)},
          {"robot_clusters", robot_clusters},
          {"table_precision", Num(table_precision)},
          {"table_recall", Num(table_recall)},
          {"table_normal_error_deg", Num(table_normal_error_deg)},
          {"table_height_error_mm", Num(table_height_error_mm)},
          {"per_object", objects},
          {"time_ms", times.ToJson()}};
}

}  // namespace vsrrt
