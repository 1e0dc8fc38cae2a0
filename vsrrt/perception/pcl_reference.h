#pragma once
// PCL's own algorithms behind plain-data functions (no PCL type in this header): SACSegmentation for
// the plane (the kPcl method and the oracle for our fast RANSAC), EuclideanClusterExtraction with a
// k-d tree (the kKdTree method and the oracle for organized clustering), and the straightforward PCL
// pipeline (crop, VoxelGrid, SACSegmentation, EuclideanClusterExtraction) as the benchmark baseline.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/perception/box_fitting.h"
#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

/// PCL SACSegmentation (RANSAC; SACMODEL_PERPENDICULAR_PLANE about expected_normal with
/// max_normal_angle_deg when constrained, else SACMODEL_PLANE; optimized coefficients; PCL's fixed
/// seed) on points[candidates]. Normal oriented as in FitPlaneRansac. `inliers` (optional) receives
/// the inlier indices into `points`.
PlaneFit FitPlanePcl(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& candidates,
                     const PlaneParams& params, const Vector3& sensor_origin = Vector3::Zero(),
                     std::vector<int>* inliers = nullptr);

/// PCL EuclideanClusterExtraction (k-d tree) on points[indices], in the canonical order of
/// CanonicalClusters; indices refer to `points`.
Clusters EuclideanClustersPcl(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices,
                              double tolerance, int min_size, int max_size);

/// Parameters of the baseline pipeline.
struct PclBaselineParams {
  CropParams crop;            ///< Applied with pcl::CropBox when enabled.
  double leaf_size = 0.005;   ///< VoxelGrid leaf [m].
  PlaneParams plane;          ///< distance_threshold, constraint, max_iterations, probability, below_margin.
  double tolerance = 0.02;    ///< EuclideanClusterExtraction tolerance [m].
  int min_size = 15;          ///< [voxels]
  int max_size = 1000000;     ///< [voxels]
  BoxParams box;              ///< The same box fitting as the shipped stage.
};

/// What the baseline found (indices refer to `points`, the voxel-grid cloud).
struct PclBaselineResult {
  bool found = false;
  Plane plane;
  int plane_inliers = 0;
  std::vector<Eigen::Vector3f> points;
  Clusters clusters;
  std::vector<ObjectCluster> objects;
  double crop_ms = 0, voxel_ms = 0, plane_ms = 0, extract_ms = 0, cluster_ms = 0, boxes_ms = 0, total_ms = 0;
};

/// The straightforward PCL pipeline on a prepared cloud (SetInput converts once, outside the timing).
class PclBaselinePipeline {
 public:
  explicit PclBaselinePipeline(PclBaselineParams params = {});
  ~PclBaselinePipeline();
  PclBaselinePipeline(PclBaselinePipeline&&) noexcept;
  PclBaselinePipeline& operator=(PclBaselinePipeline&&) noexcept;
  /// Copies the cloud into PCL's representation (kept for Run()).
  void SetInput(const PointCloud& cloud);
  /// crop -> VoxelGrid -> SACSegmentation -> ExtractIndices (+ below-plane removal) ->
  /// EuclideanClusterExtraction -> FitObjectBoxes.
  PclBaselineResult Run() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt
