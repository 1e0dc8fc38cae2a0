#include "vsrrt/perception/segmenter.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/obstacle_shapes.h"
#include "vsrrt/perception/internal/back_projection_kernel.h"
#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {
namespace {

using Clock = std::chrono::steady_clock;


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

SegmentationResult Segmenter::Segment(const PointCloudView& cloud_W, const RobotModel& model, const VectorX& q) {
  const auto t0 = Clock::now();
  first_infinite_ = -1;  // SelectCandidates sets it, unless q is refused first
  SegmentationResult r = EmptyResult(cloud_W.size());
  std::vector<Capsule> capsules;
  if (!ArmCapsulesAt(model, q, &capsules, r)) return r;
  r.times.self_filter_ms = MsSince(t0);
  SelectCandidates(cloud_W, r);
  return SegmentCandidates(cloud_W, capsules, t0, r);
}

SegmentationResult Segmenter::SegmentDepth(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC,
                                           const RobotModel* model, const VectorX* q) {
  if ((model == nullptr) != (q == nullptr)) Throw("SegmentDepth: give both the robot model and q, or neither");
  if (depth.width != K.width || depth.height != K.height || depth.channels != 1)
    Throw("depth image is {}x{}x{} but the intrinsics are {}x{} (1 channel expected)", depth.width, depth.height,
          depth.channels, K.width, K.height);
  first_infinite_ = -1;  // back-projected depths are finite or NaN
  const auto t0 = Clock::now();
  SegmentationResult r = EmptyResult(depth.data.size());
  if (!IsValidPose(X_WC)) {
    r.status = SegmentationStatus::kInvalidPose;
    r.message = fmt::format("camera pose X_WC is not finite or not a rotation: {}", ToString(X_WC));
    cloud_ = PointCloud{};
    return r;
  }
  BackProjectAndCrop(depth, K, X_WC, r);
  r.times.to_cloud_ms = MsSince(t0);
  std::vector<Capsule> capsules;
  if (model) {
    const auto t1 = Clock::now();
    if (!ArmCapsulesAt(*model, *q, &capsules, r)) return r;
    r.times.self_filter_ms = MsSince(t1);
  }
  return SegmentCandidates(cloud_, capsules, t0, r);
}

SegmentationResult Segmenter::Segment(const PointCloudView& cloud, const std::vector<Capsule>& robot_capsules) {
  const auto t_start = Clock::now();
  SegmentationResult r = EmptyResult(cloud.size());
  SelectCandidates(cloud, r);
  return SegmentCandidates(cloud, robot_capsules, t_start, r);
}

SegmentationResult Segmenter::EmptyResult(std::size_t n) {
  SegmentationResult r;
  r.num_points = int(n);
  r.labels.assign(n, PointLabel::kInvalid);
  r.cluster.assign(n, -1);
  return r;
}

bool Segmenter::ArmCapsulesAt(const RobotModel& model, const VectorX& q, std::vector<Capsule>* capsules,
                              SegmentationResult& r) const {
  const std::size_t dof = model.movable_joints().size();
  if (std::size_t(q.size()) != dof)
    Throw("segmentation: got {} joint positions, but the robot model '{}' has {} movable joints", q.size(),
          model.name(), dof);
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) {
      const StepTimes times = r.times;
      r = EmptyResult(std::size_t(r.num_points));
      r.times = times;
      r.status = SegmentationStatus::kInvalidJointPositions;
      r.message = fmt::format("joint '{}' has a non-finite position {}", model.joints()[model.movable_joints()[i]].name, q[i]);
      return false;
    }
  if (params_.self_filter.enabled) *capsules = ArmCapsules(model, q, params_.self_filter);
  return true;
}

void Segmenter::BackProjectAndCrop(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC,
                                   SegmentationResult& r) {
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
  candidates_.clear();
  candidates_.reserve(depth.data.size());
  internal::BackProjection in;
  in.depth = depth.data.data();
  in.rays = reinterpret_cast<const float*>(rays_.data());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) in.R_WC[3 * i + j] = float(X_WC.linear()(i, j));
    in.p_WC[i] = float(X_WC.translation()[i]);
    // Without the crop the box is everything: every finite point is a candidate.
    const float inf = std::numeric_limits<float>::infinity();
    in.lo[i] = params_.crop.enabled ? float(params_.crop.min[i]) : -inf;
    in.hi[i] = params_.crop.enabled ? float(params_.crop.max[i]) : inf;
  }
  in.invalid_label = std::uint8_t(PointLabel::kInvalid);
  in.cropped_label = std::uint8_t(PointLabel::kCropped);
  // In blocks, each block's candidates appended from a small buffer.
  constexpr std::size_t kBlock = 4096;
  std::int32_t block[kBlock];
  float* points = reinterpret_cast<float*>(cloud_.points.data());
  auto* labels = reinterpret_cast<std::uint8_t*>(r.labels.data());
  int finite = 0;
  for (std::size_t b = 0; b < depth.data.size(); b += kBlock) {
    const std::size_t e = std::min(depth.data.size(), b + kBlock);
    const internal::BackProjectionCounts c = internal::BackProjectPixels(in, b, e, points, labels, block);
    finite += c.finite;
    candidates_.insert(candidates_.end(), block, block + c.candidates);
  }
  r.num_finite = finite;
  r.num_in_crop = int(candidates_.size());
}

