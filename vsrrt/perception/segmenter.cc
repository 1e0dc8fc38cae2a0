#include "vsrrt/perception/segmenter.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {
namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

bool SameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 && a.p2 == b.p2 && a.k3 == b.k3;
}

nlohmann::json BoxJson(const OrientedBox& b) { return {{"pose", ToJson(b.X_FB)}, {"size", ToJson(b.size)}}; }
nlohmann::json AabbJson(const AxisAlignedBox& b) { return {{"min", ToJson(b.min)}, {"max", ToJson(b.max)}}; }

}  // namespace

std::string to_string(SegmentationStatus status) {
  switch (status) {
    case SegmentationStatus::kOk: return "ok";
    case SegmentationStatus::kEmptyCloud: return "empty_cloud";
    case SegmentationStatus::kAllCropped: return "all_cropped";
    case SegmentationStatus::kNoPlane: return "no_plane";
    case SegmentationStatus::kInvalidPose: return "invalid_pose";
    case SegmentationStatus::kInvalidJointPositions: return "invalid_joint_positions";
  }
  return "unknown";
}

nlohmann::json StepTimes::ToJson() const {
  return {{"to_cloud", to_cloud_ms}, {"crop", crop_ms},       {"plane", plane_ms}, {"table", table_ms},
          {"self_filter", self_filter_ms}, {"cluster", cluster_ms}, {"boxes", boxes_ms}, {"total", total_ms}};
}

nlohmann::json SegmentationResult::ToJson() const {
  nlohmann::json objs = nlohmann::json::array();
  for (const auto& o : objects)
    objs.push_back({{"id", o.id},
                    {"num_points", o.num_points},
                    {"centroid", vsrrt::ToJson(o.centroid)},
                    {"height", o.height},
                    {"oriented", BoxJson(o.oriented)},
                    {"oriented_padded", BoxJson(o.oriented_padded)},
                    {"aabb", AabbJson(o.aabb)},
                    {"aabb_padded", AabbJson(o.aabb_padded)}});
  nlohmann::json capsules = nlohmann::json::array();
  for (const auto& c : robot_capsules)
    capsules.push_back({{"link", c.link}, {"p0", vsrrt::ToJson(c.p0)}, {"p1", vsrrt::ToJson(c.p1)}, {"radius", c.radius}});
  return {{"status", to_string(status)},
          {"message", message},
          {"table_plane", {{"normal", vsrrt::ToJson(table_plane.normal)}, {"offset", table_plane.offset}}},
          {"table_box", BoxJson(table_box)},
          {"table_inliers", table_inliers},
          {"objects", objs},
          {"robot_capsules", capsules},
          {"num_points", num_points},
          {"num_finite", num_finite},
          {"num_in_crop", num_in_crop},
          {"num_robot", num_robot},
          {"num_noise", num_noise},
          {"time_ms", times.ToJson()}};
}

Segmenter::Segmenter(SegmentationParams params) : params_(std::move(params)) { params_.Validate(); }

SegmentationResult Segmenter::Segment(const PointCloud& cloud_W, const RobotModel& model, const VectorX& q) {
  const std::size_t dof = model.movable_joints().size();
  if (std::size_t(q.size()) != dof)
    Throw("segmentation: got {} joint positions, but the robot model '{}' has {} movable joints", q.size(),
          model.name(), dof);
  const auto t0 = Clock::now();
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) {
      SegmentationResult r;
      r.status = SegmentationStatus::kInvalidJointPositions;
      r.message = fmt::format("joint '{}' has a non-finite position {}", model.joints()[model.movable_joints()[i]].name, q[i]);
      r.num_points = int(cloud_W.size());
      r.labels.assign(cloud_W.size(), PointLabel::kInvalid);
      r.cluster.assign(cloud_W.size(), -1);
      return r;
    }
  std::vector<Capsule> capsules;
  if (params_.self_filter.enabled) capsules = ArmCapsules(model, q, params_.self_filter);
  const double capsule_ms = MsSince(t0);
  SegmentationResult r = Segment(cloud_W, capsules);
  r.times.self_filter_ms += capsule_ms;
  r.times.total_ms += capsule_ms;
  return r;
}

