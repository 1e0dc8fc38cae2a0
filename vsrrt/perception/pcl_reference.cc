// The only translation unit (with pcd_io.cc) that includes PCL's algorithms.
#include "vsrrt/perception/pcl_reference.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <unordered_map>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/common/point_tests.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/perception/internal/pcl_sac_plane.h"

namespace vsrrt {
namespace internal {

bool SegmentPlane(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::IndicesPtr& indices, const PlaneParams& params,
                  Plane* plane, pcl::PointIndices* inliers) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(params.distance_threshold);
  seg.setMaxIterations(params.max_iterations);
  seg.setProbability(params.probability);
  if (params.constrain_normal) {
    seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    seg.setAxis(params.expected_normal.normalized().cast<float>());
    seg.setEpsAngle(params.max_normal_angle_deg * M_PI / 180.0);
  } else {
    seg.setModelType(pcl::SACMODEL_PLANE);
  }
  seg.setInputCloud(cloud);
  if (indices) seg.setIndices(indices);
  pcl::ModelCoefficients coefficients;
  seg.segment(*inliers, coefficients);
  if (coefficients.values.size() != 4 || inliers->indices.empty()) return false;
  const Vector3 n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  if (!(n.norm() > 0)) return false;
  plane->normal = n.normalized();
  plane->offset = coefficients.values[3] / n.norm();
  return true;
}

}  // namespace internal

namespace {

using internal::SegmentPlane;

using Cloud = pcl::PointCloud<pcl::PointXYZ>;


// Orients a fitted plane as FitPlaneRansac does: towards the expected normal, or towards the sensor.
Plane Orient(const Plane& plane, const PlaneParams& params, const Vector3& sensor_origin, const Vector3& on_plane) {
  return params.constrain_normal ? OrientPlane(plane, params.expected_normal)
                                 : OrientPlane(plane, sensor_origin - plane.Project(on_plane));
}

// The voxel of a point, by the integer cell VoxelGrid puts it in (floor(p / leaf), in float as PCL
// computes it): each output centroid lies inside its own cell, so the cells of the centroids index them.
class VoxelIndex {
 public:
  VoxelIndex(const std::vector<Eigen::Vector3f>& centroids, float leaf) : inverse_leaf_(1.0f / leaf) {
    cells_.reserve(centroids.size());
    for (std::size_t i = 0; i < centroids.size(); ++i) cells_.emplace(Key(centroids[i]), int(i));
  }
  // The voxel index of a point, or -1 when no voxel has its cell.
  int Find(const Eigen::Vector3f& p) const {
    const auto it = cells_.find(Key(p));
    return it == cells_.end() ? -1 : it->second;
  }

 private:
  std::uint64_t Key(const Eigen::Vector3f& p) const {
    auto cell = [&](float v) { return std::uint64_t(std::int64_t(std::floor(v * inverse_leaf_)) & 0x1FFFFF); };
    return cell(p.x()) | (cell(p.y()) << 21) | (cell(p.z()) << 42);
  }
  float inverse_leaf_;
  std::unordered_map<std::uint64_t, int> cells_;
};

Cloud::Ptr ToPcl(PointSpan points, int width, int height) {
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cloud->points[i].getVector3fMap() = points[i];
  cloud->width = std::uint32_t(width);
  cloud->height = std::uint32_t(height);
  cloud->is_dense = false;
  return cloud;
}

// The labels of the input points (for scoring, not timed): finite points outside `kept` were cropped,
// the kept ones take the label and cluster of their voxel (cluster members become kObject).
void LabelInputPoints(const Cloud& cloud, const pcl::Indices& kept, const std::vector<Eigen::Vector3f>& voxels,
                      float leaf, const Clusters& clusters, std::vector<PointLabel> voxel_label, SegmentationResult& seg) {
  const std::size_t n = cloud.size();
  seg.num_points = int(n);
  seg.labels.assign(n, PointLabel::kInvalid);
  seg.cluster.assign(n, -1);
  std::vector<int> voxel_cluster(voxels.size(), -1);
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) {
      voxel_cluster[i] = int(k);
      voxel_label[i] = PointLabel::kObject;
    }
  for (std::size_t i = 0; i < n; ++i)
    if (pcl::isFinite(cloud[i])) {
      seg.labels[i] = PointLabel::kCropped;
      ++seg.num_finite;
    }
  const VoxelIndex voxel_of(voxels, leaf);
  for (int i : kept) {
    const int v = voxel_of.Find(cloud[i].getVector3fMap());
    seg.labels[i] = v < 0 ? PointLabel::kNoise : voxel_label[v];
    seg.cluster[i] = v < 0 ? -1 : voxel_cluster[v];
    seg.table_inliers += v >= 0 && voxel_label[v] == PointLabel::kTable;
  }
}

}  // namespace

PlaneFit FitPlanePcl(PointSpan points, const std::vector<int>& candidates,
                     const PlaneParams& params, const Vector3& sensor_origin, std::vector<int>* inliers_out) {
  PlaneFit fit;
  if (candidates.size() < 3) return fit;
  Cloud::Ptr cloud = ToPcl(points, int(points.size()), 1);
  pcl::IndicesPtr indices(new pcl::Indices(candidates.begin(), candidates.end()));
  pcl::PointIndices inliers;
  Plane plane;
  if (!SegmentPlane(cloud, indices, params, &plane, &inliers)) return fit;
  Vector3 mean = Vector3::Zero();
  for (int i : inliers.indices) mean += points[i].cast<double>();
  mean /= double(inliers.indices.size());
  fit.plane = Orient(plane, params, sensor_origin, mean);
  const float t = float(params.distance_threshold);
  const Eigen::Vector3f nf = fit.plane.normal.cast<float>();
  const float df = float(fit.plane.offset);
  if (inliers_out) inliers_out->clear();
  for (int i : candidates)
    if (std::abs(nf.dot(points[i]) + df) < t) {
      ++fit.num_inliers;
      if (inliers_out) inliers_out->push_back(i);
    }
  fit.iterations = params.max_iterations;
  fit.found = fit.num_inliers >= params.min_inliers;
  return fit;
}

Clusters EuclideanClustersPcl(PointSpan points, const std::vector<int>& indices,
                              double tolerance, int min_size, int max_size) {
  if (indices.empty()) return {};
  // A compact cloud of the selected points (the k-d tree is built over these only).
  std::vector<Eigen::Vector3f> compact(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) compact[k] = points[indices[k]];
  Cloud::Ptr cloud = ToPcl(compact, int(compact.size()), 1);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
  ece.setClusterTolerance(tolerance);
  ece.setMinClusterSize(min_size);
  ece.setMaxClusterSize(max_size);
  ece.setSearchMethod(tree);
  ece.setInputCloud(cloud);
  std::vector<pcl::PointIndices> found;
  ece.extract(found);
  Clusters clusters;
  for (const auto& c : found) {
    std::vector<int> members;
    members.reserve(c.indices.size());
    for (int k : c.indices) members.push_back(indices[k]);
    clusters.push_back(std::move(members));
  }
  return CanonicalClusters(std::move(clusters), min_size, max_size);
}

PclMatchedParams PclMatchedParams::From(const SegmentationParams& p) {
  return {p.crop, p.plane, p.table, p.cluster.tolerance, p.cluster.min_size, p.cluster.max_size, p.box};
}

PclVoxelParams PclVoxelParams::MatchedTo(const SegmentationParams& p) {
  PclVoxelParams b;
  static_cast<PclMatchedParams&>(b) = PclMatchedParams::From(p);
  return b;
}

struct PclVoxelPipeline::Impl {
  PclVoxelParams params;
  Cloud::Ptr cloud;
  Vector3 sensor_origin = Vector3::Zero();
};

PclVoxelPipeline::PclVoxelPipeline(PclVoxelParams params) : impl_(std::make_unique<Impl>()) {
  impl_->params = std::move(params);
  impl_->cloud.reset(new Cloud);
}
PclVoxelPipeline::~PclVoxelPipeline() = default;
PclVoxelPipeline::PclVoxelPipeline(PclVoxelPipeline&&) noexcept = default;
PclVoxelPipeline& PclVoxelPipeline::operator=(PclVoxelPipeline&&) noexcept = default;

void PclVoxelPipeline::SetInput(const PointCloud& cloud) {
  impl_->cloud = ToPcl(cloud.points, cloud.organized() ? cloud.width : int(cloud.size()), cloud.organized() ? cloud.height : 1);
  impl_->sensor_origin = cloud.sensor_origin;
}

PclBaselineResult PclVoxelPipeline::Run() const {
  const PclVoxelParams& p = impl_->params;
  const Cloud::ConstPtr& cloud = impl_->cloud;
  PclBaselineResult result;
  SegmentationResult& seg = result.segmentation;
  const auto t_start = std::chrono::steady_clock::now();

  // Crop to indices (CropBox drops NaNs too).
  auto t0 = std::chrono::steady_clock::now();
  pcl::IndicesPtr kept(new pcl::Indices);
  if (p.crop.enabled) {
    pcl::CropBox<pcl::PointXYZ> crop;
    crop.setMin(Eigen::Vector4f(float(p.crop.min.x()), float(p.crop.min.y()), float(p.crop.min.z()), 1.f));
    crop.setMax(Eigen::Vector4f(float(p.crop.max.x()), float(p.crop.max.y()), float(p.crop.max.z()), 1.f));
    crop.setInputCloud(cloud);
    crop.filter(*kept);
  } else {
    for (std::size_t i = 0; i < cloud->size(); ++i)
      if (pcl::isFinite((*cloud)[i])) kept->push_back(int(i));
  }
  result.crop_ms = MsSince(t0);

  // Voxel grid over the kept points.
  t0 = std::chrono::steady_clock::now();
  Cloud::Ptr voxels(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(float(p.leaf_size), float(p.leaf_size), float(p.leaf_size));
  grid.setInputCloud(cloud);
  grid.setIndices(kept);
  grid.filter(*voxels);
  result.voxel_ms = MsSince(t0);
  result.num_voxels = int(voxels->size());
  std::vector<Eigen::Vector3f> points(voxels->size());
  for (std::size_t i = 0; i < voxels->size(); ++i) points[i] = (*voxels)[i].getVector3fMap();

  // Plane.
  t0 = std::chrono::steady_clock::now();
  pcl::PointIndices inliers;
  Plane plane;
  const bool found = voxels->size() >= 3 && SegmentPlane(voxels, nullptr, p.plane, &plane, &inliers) &&
                     int(inliers.indices.size()) >= 3;
  result.plane_ms = MsSince(t0);

  // Everything off the plane and not below it, labelled per voxel.
  t0 = std::chrono::steady_clock::now();
  std::vector<PointLabel> voxel_label(voxels->size(), PointLabel::kNoise);
  std::vector<int> table;
  pcl::IndicesPtr rest(new pcl::Indices);
  if (found) {
    plane = Orient(plane, p.plane, impl_->sensor_origin, points[inliers.indices[0]].cast<double>());
    for (int i : inliers.indices) voxel_label[i] = PointLabel::kTable;
    const double below = std::max(p.plane.below_margin, p.plane.distance_threshold);
    for (std::size_t i = 0; i < voxels->size(); ++i) {
      if (voxel_label[i] == PointLabel::kTable) continue;
      if (plane.SignedDistance(points[i].cast<double>()) < -below)
        voxel_label[i] = PointLabel::kBelowTable;
      else
        rest->push_back(int(i));
    }
    table = inliers.indices;
  }
  result.extract_ms = MsSince(t0);

  // Euclidean clusters with a k-d tree.
  t0 = std::chrono::steady_clock::now();
  Clusters clusters;
  if (found && !rest->empty()) {
    pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ece;
    ece.setClusterTolerance(p.tolerance);
    ece.setMinClusterSize(p.min_size);
    ece.setMaxClusterSize(p.max_size);
    ece.setSearchMethod(tree);
    ece.setInputCloud(voxels);
    ece.setIndices(rest);
    std::vector<pcl::PointIndices> found_clusters;
    ece.extract(found_clusters);
    for (const auto& c : found_clusters) clusters.emplace_back(c.indices.begin(), c.indices.end());
  }
  result.cluster_ms = MsSince(t0);

  // Boxes: the table and one per cluster, as the shipped stage fits them.
  t0 = std::chrono::steady_clock::now();
  std::optional<OrientedBox> table_box;
  if (found) {
    table_box = FitTableBox(points, table, plane, p.table, p.box.hull_bin);
    seg.objects = FitObjects(points, clusters, plane, p.box);
    seg.obstacles = MakeObstacles(table_box, seg.objects, p.box.obstacle);
  }
  result.boxes_ms = MsSince(t0);
  result.total_ms = MsSince(t_start);

  // Not timed: every input point takes its voxel's label, for scoring.
  LabelInputPoints(*cloud, *kept, points, float(p.leaf_size), clusters, voxel_label, seg);
  seg.num_in_crop = int(kept->size());
  if (!found) {
    seg.status = kept->empty() ? SegmentationStatus::kEmptyCloud : SegmentationStatus::kNoPlane;
    seg.message = "the PCL voxel pipeline found no plane";
    return result;
  }
  seg.table_plane = plane;
  seg.table_box = *table_box;
  return result;
}

}  // namespace vsrrt
