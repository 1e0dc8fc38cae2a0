#pragma once
// Internal to vsrrt/perception's PCL translation units (pcl_reference.cc, pcl_organized_pipeline.cc):
// the one SACSegmentation set-up for a table plane. PCL types are allowed here, nowhere else.

#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "vsrrt/perception/plane_fit.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt::internal {

/// PCL SACSegmentation (RANSAC, optimized coefficients; SACMODEL_PERPENDICULAR_PLANE about
/// params.expected_normal within max_normal_angle_deg when constrained, else SACMODEL_PLANE) on `cloud`
/// (all points, or `indices`). `plane` is not oriented. False when PCL finds no plane.
bool SegmentPlane(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::IndicesPtr& indices,
                  const PlaneParams& params, Plane* plane, pcl::PointIndices* inliers);

}  // namespace vsrrt::internal