SegmentationResult Segmenter::SegmentDepth(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC,
                                           const RobotModel* model, const VectorX* q) {
  if ((model == nullptr) != (q == nullptr)) Throw("SegmentDepth: give both the robot model and q, or neither");
  if (depth.width != K.width || depth.height != K.height || depth.channels != 1)
    Throw("depth image is {}x{}x{} but the intrinsics are {}x{} (1 channel expected)", depth.width, depth.height,
          depth.channels, K.width, K.height);
  const auto t0 = Clock::now();
  if (!IsValidPose(X_WC)) {
    SegmentationResult r;
    r.status = SegmentationStatus::kInvalidPose;
    r.message = fmt::format("camera pose X_WC is not finite or not a rotation: {}", ToString(X_WC));
    r.num_points = int(depth.data.size());
    r.labels.assign(depth.data.size(), PointLabel::kInvalid);
    r.cluster.assign(depth.data.size(), -1);
    cloud_ = PointCloud{};
    return r;
  }
  // Back-projection with a cached ray table.
  if (rays_.empty() || !SameIntrinsics(K, rays_intrinsics_)) {
    rays_ = PixelRays(K);
    rays_intrinsics_ = K;
  }
  cloud_.width = depth.width;
  cloud_.height = depth.height;
  cloud_.sensor_origin = X_WC.translation();
  cloud_.rgb.clear();
  cloud_.labels.clear();
  cloud_.points.resize(depth.data.size());
  const Eigen::Matrix3f R = X_WC.linear().cast<float>();
  const Eigen::Vector3f t = X_WC.translation().cast<float>();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < depth.data.size(); ++i) {
    const float z = depth.data[i];
    cloud_.points[i] = (z > 0 && z < std::numeric_limits<float>::infinity())
                           ? Eigen::Vector3f(R * Eigen::Vector3f(rays_[i].x() * z, rays_[i].y() * z, z) + t)
                           : Eigen::Vector3f::Constant(nan);
  }
  const double to_cloud_ms = MsSince(t0);
  SegmentationResult r = model ? Segment(cloud_, *model, *q) : Segment(cloud_);
  r.times.to_cloud_ms = to_cloud_ms;
  r.times.total_ms += to_cloud_ms;
  return r;
}