SegmentationResult Segmenter::SegmentCandidates(const PointCloudView& cloud, const std::vector<Capsule>& robot_capsules,
                                                Clock::time_point t_start, SegmentationResult& r) {
  // 1. Finite points inside the crop box (done); 2. the table plane; 3. table, below-table and the rest.
  const bool cropped = CheckCandidates(cloud.size(), r);
  const PlaneFit fit = cropped ? FitTablePlane(cloud, r) : PlaneFit{};
  if (!cropped || !fit.found) {
    r.times.total_ms = MsSince(t_start);
    return std::move(r);
  }
  r.table_plane = fit.plane;
  SplitAtPlane(cloud.points, fit.plane, r);
  // 4. Self-filter (table points too: a hand resting on the table is not table), then the table obstacle.
  RemoveRobotPoints(cloud.points, robot_capsules, r);
  r.table_inliers = int(table_.size());
  auto t0 = Clock::now();
  if (!table_.empty()) r.table_box = FitTableBox(cloud.points, table_, fit.plane, params_.table, params_.box.hull_bin);
  r.times.table_ms += MsSince(t0);
  // 5. Euclidean clusters; 6. boxes and obstacles (replace-all: the complete list).
  const Clusters clusters = ClusterRest(cloud, r);
  AddObstacles(cloud.points, cloud.sensor_origin, fit.plane, clusters, r);
  r.times.total_ms = MsSince(t_start);
  return std::move(r);
}

std::vector<std::uint8_t> RegistrationMask(const PointCloud& cloud, const SegmentationResult& r, double plane_band_m,
                                           bool keep_below_plane) {
  std::vector<std::uint8_t> mask(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!IsFinitePoint(p)) continue;
    const double d = r.ok() ? r.table_plane.SignedDistance(p.cast<double>()) : 0;
    if (keep_below_plane)
      mask[i] = !r.ok() || (r.labels[i] != PointLabel::kTable && std::abs(d) > plane_band_m);
    else
      mask[i] = !r.ok() || (r.labels[i] != PointLabel::kTable && r.labels[i] != PointLabel::kBelowTable &&
                            d > plane_band_m);
  }
  return mask;
}

void Segmenter::SelectCandidates(const PointCloudView& cloud, SegmentationResult& r) {
  const auto t0 = Clock::now();
  const CropParams& crop = params_.crop;
  const auto& pts = cloud.points;
  const std::size_t n = pts.size();
  candidates_.clear();
  first_infinite_ = -1;
  // Called only on a point that is not finite (NaN usually): is it infinite instead?
  auto note_infinite = [&](const Eigen::Vector3f& p, std::size_t i) {
    if (first_infinite_ < 0 && (std::isinf(p.x()) || std::isinf(p.y()) || std::isinf(p.z())))
      first_infinite_ = std::ptrdiff_t(i);
  };
  if (crop.enabled) {
    const Eigen::Vector3f lo = crop.min.cast<float>(), hi = crop.max.cast<float>();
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
      } else {
        note_infinite(p, i);
      }
    }
    r.num_finite += int(candidates_.size());
  } else {
    for (std::size_t i = 0; i < n; ++i)
      if (IsFinitePoint(pts[i]))
        candidates_.push_back(int(i));
      else
        note_infinite(pts[i], i);
    r.num_finite = int(candidates_.size());
  }
  r.num_in_crop = int(candidates_.size());
  r.times.crop_ms = MsSince(t0);
}

bool Segmenter::CheckCandidates(std::size_t n, SegmentationResult& r) const {
  if (n == 0) {
    r.status = SegmentationStatus::kEmptyCloud;
    r.message = "the cloud has no points";
    return false;
  }
  if (r.num_finite == 0) {
    r.status = SegmentationStatus::kEmptyCloud;
    r.message = fmt::format("all {} points of the cloud are NaN", n);
    return false;
  }
  if (candidates_.empty()) {
    r.status = SegmentationStatus::kAllCropped;
    r.message = fmt::format("all {} finite points lie outside the crop box {} .. {}", r.num_finite,
                            ToString(params_.crop.min), ToString(params_.crop.max));
    return false;
  }
  return true;
}

