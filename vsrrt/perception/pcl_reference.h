#pragma once
// PCL's own algorithms behind plain-data functions (no PCL type in this header): SACSegmentation for
// the plane (the kPcl method, the paper's method and the oracle for our fast RANSAC),
// EuclideanClusterExtraction with a k-d tree (kKdTree, the paper's method and the oracle for organized
// clustering), and the straightforward PCL pipeline (crop, VoxelGrid, SACSegmentation,
// EuclideanClusterExtraction) as one benchmark baseline; pcl_organized_pipeline.h holds the other.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/perception/box_fitting.h"
#include "vsrrt/perception/organized_clustering.h"
#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/perception/segmenter.h"

namespace vsrrt {

/// PCL SACSegmentation (RANSAC; SACMODEL_PERPENDICULAR_PLANE about expected_normal with
/// max_normal_angle_deg when constrained, else SACMODEL_PLANE; optimized coefficients; PCL's fixed
/// seed) on points[candidates]. Normal oriented as in FitPlaneRansac. `inliers` (optional) receives
/// the inlier indices into `points`.
PlaneFit FitPlanePcl(PointSpan points, const std::vector<int>& candidates,
                     const PlaneParams& params, const Vector3& sensor_origin = Vector3::Zero(),
                     std::vector<int>* inliers = nullptr);

/// PCL EuclideanClusterExtraction (k-d tree) on points[indices], in the canonical order of
/// CanonicalClusters; indices refer to `points`.
Clusters EuclideanClustersPcl(PointSpan points, const std::vector<int>& indices,
                              double tolerance, int min_size, int max_size);

/// What a PCL baseline pipeline found and how long each step took. `segmentation` has the Segmenter's
/// shape (labels and cluster per INPUT point, table plane and box, objects, obstacles, in the parameters'
/// frame), so ScoreSegmentation scores a baseline as it scores the shipped stage; its status is kNoPlane
/// (or kEmptyCloud) when the pipeline found no table. Times [ms, wall]: steps a pipeline lacks stay 0.
struct PclBaselineResult {
  SegmentationResult segmentation;
  int num_voxels = 0;  ///< Voxel pipeline: points after the VoxelGrid.
  double crop_ms = 0, voxel_ms = 0, normals_ms = 0, plane_ms = 0, extract_ms = 0, cluster_ms = 0, boxes_ms = 0,
         total_ms = 0;
};

/// What every PCL baseline shares with the shipped stage's parameters ("matched parameters").
struct PclMatchedParams {
  CropParams crop;            ///< Applied with pcl::CropBox when enabled.
  PlaneParams plane;          ///< distance_threshold, constraint, max_iterations, probability, min_inliers, below_margin, seed.
  TableParams table;          ///< The table box, as the shipped stage.
  double tolerance = 0.02;    ///< Cluster tolerance [m].
  int min_size = 50;          ///< Smaller clusters are dropped (the voxel pipeline counts voxels).
  int max_size = 1000000;     ///< Larger clusters are dropped.
  BoxParams box;              ///< The same box fitting as the shipped stage.

  /// The crop, plane, table, cluster tolerance, minimum / maximum cluster size and box parameters of `p`.
  static PclMatchedParams From(const SegmentationParams& p);
};

/// Parameters of the voxel pipeline.
struct PclVoxelParams : PclMatchedParams {
  double leaf_size = 0.005;   ///< VoxelGrid leaf [m].

  /// The matched parameters of `p` (PclMatchedParams::From), the default leaf.
  static PclVoxelParams MatchedTo(const SegmentationParams& p);
};

/// The straightforward PCL pipeline on an unorganized view: CropBox -> VoxelGrid -> SACSegmentation ->
/// below-plane removal -> EuclideanClusterExtraction (k-d tree) -> FitObjectBoxes; each input point
/// takes the label of its voxel. SetInput converts the cloud once, outside the timing.
class PclVoxelPipeline {
 public:
  explicit PclVoxelPipeline(PclVoxelParams params = {});
  ~PclVoxelPipeline();
  PclVoxelPipeline(PclVoxelPipeline&&) noexcept;
  PclVoxelPipeline& operator=(PclVoxelPipeline&&) noexcept;
  /// Copies the cloud (any frame; the parameters are in it) into PCL's representation, for Run().
  void SetInput(const PointCloud& cloud);
  /// Runs the pipeline on the cloud of the last SetInput (an empty cloud before any).
  PclBaselineResult Run() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt
