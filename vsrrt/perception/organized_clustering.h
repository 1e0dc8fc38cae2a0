#pragma once
// Euclidean clustering of an organized cloud through its image structure: each point links to the
// nearest masked neighbour along its row and its column that lies within the 3D tolerance (looking
// past up to max_pixel_gap pixels of masked-out or far points), then connected components
// (union-find). Every link is a Euclidean-clustering link, so each cluster lies inside one cluster of
// PCL's EuclideanClusterExtraction on the same points; tests check that they also coincide.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vsrrt/perception/point_span.h"
#include "vsrrt/perception/segmentation_params.h"

namespace vsrrt {

/// Clusters as lists of point indices, ascending within a cluster, clusters by decreasing size (ties:
/// smallest first index), only those with min_size <= size <= max_size.
using Clusters = std::vector<std::vector<int>>;

/// Clusters the points with mask[i] != 0 of an organized width x height cloud (row-major).
/// Uses params.tolerance, min_size, max_size and max_pixel_gap.
/// @pre points.size() == mask.size() == width * height; masked points are finite.
Clusters ClusterOrganized(PointSpan points, int width, int height,
                          const std::vector<std::uint8_t>& mask, const ClusterParams& params);

/// ClusterOrganized with scratch buffers kept between calls (no per-frame allocation of the
/// per-pixel arrays). Not thread-safe.
class OrganizedClusterer {
 public:
  /// As ClusterOrganized; `masked` (optional) lists the indices with mask[i] != 0 in increasing
  /// order, so only they are visited.
  Clusters Cluster(PointSpan points, int width, int height,
                   const std::vector<std::uint8_t>& mask, const ClusterParams& params,
                   const std::vector<int>* masked = nullptr);

 private:
  std::vector<int> parent_, slot_, masked_;
};

/// Puts clusters in the canonical order (decreasing size, then smallest first index) and drops those
/// outside [min_size, max_size]; sorts the indices inside each.
Clusters CanonicalClusters(Clusters clusters, int min_size, int max_size);

}  // namespace vsrrt
