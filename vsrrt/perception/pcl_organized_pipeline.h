#pragma once
// PCL's organized pipeline, as a PCL user with an organized 640x480 depth frame would build it: the
// benchmark baseline next to the voxel pipeline (pcl_reference.h). No PCL type in this header.
//
//   organized cloud in the camera's optical frame (z = depth, as the sensor gives it)
//   -> CropBox (kept organized: cropped points become NaN; the box in the parameters' frame W)
//   -> table plane, one of:
//        kMultiPlane:      IntegralImageNormalEstimation -> OrganizedMultiPlaneSegmentation, the largest
//                          region within the normal constraint (PCL's organized segmentation demo);
//        kSacRandomSample: RandomSample of the cropped points -> SACSegmentation (RANSAC) on the sample;
//   -> every point within distance_threshold of the plane is table, below it is dropped
//   -> OrganizedConnectedComponentSegmentation with EuclideanClusterComparator over the rest
//   -> clusters of [min_size, max_size] points -> the shipped stage's box fitting (in W).

#include <memory>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

/// How the organized pipeline finds the table plane.
enum class OrganizedPlaneMethod {
  kMultiPlane,       ///< IntegralImageNormalEstimation + OrganizedMultiPlaneSegmentation.
  kSacRandomSample,  ///< SACSegmentation (RANSAC) on a RandomSample of the cropped points.
};

/// How IntegralImageNormalEstimation computes normals (its NormalEstimationMethod).
enum class IntegralNormalMethod {
  kAverage3dGradient,  ///< AVERAGE_3D_GRADIENT (PCL's integral-image normal tutorial).
  kCovarianceMatrix,   ///< COVARIANCE_MATRIX (PCL's organized segmentation demo).
};

/// Parameters of the organized pipeline: the matched ones (crop in the parameters' frame W, which the
/// camera pose given to SetInput maps into; min_size in points) and its own.
struct PclOrganizedParams : PclMatchedParams {
  OrganizedPlaneMethod plane_method = OrganizedPlaneMethod::kMultiPlane;
  IntegralNormalMethod normal_method = IntegralNormalMethod::kAverage3dGradient;
  double max_depth_change_factor = 0.02;  ///< kMultiPlane: normals do not smooth across depth steps above this [m/m].
  double normal_smoothing_size = 10.0;    ///< kMultiPlane: integral-image window [px].
  double angular_threshold_deg = 2.0;     ///< kMultiPlane: neighbours in one plane region differ less [deg].
  int sample_size = 4000;                 ///< kSacRandomSample: points RANSAC runs on (the shipped RANSAC scores 4000).

  /// The matched parameters of `p` (PclMatchedParams::From), its plane.sample_size, and `method`.
  static PclOrganizedParams MatchedTo(const SegmentationParams& p, OrganizedPlaneMethod method);
};

/// PCL's organized pipeline (see the file comment). Not thread-safe; one per thread.
class PclOrganizedPipeline {
 public:
  explicit PclOrganizedPipeline(PclOrganizedParams params = {});
  ~PclOrganizedPipeline();
  PclOrganizedPipeline(PclOrganizedPipeline&&) noexcept;
  PclOrganizedPipeline& operator=(PclOrganizedPipeline&&) noexcept;

  /// Copies `cloud_C` (organized, in the camera's optical frame, NaN = no return) into PCL's
  /// representation, for Run(); X_WC is the camera in the parameters' frame (identity when the
  /// parameters are in the camera frame, e.g. the camera preset on recorded clouds).
  /// @throws vsrrt::Error when the cloud is not organized or X_WC is not a valid pose.
  void SetInput(const PointCloud& cloud_C, const Pose& X_WC = Pose::Identity());

  /// Runs the pipeline on the cloud of the last SetInput; the result is in the parameters' frame.
  PclBaselineResult Run() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// "multi_plane" or "sac_random_sample".
std::string to_string(OrganizedPlaneMethod method);

}  // namespace vsrrt
