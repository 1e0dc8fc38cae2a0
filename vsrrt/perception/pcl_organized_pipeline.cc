// PCL's organized pipeline (one of the translation units that include PCL's algorithms).
#include "vsrrt/perception/pcl_organized_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/common/point_tests.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/random_sample.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/organized_connected_component_segmentation.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/perception/internal/pcl_sac_plane.h"

namespace vsrrt {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Clock = std::chrono::steady_clock;


// The label the comparator joins: EuclideanClusterComparator (PCL 1.13) links two points only when
// both labels are in its "exclude" set, so the set holds the label of the points to cluster.
constexpr std::uint32_t kClusterLabel = 1;

// A plane n.p + d = 0 in the camera frame C, as coefficients (unit n).
struct PlaneC {
  Eigen::Vector3f n = Eigen::Vector3f::UnitZ();
  float d = 0;
  int inliers = 0;
};

// The table among OrganizedMultiPlaneSegmentation's regions: the largest one whose normal (in W) lies
// within the cone around the expected normal when constrained, else the largest.
std::optional<PlaneC> PickRegion(const std::vector<pcl::ModelCoefficients>& models,
                                 const std::vector<pcl::PointIndices>& inliers, const PlaneParams& params,
                                 const Eigen::Matrix3f& R_WC) {
  std::optional<PlaneC> best;
  const Eigen::Vector3f up = params.expected_normal.normalized().cast<float>();
  const float cos_max = float(std::cos(params.max_normal_angle_deg * M_PI / 180.0));
  for (std::size_t k = 0; k < models.size(); ++k) {
    if (models[k].values.size() != 4) continue;
    const Eigen::Vector3f n(models[k].values[0], models[k].values[1], models[k].values[2]);
    if (params.constrain_normal && std::abs(up.dot(R_WC * n.normalized())) < cos_max) continue;
    const int count = int(inliers[k].indices.size());
    if (best && best->inliers >= count) continue;
    best = PlaneC{n.normalized(), models[k].values[3] / n.norm(), count};
  }
  return best;
}

// The camera-frame plane in W, oriented as the shipped stage orients it: towards the expected normal
// when constrained, else towards the sensor.
Plane InWorld(const PlaneC& plane_C, const Pose& X_WC, const PlaneParams& params) {
  const Vector3 n_W = X_WC.linear() * plane_C.n.cast<double>();
  const Plane p_W{n_W, double(plane_C.d) - n_W.dot(X_WC.translation())};
  const Vector3 on_plane = X_WC * Vector3(-plane_C.d * plane_C.n.cast<double>());
  return params.constrain_normal ? OrientPlane(p_W, params.expected_normal)
                                 : OrientPlane(p_W, X_WC.translation() - on_plane);
}

}  // namespace

std::string to_string(OrganizedPlaneMethod method) {
  return method == OrganizedPlaneMethod::kMultiPlane ? "multi_plane" : "sac_random_sample";
}

PclOrganizedParams PclOrganizedParams::MatchedTo(const SegmentationParams& p, OrganizedPlaneMethod method) {
  PclOrganizedParams b;
  static_cast<PclMatchedParams&>(b) = PclMatchedParams::From(p);
  b.plane_method = method;
  b.sample_size = p.plane.sample_size;
  return b;
}

struct PclOrganizedPipeline::Impl {
  PclOrganizedParams params;
  Cloud::Ptr cloud_C{new Cloud};
  Pose X_WC = Pose::Identity();

  // The steps of Run(), each timed by the caller.
  Cloud::Ptr Crop() const;
  std::optional<PlaneC> MultiPlane(const Cloud::ConstPtr& cropped, double* normals_ms) const;
  std::optional<PlaneC> SacOnSample(const Cloud::ConstPtr& cropped) const;
  std::vector<pcl::PointIndices> Components(const Cloud::ConstPtr& cropped,
                                            const pcl::PointCloud<pcl::Label>::Ptr& labels) const;
  // Labels every point against the plane (in W, as the shipped stage): table band, below, or (label
  // kClusterLabel in `labels`) to cluster; returns the table points.
  std::vector<int> SplitAtPlane(const Cloud& cropped, const std::optional<Plane>& plane,
                                pcl::PointCloud<pcl::Label>& labels, SegmentationResult& seg) const;
  // The table box and one box per cluster, their points mapped to W first.
  void FitBoxes(const Cloud& cropped, const Plane& plane, const std::vector<int>& table, const Clusters& clusters,
                SegmentationResult& seg) const;
};

