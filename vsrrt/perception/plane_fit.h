#pragma once
// The dominant plane of a cloud: our fast RANSAC (hypotheses scored on a stratified subsample, then
// least-squares refits), optionally constrained to a direction, and a least-squares fit. PCL's
// SACSegmentation is the reference (pcl_reference.h) and the kPcl method.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/common/geometry.h"
#include "vsrrt/perception/point_span.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

/// The plane {p : normal . p + offset = 0} in the cloud's frame; normal is unit and points "up"
/// (towards expected_normal when constrained, else towards the sensor).
struct Plane {
  Vector3 normal = Vector3::UnitZ();
  double offset = 0;  ///< [m]
  /// Signed distance [m] of p above the plane (positive on the normal's side).
  double SignedDistance(const Vector3& p) const { return normal.dot(p) + offset; }
  /// The foot of p on the plane.
  Vector3 Project(const Vector3& p) const { return p - SignedDistance(p) * normal; }
};

/// Result of a plane fit.
struct PlaneFit {
  bool found = false;    ///< A plane with at least min_inliers inliers satisfying the normal constraint.
  Plane plane;
  int num_inliers = 0;   ///< Candidates within distance_threshold of `plane`.
  int iterations = 0;    ///< RANSAC hypotheses scored.
};

/// RANSAC for the dominant plane among points[candidates[i]] (all finite), our fast method: each
/// hypothesis (3 random points; rejected when the constraint fails) is scored on a stratified
/// subsample of params.sample_size candidates; the best is refit by least squares on its subsample
/// inliers (params.refine_iterations times); inliers are then counted over all candidates.
/// Deterministic for params.seed. `sensor_origin` orients the normal when unconstrained.
PlaneFit FitPlaneRansac(PointSpan points, const std::vector<int>& candidates,
                        const PlaneParams& params, const Vector3& sensor_origin = Vector3::Zero());

/// Least-squares plane (smallest principal axis of the covariance) of points[indices]; normal sign
/// chosen with `up` (n . up >= 0). @pre at least 3 non-collinear points.
Plane FitPlaneLeastSquares(PointSpan points, const std::vector<int>& indices,
                           const Vector3& up);

/// Angle [deg] between two directions, in [0, 180].
double AngleBetweenDeg(const Vector3& a, const Vector3& b);

/// Orients a plane: flips it when `up` . normal < 0.
Plane OrientPlane(Plane plane, const Vector3& up);

}  // namespace vsrrt
