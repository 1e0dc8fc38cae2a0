// The only translation unit (with pcd_io.cc) that includes PCL's algorithms.
#include "vsrrt/perception/pcl_reference.h"

#include <chrono>
#include <cmath>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

namespace vsrrt {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// SACSegmentation on a PCL cloud (all points, or `indices`), coefficients as a Plane (not oriented).
bool SegmentPlane(const Cloud::ConstPtr& cloud, const pcl::IndicesPtr& indices, const PlaneParams& params,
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

// Orients a fitted plane as FitPlaneRansac does: towards the expected normal, or towards the sensor.
Plane Orient(const Plane& plane, const PlaneParams& params, const Vector3& sensor_origin, const Vector3& on_plane) {
  return params.constrain_normal ? OrientPlane(plane, params.expected_normal)
                                 : OrientPlane(plane, sensor_origin - plane.Project(on_plane));
}

Cloud::Ptr ToPcl(const std::vector<Eigen::Vector3f>& points, int width, int height) {
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cloud->points[i].getVector3fMap() = points[i];
  cloud->width = std::uint32_t(width);
  cloud->height = std::uint32_t(height);
  cloud->is_dense = false;
  return cloud;
}

}  // namespace

PlaneFit FitPlanePcl(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& candidates,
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

Clusters EuclideanClustersPcl(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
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

struct PclBaselinePipeline::Impl {
  PclBaselineParams params;
  Cloud::Ptr cloud;
  Vector3 sensor_origin = Vector3::Zero();
};

PclBaselinePipeline::PclBaselinePipeline(PclBaselineParams params) : impl_(std::make_unique<Impl>()) {
  impl_->params = std::move(params);
  impl_->cloud.reset(new Cloud);
}
PclBaselinePipeline::~PclBaselinePipeline() = default;
PclBaselinePipeline::PclBaselinePipeline(PclBaselinePipeline&&) noexcept = default;
PclBaselinePipeline& PclBaselinePipeline::operator=(PclBaselinePipeline&&) noexcept = default;

void PclBaselinePipeline::SetInput(const PointCloud& cloud) {
  impl_->cloud = ToPcl(cloud.points, cloud.organized() ? cloud.width : int(cloud.size()), cloud.organized() ? cloud.height : 1);
  impl_->sensor_origin = cloud.sensor_origin;
}

PclBaselineResult PclBaselinePipeline::Run() const {
  const PclBaselineParams& p = impl_->params;
  PclBaselineResult result;
  const auto t_start = std::chrono::steady_clock::now();

  // Crop (also drops NaNs).
  auto t0 = std::chrono::steady_clock::now();
  Cloud::Ptr cropped(new Cloud);
  if (p.crop.enabled) {
    pcl::CropBox<pcl::PointXYZ> crop;
    crop.setMin(Eigen::Vector4f(float(p.crop.min.x()), float(p.crop.min.y()), float(p.crop.min.z()), 1.f));
    crop.setMax(Eigen::Vector4f(float(p.crop.max.x()), float(p.crop.max.y()), float(p.crop.max.z()), 1.f));
    crop.setInputCloud(impl_->cloud);
    crop.filter(*cropped);
  } else {
    cropped = impl_->cloud;
  }
  result.crop_ms = MsSince(t0);

  // Voxel grid.
  t0 = std::chrono::steady_clock::now();
  Cloud::Ptr voxels(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(float(p.leaf_size), float(p.leaf_size), float(p.leaf_size));
  grid.setInputCloud(cropped);
  grid.filter(*voxels);
  result.voxel_ms = MsSince(t0);
  result.points.resize(voxels->size());
  for (std::size_t i = 0; i < voxels->size(); ++i) result.points[i] = voxels->points[i].getVector3fMap();

  // Plane.
  t0 = std::chrono::steady_clock::now();
  pcl::PointIndices inliers;
  Plane plane;
  const bool found = voxels->size() >= 3 && SegmentPlane(voxels, nullptr, p.plane, &plane, &inliers);
  result.plane_ms = MsSince(t0);
  if (!found || int(inliers.indices.size()) < 3) {
    result.total_ms = MsSince(t_start);
    return result;
  }
  result.plane = Orient(plane, p.plane, impl_->sensor_origin, voxels->points[inliers.indices[0]].getVector3fMap().cast<double>());
  result.plane_inliers = int(inliers.indices.size());
  result.found = true;

  // Everything off the plane and not below it.
  t0 = std::chrono::steady_clock::now();
  std::vector<bool> is_inlier(voxels->size(), false);
  for (int i : inliers.indices) is_inlier[i] = true;
  pcl::IndicesPtr rest(new pcl::Indices);
  const double below = std::max(p.plane.below_margin, p.plane.distance_threshold);
  for (std::size_t i = 0; i < voxels->size(); ++i)
    if (!is_inlier[i] && result.plane.SignedDistance(result.points[i].cast<double>()) >= -below) rest->push_back(int(i));
  result.extract_ms = MsSince(t0);

  // Euclidean clusters with a k-d tree.
  t0 = std::chrono::steady_clock::now();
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
  for (const auto& c : found_clusters) result.clusters.emplace_back(c.indices.begin(), c.indices.end());
  result.cluster_ms = MsSince(t0);

  // Boxes.
  t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < result.clusters.size(); ++k) {
    ObjectCluster c = FitObjectBoxes(result.points, result.clusters[k], result.plane, p.box);
    c.id = int(k) + 1;
    result.objects.push_back(c);
  }
  result.boxes_ms = MsSince(t0);
  result.total_ms = MsSince(t_start);
  return result;
}

}  // namespace vsrrt