PclOrganizedPipeline::PclOrganizedPipeline(PclOrganizedParams params) : impl_(std::make_unique<Impl>()) {
  impl_->params = std::move(params);
}
PclOrganizedPipeline::~PclOrganizedPipeline() = default;
PclOrganizedPipeline::PclOrganizedPipeline(PclOrganizedPipeline&&) noexcept = default;
PclOrganizedPipeline& PclOrganizedPipeline::operator=(PclOrganizedPipeline&&) noexcept = default;

void PclOrganizedPipeline::SetInput(const PointCloud& cloud_C, const Pose& X_WC) {
  if (!cloud_C.organized())
    Throw("PclOrganizedPipeline: the cloud must be organized, got {} x {} for {} points", cloud_C.width,
          cloud_C.height, cloud_C.size());
  if (!IsValidPose(X_WC)) Throw("PclOrganizedPipeline: X_WC is not a valid pose: {}", ToString(X_WC));
  Cloud::Ptr cloud(new Cloud);
  cloud->resize(cloud_C.size());
  for (std::size_t i = 0; i < cloud_C.size(); ++i) (*cloud)[i].getVector3fMap() = cloud_C.points[i];
  cloud->width = std::uint32_t(cloud_C.width);
  cloud->height = std::uint32_t(cloud_C.height);
  cloud->is_dense = false;
  impl_->cloud_C = cloud;
  impl_->X_WC = X_WC;
}

Cloud::Ptr PclOrganizedPipeline::Impl::Crop() const {
  if (!params.crop.enabled) return cloud_C;
  Cloud::Ptr cropped(new Cloud);
  pcl::CropBox<pcl::PointXYZ> crop(/*extract_removed_indices=*/true);  // as keeping it organized needs
  crop.setMin(params.crop.min.cast<float>().homogeneous());
  crop.setMax(params.crop.max.cast<float>().homogeneous());
  crop.setTransform(Eigen::Affine3f(X_WC.cast<float>().matrix()));  // points go to W before the box test
  crop.setKeepOrganized(true);
  crop.setInputCloud(cloud_C);
  crop.filter(*cropped);
  return cropped;
}

std::optional<PlaneC> PclOrganizedPipeline::Impl::MultiPlane(const Cloud::ConstPtr& cropped, double* normals_ms) const {
  const auto t0 = Clock::now();
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(params.normal_method == IntegralNormalMethod::kCovarianceMatrix
                                   ? ne.COVARIANCE_MATRIX
                                   : ne.AVERAGE_3D_GRADIENT);
  ne.setMaxDepthChangeFactor(float(params.max_depth_change_factor));
  ne.setNormalSmoothingSize(float(params.normal_smoothing_size));
  ne.setInputCloud(cropped);
  ne.compute(*normals);
  *normals_ms = MsSince(t0);

  pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> mps;
  mps.setMinInliers(unsigned(params.plane.min_inliers));
  mps.setAngularThreshold(params.angular_threshold_deg * M_PI / 180.0);
  mps.setDistanceThreshold(params.plane.distance_threshold);
  mps.setInputNormals(normals);
  mps.setInputCloud(cropped);
  std::vector<pcl::ModelCoefficients> models;
  std::vector<pcl::PointIndices> inliers;
  mps.segment(models, inliers);
  return PickRegion(models, inliers, params.plane, X_WC.linear().cast<float>());
}

