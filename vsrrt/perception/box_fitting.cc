#include "vsrrt/perception/box_fitting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "vsrrt/perception/internal/plane_projection_kernel.h"

namespace vsrrt {
namespace {

// A cluster's points in a plane frame P: x, y along the plane (and h, the height above it, when asked); a, b
// along the footprint's axes, when Footprint is asked for them. Reused between calls (a table has 10^5 points;
// no allocation per frame).
struct PlaneCoordinates {
  std::vector<float> x, y, h, a, b;
  std::size_t size() const { return x.size(); }
};

// p_P = R_PF (p - t_F) of points[indices]: rows 0, 1 (and 2 into h when `with_height`).
PlaneCoordinates& ToPlaneFrame(PointSpan points, const std::vector<int>& indices, const Eigen::Matrix3f& R_PF,
                               const Eigen::Vector3f& t_F, bool with_height) {
  thread_local PlaneCoordinates c;
  const std::size_t n = indices.size();
  c.x.resize(n);
  c.y.resize(n);
  c.h.resize(with_height ? n : 0);
  float dirs[3][3], offsets[3];
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) dirs[r][k] = R_PF(r, k);
    offsets[r] = R_PF.row(r).dot(t_F);
  }
  float* out[3] = {c.x.data(), c.y.data(), c.h.data()};
  internal::ProjectPoints(reinterpret_cast<const float*>(points.data()), indices.data(), n, with_height ? 3 : 2,
                          dirs, offsets, out);
  return c;
}

// Footprint rectangle of 2-D points (plane frame): orientation from the hull of per-bucket extremes (within
// `bin` of the hull; buckets along x over all points) of an even subsample, extents exact over all points.
// With `along_axes`, c.a and c.b get every point's coordinates along the rectangle's axes (the extents' pass).
Rectangle2 Footprint(PlaneCoordinates& c, double bin, bool along_axes) {
  const std::size_t n = c.size();
  // The orientation comes from at most kMaxHullPoints evenly strided points (a big table has 10^5).
  constexpr std::size_t kMaxHullPoints = 16384;
  const std::size_t stride = std::max<std::size_t>(1, n / kMaxHullPoints);
  float xmin, xmax;  // the buckets span all of x
  internal::MinMaxOf(c.x.data(), n, &xmin, &xmax);
  const std::size_t nb = std::size_t(std::max(1.0, std::min(double(n), std::floor((xmax - xmin) / bin) + 1)));
  const float scale = float(double(nb) / std::max(1e-9, double(xmax - xmin) * (1 + 1e-6)));
  std::vector<Eigen::Vector2f> lo(nb, Eigen::Vector2f(0, std::numeric_limits<float>::infinity()));
  std::vector<Eigen::Vector2f> hi(nb, Eigen::Vector2f(0, -std::numeric_limits<float>::infinity()));
  for (std::size_t k = 0; k < n; k += stride) {
    const float x = c.x[k], y = c.y[k];
    const std::size_t b = std::min(nb - 1, std::size_t((x - xmin) * scale));
    if (y < lo[b].y()) lo[b] = {x, y};
    if (y > hi[b].y()) hi[b] = {x, y};
  }
  std::vector<Eigen::Vector2d> candidates;
  candidates.reserve(2 * nb);
  for (std::size_t b = 0; b < nb; ++b) {
    if (!std::isfinite(lo[b].y())) continue;
    candidates.push_back(lo[b].cast<double>());
    if (hi[b] != lo[b]) candidates.push_back(hi[b].cast<double>());
  }
  Rectangle2 rect = MinAreaRectangle(ConvexHull2(std::move(candidates)));
  const Eigen::Vector2d u = rect.axis, w(-u.y(), u.x());
  c.a.resize(along_axes ? n : 0);
  c.b.resize(along_axes ? n : 0);
  const internal::Extents2 e = internal::ExtentsAlong(c.x.data(), c.y.data(), n, float(u.x()), float(u.y()),
                                                      along_axes ? c.a.data() : nullptr,
                                                      along_axes ? c.b.data() : nullptr);
  rect.size = {double(e.umax) - e.umin, double(e.wmax) - e.wmin};
  rect.center = u * (double(e.umin) + e.umax) / 2 + w * (double(e.wmin) + e.wmax) / 2;
  return rect;
}

