#include "vsrrt/perception/organized_clustering.h"

#include <algorithm>

namespace vsrrt {
namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

void Unite(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  if (a == b) return;
  if (a < b)
    parent[b] = a;
  else
    parent[a] = b;
}

}  // namespace

Clusters CanonicalClusters(Clusters clusters, int min_size, int max_size) {
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(),
                                [&](const std::vector<int>& c) { return int(c.size()) < min_size || int(c.size()) > max_size; }),
                 clusters.end());
  for (auto& c : clusters) std::sort(c.begin(), c.end());
  std::sort(clusters.begin(), clusters.end(), [](const std::vector<int>& a, const std::vector<int>& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return clusters;
}

Clusters ClusterOrganized(PointSpan points, int width, int height,
                          const std::vector<std::uint8_t>& mask, const ClusterParams& params) {
  OrganizedClusterer clusterer;
  return clusterer.Cluster(points, width, height, mask, params);
}

Clusters OrganizedClusterer::Cluster(PointSpan points, int width, int height,
                                     const std::vector<std::uint8_t>& mask, const ClusterParams& params,
                                     const std::vector<int>* masked) {
  const int n = width * height;
  if (!masked) {
    masked_.clear();
    for (int i = 0; i < n; ++i)
      if (mask[i]) masked_.push_back(i);
    masked = &masked_;
  }
  const float tol2 = float(params.tolerance * params.tolerance);
  const int gap = params.max_pixel_gap;
  std::vector<int>& parent = parent_;
  std::vector<int>& slot = slot_;
  if (int(parent.size()) < n) parent.resize(n);
  if (int(slot.size()) < n) slot.resize(n);
  for (int i : *masked) parent[i] = i;  // only masked entries are ever read

  // Links along rows and columns: the first masked neighbour within the tolerance, looking up to `gap` pixels ahead.
  for (int i : *masked) {
    const int v = i / width, u = i - v * width;
    const Eigen::Vector3f& p = points[i];
    const int u_end = std::min(width - 1, u + gap);
    for (int j = i + 1; j <= i + (u_end - u); ++j) {
      if (mask[j] && (points[j] - p).squaredNorm() < tol2) {
        Unite(parent, i, j);
        break;
      }
    }
    const int v_end = std::min(height - 1, v + gap);
    for (int j = i + width; j <= v_end * width + u; j += width) {
      if (mask[j] && (points[j] - p).squaredNorm() < tol2) {
        Unite(parent, i, j);
        break;
      }
    }
  }

  // Components: flatten to roots and count in the root's slot (roots are the smallest index of
  // their component, so they are met first in increasing order).
  for (int i : *masked) {
    const int r = parent[i] = Find(parent, i);
    if (r == i) slot[i] = 0;
    ++slot[r];
  }
  // slot[root] becomes -1 - k for kept cluster k, 0 for dropped components.
  Clusters clusters;
  for (int i : *masked) {
    if (parent[i] != i) continue;
    const int count = slot[i];
    if (count < params.min_size || count > params.max_size) {
      slot[i] = 0;
      continue;
    }
    slot[i] = -1 - int(clusters.size());
    clusters.emplace_back();
    clusters.back().reserve(count);
  }
  for (int i : *masked) {
    const int s = slot[parent[i]];
    if (s < 0) clusters[-1 - s].push_back(i);
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace vsrrt