std::optional<PlaneC> PclOrganizedPipeline::Impl::SacOnSample(const Cloud::ConstPtr& cropped) const {
  const PlaneParams& P = params.plane;
  pcl::IndicesPtr finite(new pcl::Indices);
  for (std::size_t i = 0; i < cropped->size(); ++i)
    if (pcl::isFinite((*cropped)[i])) finite->push_back(int(i));
  if (finite->size() < 3) return std::nullopt;
  pcl::RandomSample<pcl::PointXYZ> sample;
  sample.setInputCloud(cropped);
  sample.setIndices(finite);
  sample.setSample(unsigned(params.sample_size));
  sample.setSeed(unsigned(P.seed));
  pcl::IndicesPtr sampled(new pcl::Indices);
  sample.filter(*sampled);

  // SACSegmentation on the sample, the constraint's axis in the camera frame.
  PlaneParams in_camera = P;
  in_camera.expected_normal = X_WC.linear().transpose() * P.expected_normal;
  Plane plane;
  pcl::PointIndices inliers;
  if (!internal::SegmentPlane(cropped, sampled, in_camera, &plane, &inliers)) return std::nullopt;
  return PlaneC{plane.normal.cast<float>(), float(plane.offset), int(inliers.indices.size())};
}

std::vector<pcl::PointIndices> PclOrganizedPipeline::Impl::Components(
    const Cloud::ConstPtr& cropped, const pcl::PointCloud<pcl::Label>::Ptr& labels) const {
  pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>::Ptr comparator(
      new pcl::EuclideanClusterComparator<pcl::PointXYZ, pcl::Label>);
  comparator->setInputCloud(cropped);
  comparator->setLabels(labels);
  comparator->setExcludeLabels(std::make_shared<std::set<std::uint32_t>>(std::set<std::uint32_t>{kClusterLabel}));
  comparator->setDistanceThreshold(float(params.tolerance), /*depth_dependent=*/false);
  pcl::OrganizedConnectedComponentSegmentation<pcl::PointXYZ, pcl::Label> segmentation(comparator);
  segmentation.setInputCloud(cropped);
  pcl::PointCloud<pcl::Label> components;
  std::vector<pcl::PointIndices> indices;
  segmentation.segment(components, indices);
  return indices;
}

std::vector<int> PclOrganizedPipeline::Impl::SplitAtPlane(const Cloud& cropped, const std::optional<Plane>& plane,
                                                          pcl::PointCloud<pcl::Label>& labels,
                                                          SegmentationResult& seg) const {
  const std::size_t n = cloud_C->size();
  labels.resize(n);
  labels.width = cloud_C->width;
  labels.height = cloud_C->height;
  std::vector<int> table;
  const Eigen::Matrix3f R_WC = X_WC.linear().cast<float>();
  const Eigen::Vector3f t_WC = X_WC.translation().cast<float>();
  const float thr = float(params.plane.distance_threshold);
  const float below = -std::max(thr, float(params.plane.below_margin));
  for (std::size_t i = 0; i < n; ++i) {
    labels[i].label = 0;
    if (!pcl::isFinite((*cloud_C)[i])) continue;
    ++seg.num_finite;
    if (!pcl::isFinite(cropped[i])) {
      seg.labels[i] = PointLabel::kCropped;
      continue;
    }
    ++seg.num_in_crop;
    if (!plane) {
      seg.labels[i] = PointLabel::kNoise;
      continue;
    }
    const float d = float(plane->normal.cast<float>().dot(R_WC * cropped[i].getVector3fMap() + t_WC) + plane->offset);
    if (std::abs(d) < thr) {
      seg.labels[i] = PointLabel::kTable;
      table.push_back(int(i));
    } else if (d < below) {
      seg.labels[i] = PointLabel::kBelowTable;
    } else {
      seg.labels[i] = PointLabel::kNoise;  // until a kept cluster takes it
      labels[i].label = kClusterLabel;
    }
  }
  return table;
}

void PclOrganizedPipeline::Impl::FitBoxes(const Cloud& cropped, const Plane& plane, const std::vector<int>& table,
                                          const Clusters& clusters, SegmentationResult& seg) const {
  // Compact world points: [table | clusters].
  const Eigen::Matrix3f R_WC = X_WC.linear().cast<float>();
  const Eigen::Vector3f t_WC = X_WC.translation().cast<float>();
  std::vector<Eigen::Vector3f> points_W;
  std::vector<int> table_W;
  Clusters clusters_W(clusters.size());
  auto to_world = [&](int i) {
    points_W.push_back(R_WC * cropped[i].getVector3fMap() + t_WC);
    return int(points_W.size()) - 1;
  };
  for (int i : table) table_W.push_back(to_world(i));
  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) clusters_W[k].push_back(to_world(i));
  seg.table_plane = plane;
  seg.table_box = FitTableBox(points_W, table_W, plane, params.table, params.box.hull_bin);
  seg.objects = FitObjects(points_W, clusters_W, plane, params.box);
  seg.obstacles = MakeObstacles(seg.table_box, seg.objects, params.box.obstacle);
}