// The k-th smallest (0-based; with kLargest the k-th largest) of v[0, n), k < n: a heap of the k + 1 most extreme
// seen, its least extreme in front; a block whose most extreme value would not enter is skipped whole (k is
// small, a trim fraction of the points, so after the first blocks almost every block is).
template <bool kLargest>
float KthExtreme(const float* v, std::size_t n, std::size_t k) {
  const auto before = [](float a, float b) { return kLargest ? a > b : a < b; };
  std::vector<float> heap;
  heap.reserve(k + 1);
  constexpr std::size_t kBlock = 64;
  for (std::size_t s = 0; s < n; s += kBlock) {
    const std::size_t e = std::min(n, s + kBlock);
    if (heap.size() == k + 1) {
      float lo, hi;
      internal::MinMaxOf(v + s, e - s, &lo, &hi);
      if (!before(kLargest ? hi : lo, heap.front())) continue;
    }
    for (std::size_t i = s; i < e; ++i) {
      if (heap.size() < k + 1) {
        heap.push_back(v[i]);
        std::push_heap(heap.begin(), heap.end(), before);
      } else if (before(v[i], heap.front())) {
        std::pop_heap(heap.begin(), heap.end(), before);
        heap.back() = v[i];
        std::push_heap(heap.begin(), heap.end(), before);
      }
    }
  }
  return heap.front();
}

// The box over a footprint rectangle between heights [bottom, top] above the plane.
OrientedBox BoxOnPlane(const Pose& X_FP, const Rectangle2& rect, double bottom, double top) {
  OrientedBox box;
  const Eigen::Matrix3d R_FP = X_FP.linear();
  const Vector3 ex = R_FP * Vector3(rect.axis.x(), rect.axis.y(), 0);
  const Vector3 ez = R_FP.col(2);
  box.X_FB.linear() << ex, ez.cross(ex), ez;
  box.X_FB.translation() = X_FP * Vector3(rect.center.x(), rect.center.y(), (bottom + top) / 2);
  box.size = Vector3(rect.size.x(), rect.size.y(), top - bottom);
  return box;
}

}  // namespace

Pose PlaneFrame(const Plane& plane) {
  const Vector3 n = plane.normal.normalized();
  const Vector3 ref = std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  const Vector3 ex = (ref - ref.dot(n) * n).normalized();
  Pose X;
  X.linear() << ex, n.cross(ex), n;
  X.translation() = -plane.offset * n;
  return X;
}