SegmentationResult Segmenter::Segment(const PointCloud& cloud, const std::vector<Capsule>& robot_capsules) {
  const SegmentationParams& P = params_;
  SegmentationResult r;
  const auto t_start = Clock::now();
  const std::size_t n = cloud.size();
  const auto& pts = cloud.points;
  r.num_points = int(n);
  r.labels.assign(n, PointLabel::kInvalid);
  r.cluster.assign(n, -1);
  if (n == 0) {
    r.status = SegmentationStatus::kEmptyCloud;
    r.message = "the cloud has no points";
    return r;
  }

  // 1. Finite points inside the crop box.
  auto t0 = Clock::now();
  candidates_.clear();
  const Eigen::Vector3f lo = P.crop.min.cast<float>(), hi = P.crop.max.cast<float>();
  if (P.crop.enabled) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3f& p = pts[i];
      // Every comparison is false for NaN: inside implies finite.
      const bool inside = (p.x() >= lo.x()) & (p.x() <= hi.x()) & (p.y() >= lo.y()) & (p.y() <= hi.y()) &
                          (p.z() >= lo.z()) & (p.z() <= hi.z());
      if (inside) {
        candidates_.push_back(int(i));
      } else if (IsFinitePoint(p)) {
        r.labels[i] = PointLabel::kCropped;
        ++r.num_finite;
      }
    }
    r.num_finite += int(candidates_.size());
  } else {
    for (std::size_t i = 0; i < n; ++i)
      if (IsFinitePoint(pts[i])) candidates_.push_back(int(i));
    r.num_finite = int(candidates_.size());
  }
  r.num_in_crop = int(candidates_.size());
  r.times.crop_ms = MsSince(t0);
  if (r.num_finite == 0) {
    r.status = SegmentationStatus::kEmptyCloud;
    r.message = fmt::format("all {} points of the cloud are NaN", n);
    r.times.total_ms = MsSince(t_start);
    return r;
  }
  if (candidates_.empty()) {
    r.status = SegmentationStatus::kAllCropped;
    r.message = fmt::format("all {} finite points lie outside the crop box {} .. {}", r.num_finite,
                            ToString(P.crop.min), ToString(P.crop.max));
    r.times.total_ms = MsSince(t_start);
    return r;
  }

  // 2. The table plane.
  t0 = Clock::now();
  const PlaneFit fit = P.plane.method == PlaneMethod::kPcl ? FitPlanePcl(pts, candidates_, P.plane, cloud.sensor_origin)
                                                           : FitPlaneRansac(pts, candidates_, P.plane, cloud.sensor_origin);
  r.times.plane_ms = MsSince(t0);
  if (!fit.found) {
    r.status = SegmentationStatus::kNoPlane;
    r.message = fit.num_inliers > 0 || fit.iterations > 0
                    ? fmt::format("the best plane has {} inliers (< min_inliers {}) among {} points{}", fit.num_inliers,
                                  P.plane.min_inliers, candidates_.size(),
                                  P.plane.constrain_normal
                                      ? fmt::format(" within {} deg of {}", P.plane.max_normal_angle_deg,
                                                    ToString(P.plane.expected_normal))
                                      : "")
                    : fmt::format("no plane hypothesis within {} deg of {} among {} points",
                                  P.plane.max_normal_angle_deg, ToString(P.plane.expected_normal), candidates_.size());
    for (int i : candidates_) r.labels[i] = PointLabel::kNoise;
    r.times.total_ms = MsSince(t_start);
    return r;
  }
  r.table_plane = fit.plane;

  // 3. Label table inliers and points below the table; the rest goes on.
  t0 = Clock::now();
  const Eigen::Vector3f nf = fit.plane.normal.cast<float>();
  const float df = float(fit.plane.offset);
  const float thr = float(P.plane.distance_threshold);
  const float below = -std::max(thr, float(P.plane.below_margin));
  table_.clear();
  rest_.clear();
  for (int i : candidates_) {
    const float d = nf.dot(pts[i]) + df;
    if (std::abs(d) < thr) {
      r.labels[i] = PointLabel::kTable;
      table_.push_back(i);
    } else if (d < below) {
      r.labels[i] = PointLabel::kBelowTable;
    } else {
      rest_.push_back(i);
    }
  }
  r.times.table_ms = MsSince(t0);

  // 4. Self-filter (table points too: a hand resting on the table is not table).
  t0 = Clock::now();
  if (P.self_filter.enabled && !robot_capsules.empty()) {
    r.robot_capsules = robot_capsules;
    const CapsuleSet capsules(robot_capsules, P.self_filter.padding);
    auto filter = [&](std::vector<int>& list) {
      std::size_t kept = 0;
      for (int i : list) {
        if (capsules.Contains(pts[i])) {
          r.labels[i] = PointLabel::kRobot;
          ++r.num_robot;
        } else {
          list[kept++] = i;
        }
      }
      list.resize(kept);
    };
    filter(table_);
    filter(rest_);
  }
  r.times.self_filter_ms = MsSince(t0);
  r.table_inliers = int(table_.size());

  // The table obstacle.
  t0 = Clock::now();
  if (!table_.empty()) r.table_box = FitTableBox(pts, table_, fit.plane, P.table, P.box.hull_bin);
  r.times.table_ms += MsSince(t0);

  // 5. Euclidean clusters.
  t0 = Clock::now();
  const bool organized = cloud.organized();
  const bool use_organized = P.cluster.method == ClusterMethod::kOrganized ||
                             (P.cluster.method == ClusterMethod::kAuto && organized);
  if (use_organized && !organized)
    Throw("segmentation: cluster.method 'organized' needs an organized cloud, got {} x {} for {} points", cloud.width,
          cloud.height, n);
  Clusters clusters;
  if (use_organized) {
    mask_.assign(n, 0);
    for (int i : rest_) mask_[i] = 1;
    clusters = clusterer_.Cluster(pts, cloud.width, cloud.height, mask_, P.cluster, &rest_);
  } else {
    clusters = EuclideanClustersPcl(pts, rest_, P.cluster.tolerance, P.cluster.min_size, P.cluster.max_size);
  }
  for (int i : rest_) r.labels[i] = PointLabel::kNoise;
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) {
      r.labels[i] = PointLabel::kObject;
      r.cluster[i] = int(k);
    }
  r.num_noise = 0;
  for (int i : rest_) r.num_noise += r.labels[i] == PointLabel::kNoise;
  r.times.cluster_ms = MsSince(t0);

  // 6. Boxes and obstacles (replace-all: the complete list).
  t0 = Clock::now();
  Obstacle table;
  table.id = 0;
  table.kind = ObstacleKind::kTable;
  table.name = "table";
  table.X_FB = r.table_box.X_FB;
  table.size = r.table_box.size;
  if (!table_.empty()) r.obstacles.push_back(table);
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    ObjectCluster c = FitObjectBoxes(pts, clusters[k], fit.plane, P.box);
    c.id = int(k) + 1;
    Obstacle o;
    o.id = c.id;
    o.kind = ObstacleKind::kObject;
    o.name = fmt::format("object_{}", c.id);
    const OrientedBox box =
        P.box.obstacle == ObstacleBoxType::kOriented ? c.oriented_padded : c.aabb_padded.ToOriented();
    o.X_FB = box.X_FB;
    o.size = box.size;
    r.objects.push_back(c);
    r.obstacles.push_back(o);
  }
  r.times.boxes_ms = MsSince(t0);
  r.times.total_ms = MsSince(t_start);
  return r;
}

}  // namespace vsrrt