PclBaselineResult PclOrganizedPipeline::Run() const {
  const Impl& I = *impl_;
  const PclOrganizedParams& p = I.params;
  PclBaselineResult result;
  SegmentationResult& seg = result.segmentation;
  const std::size_t n = I.cloud_C->size();
  seg.num_points = int(n);
  seg.labels.assign(n, PointLabel::kInvalid);
  seg.cluster.assign(n, -1);
  const auto t_start = Clock::now();

  // Crop, kept organized; nothing to segment without a finite point.
  auto t0 = Clock::now();
  const Cloud::Ptr cropped = I.Crop();
  const bool any = std::any_of(cropped->begin(), cropped->end(), [](const pcl::PointXYZ& q) { return pcl::isFinite(q); });
  result.crop_ms = MsSince(t0);
  if (!any) {
    for (std::size_t i = 0; i < n; ++i)
      if (pcl::isFinite((*I.cloud_C)[i])) {
        seg.labels[i] = PointLabel::kCropped;
        ++seg.num_finite;
      }
    seg.status = seg.num_finite == 0 ? SegmentationStatus::kEmptyCloud : SegmentationStatus::kAllCropped;
    seg.message = "the PCL organized pipeline has no finite point to segment";
    result.total_ms = MsSince(t_start);
    return result;
  }

  // The table plane, in C.
  t0 = Clock::now();
  const std::optional<PlaneC> plane_C = p.plane_method == OrganizedPlaneMethod::kMultiPlane
                                            ? I.MultiPlane(cropped, &result.normals_ms)
                                            : I.SacOnSample(cropped);
  result.plane_ms = MsSince(t0) - result.normals_ms;

  // Every point against the plane (in W, as the shipped stage): table band, below, or to cluster.
  t0 = Clock::now();
  const std::optional<Plane> plane = plane_C ? std::optional<Plane>(InWorld(*plane_C, I.X_WC, p.plane)) : std::nullopt;
  pcl::PointCloud<pcl::Label>::Ptr labels(new pcl::PointCloud<pcl::Label>);
  const std::vector<int> table = I.SplitAtPlane(*cropped, plane, *labels, seg);
  seg.table_inliers = int(table.size());
  result.extract_ms = MsSince(t0);
  if (!plane || seg.table_inliers < p.plane.min_inliers) {
    seg.status = seg.num_finite == 0 ? SegmentationStatus::kEmptyCloud : SegmentationStatus::kNoPlane;
    seg.message = fmt::format("the PCL organized pipeline ({}) found no plane with {} inliers",
                              to_string(p.plane_method), p.plane.min_inliers);
    result.total_ms = MsSince(t_start);
    return result;
  }

  // Connected components of the points above the table, in image space.
  t0 = Clock::now();
  Clusters clusters;
  for (const pcl::PointIndices& c : I.Components(cropped, labels)) {
    const int size = int(c.indices.size());
    if (size < p.min_size || size > p.max_size || (*labels)[c.indices[0]].label != kClusterLabel) continue;
    clusters.emplace_back(c.indices.begin(), c.indices.end());
  }
  clusters = CanonicalClusters(std::move(clusters), p.min_size, p.max_size);
  result.cluster_ms = MsSince(t0);

  // Boxes in W.
  t0 = Clock::now();
  I.FitBoxes(*cropped, *plane, table, clusters, seg);
  result.boxes_ms = MsSince(t0);
  result.total_ms = MsSince(t_start);

  for (std::size_t k = 0; k < clusters.size(); ++k)
    for (int i : clusters[k]) {
      seg.labels[i] = PointLabel::kObject;
      seg.cluster[i] = int(k);
    }
  return result;
}

}  // namespace vsrrt