ObjectCluster FitObjectBoxes(PointSpan points, const std::vector<int>& indices,
                             const Plane& table, const BoxParams& params) {
  ObjectCluster c;
  c.num_points = int(indices.size());
  const Pose X_FP = PlaneFrame(table);
  const Eigen::Matrix3f R_PF = X_FP.linear().transpose().cast<float>();
  const Eigen::Vector3f t_F = X_FP.translation().cast<float>();
  const Eigen::Vector3f n = R_PF.row(2).transpose();
  PlaneCoordinates& P = ToPlaneFrame(points, indices, R_PF, t_F, /*with_height=*/true);
  float hmin = std::numeric_limits<float>::infinity(), hmax = -hmin;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(hmin), hi = Eigen::Vector3f::Constant(-hmin);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector3f& p = points[indices[k]];
    const float h = P.h[k];
    hmin = std::min(hmin, h);
    hmax = std::max(hmax, h);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    if (params.extend_to_table) {
      const Eigen::Vector3f foot = p - h * n;
      lo = lo.cwiseMin(foot);
      hi = hi.cwiseMax(foot);
    }
    sum += p.cast<double>();
  }
  c.centroid = sum / double(indices.size());
  c.height = hmax;
  const double bottom = params.extend_to_table ? std::min(0.0, double(hmin)) : double(hmin);

  // Exact footprint, then the robust one: quantiles trim_fraction and 1 - trim_fraction of the
  // points along the rectangle's axes and of their heights.
  const std::size_t m = indices.size();
  const std::size_t k_lo = std::size_t(params.trim_fraction * double(m));
  const bool trim = k_lo > 0 && 2 * k_lo < m;
  const Rectangle2 exact = Footprint(P, params.hull_bin, /*along_axes=*/trim);
  const Eigen::Vector2d u = exact.axis, w(-u.y(), u.x());
  double e_u0 = exact.center.dot(u) - exact.size.x() / 2, e_u1 = e_u0 + exact.size.x();
  double e_w0 = exact.center.dot(w) - exact.size.y() / 2, e_w1 = e_w0 + exact.size.y();
  double r_u0 = e_u0, r_u1 = e_u1, r_w0 = e_w0, r_w1 = e_w1, r_top = hmax;
  if (trim) {
    // The k_lo-th smallest and largest along each axis and the k_lo-th largest height.
    r_u0 = KthExtreme<false>(P.a.data(), m, k_lo);
    r_u1 = KthExtreme<true>(P.a.data(), m, k_lo);
    r_w0 = KthExtreme<false>(P.b.data(), m, k_lo);
    r_w1 = KthExtreme<true>(P.b.data(), m, k_lo);
    r_top = std::max(bottom, double(KthExtreme<true>(P.h.data(), m, k_lo)));
  }
  auto rectangle = [&](double u0, double u1, double w0, double w1) {
    Rectangle2 r;
    r.axis = u;
    r.size = {u1 - u0, w1 - w0};
    r.center = u * (u0 + u1) / 2 + w * (w0 + w1) / 2;
    return r;
  };
  c.oriented = BoxOnPlane(X_FP, rectangle(r_u0, r_u1, r_w0, r_w1), bottom, r_top);
  // The obstacle: the fitted box padded, and never smaller than the cluster's exact extents.
  const double pad = params.padding;
  c.oriented_padded =
      BoxOnPlane(X_FP,
                 rectangle(std::min(r_u0 - pad, e_u0), std::max(r_u1 + pad, e_u1), std::min(r_w0 - pad, e_w0),
                           std::max(r_w1 + pad, e_w1)),
                 bottom - pad, std::max(r_top + pad, double(hmax)));
  c.aabb = {lo.cast<double>(), hi.cast<double>()};
  c.aabb_padded = {c.aabb.min - Vector3::Constant(pad), c.aabb.max + Vector3::Constant(pad)};
  return c;
}

OrientedBox FitTableBox(PointSpan points, const std::vector<int>& inliers,
                        const Plane& table, const TableParams& params, double hull_bin) {
  const Pose X_FP = PlaneFrame(table);
  Rectangle2 rect = Footprint(ToPlaneFrame(points, inliers, X_FP.linear().transpose().cast<float>(),
                                           X_FP.translation().cast<float>(), /*with_height=*/false),
                              hull_bin, /*along_axes=*/false);
  rect.size += Eigen::Vector2d::Constant(2 * params.padding);
  return BoxOnPlane(X_FP, rect, -params.thickness, 0.0);
}

std::vector<ObjectCluster> FitObjects(PointSpan points,
                                      const std::vector<std::vector<int>>& clusters, const Plane& table,
                                      const BoxParams& params) {
  std::vector<ObjectCluster> objects;
  objects.reserve(clusters.size());
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    objects.push_back(FitObjectBoxes(points, clusters[k], table, params));
    objects.back().id = int(k) + 1;
  }
  return objects;
}

std::vector<Obstacle> MakeObstacles(const std::optional<OrientedBox>& table_box,
                                    const std::vector<ObjectCluster>& objects, ObstacleBoxType type) {
  std::vector<Obstacle> obstacles;
  if (table_box) obstacles.push_back(MakeBoxObstacle(0, ObstacleKind::kTable, "table", table_box->X_FB, table_box->size));
  for (const ObjectCluster& c : objects) {
    const OrientedBox box = type == ObstacleBoxType::kOriented ? c.oriented_padded : c.aabb_padded.ToOriented();
    obstacles.push_back(MakeBoxObstacle(c.id, ObstacleKind::kObject, fmt::format("object_{}", c.id), box.X_FB, box.size));
  }
  return obstacles;
}

}  // namespace vsrrt