PlaneFit Segmenter::FitTablePlane(const PointCloudView& cloud, SegmentationResult& r) const {
  const PlaneParams& P = params_.plane;
  const auto t0 = Clock::now();
  const bool pcl = params_.method == SegmentationMethod::kPaper || P.method == PlaneMethod::kPcl;
  const PlaneFit fit = pcl ? FitPlanePcl(cloud.points, candidates_, P, cloud.sensor_origin)
                           : FitPlaneRansac(cloud.points, candidates_, P, cloud.sensor_origin);
  r.times.plane_ms = MsSince(t0);
  if (fit.found) return fit;
  r.status = SegmentationStatus::kNoPlane;
  const std::string cone =
      P.constrain_normal ? fmt::format(" within {} deg of {}", P.max_normal_angle_deg, ToString(P.expected_normal)) : "";
  r.message = fit.num_inliers > 0 || fit.iterations > 0
                  ? fmt::format("the best plane has {} inliers (< min_inliers {}) among {} points{}", fit.num_inliers,
                                P.min_inliers, candidates_.size(), cone)
                  : fmt::format("no plane hypothesis within {} deg of {} among {} points", P.max_normal_angle_deg,
                                ToString(P.expected_normal), candidates_.size());
  for (int i : candidates_) r.labels[i] = PointLabel::kNoise;
  return fit;
}

void Segmenter::SplitAtPlane(PointSpan pts, const Plane& plane, SegmentationResult& r) {
  const auto t0 = Clock::now();
  const Eigen::Vector3f nf = plane.normal.cast<float>();
  const float df = float(plane.offset);
  const float thr = float(params_.plane.distance_threshold);
  const float below = -std::max(thr, float(params_.plane.below_margin));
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
}

void Segmenter::RemoveRobotPoints(PointSpan pts, const std::vector<Capsule>& robot_capsules,
                                  SegmentationResult& r) {
  const auto t0 = Clock::now();
  if (params_.self_filter.enabled && !robot_capsules.empty()) {
    r.robot_capsules = robot_capsules;
    // Every candidate is inside the crop box: only the capsules near it can hold one.
    const CropParams& crop = params_.crop;
    const CapsuleSet capsules =
        crop.enabled ? CapsuleSet(robot_capsules, params_.self_filter.padding, crop.min.cast<float>(), crop.max.cast<float>())
                     : CapsuleSet(robot_capsules, params_.self_filter.padding);
    if (capsules.num_tested() == 0) {
      r.times.self_filter_ms += MsSince(t0);
      return;
    }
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
  r.times.self_filter_ms += MsSince(t0);
}

Clusters Segmenter::ClusterRest(const PointCloudView& cloud, SegmentationResult& r) {
  const ClusterParams& C = params_.cluster;
  const auto t0 = Clock::now();
  const std::size_t n = cloud.size();
  const bool organized = cloud.organized();
  const bool use_organized = params_.method != SegmentationMethod::kPaper &&
                             (C.method == ClusterMethod::kOrganized || (C.method == ClusterMethod::kAuto && organized));
  if (use_organized && !organized)
    Throw("segmentation: cluster.method 'organized' needs an organized cloud, got {} x {} for {} points", cloud.width,
          cloud.height, n);
  Clusters clusters;
  if (use_organized) {
    mask_.assign(n, 0);
    for (int i : rest_) mask_[i] = 1;
    clusters = clusterer_.Cluster(cloud.points, cloud.width, cloud.height, mask_, C, &rest_);
  } else {
    clusters = EuclideanClustersPcl(cloud.points, rest_, C.tolerance, C.min_size, C.max_size);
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
  return clusters;
}

void Segmenter::AddObstacles(PointSpan pts, const Vector3& sensor_origin, const Plane& plane,
                             const Clusters& clusters, SegmentationResult& r) const {
  const auto t0 = Clock::now();
  r.objects = FitObjects(pts, clusters, plane, params_.box);
  r.obstacles = MakeObstacles(table_.empty() ? std::nullopt : std::optional<OrientedBox>(r.table_box), r.objects,
                              params_.box.obstacle);
  // Beyond boxes: each cluster's hull down to the table, or one occupancy map of every cluster's points.
  if (params_.obstacles == ObstacleModel::kHulls) {
    for (Obstacle& o : r.obstacles) {
      if (o.kind != ObstacleKind::kObject) continue;
      o.mesh = std::make_shared<const TriangleMesh>(ClusterHull(pts, clusters[o.id - 1], plane));
      o.convex = true;
      o.padding = params_.box.padding;
    }
  } else if (params_.obstacles == ObstacleModel::kOctomap && !clusters.empty()) {
    std::vector<int> object_points;
    for (const auto& c : clusters) object_points.insert(object_points.end(), c.begin(), c.end());
    const OccupiedVoxels voxels = BuildOccupancyMap(pts, object_points, sensor_origin, params_.octomap);
    Obstacle map;
    map.id = int(clusters.size()) + 1;
    map.name = "octomap";
    map.mesh = std::make_shared<const TriangleMesh>(VoxelSurfaceMesh(voxels));
    map.padding = params_.box.padding;
    const Vector3 lo = map.mesh->min(), hi = map.mesh->max();
    map.X_FB.translation() = 0.5 * (lo + hi);
    map.size = hi - lo;
    std::erase_if(r.obstacles, [](const Obstacle& o) { return o.kind == ObstacleKind::kObject; });
    if (!map.mesh->triangles.empty()) r.obstacles.push_back(std::move(map));
  }
  r.times.boxes_ms = MsSince(t0);
}

}  // namespace vsrrt
