#include "vsrrt/perception/box_fitting.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace vsrrt {
namespace {

// Footprint rectangle of points[indices] in the plane frame's (x, y) (p_P = R_PF (p - t_F)):
// orientation from the hull of per-bucket extremes (within `bin` of the hull) of an even subsample,
// extents exact over all points. Streams over the points (no per-point storage).
Rectangle2 Footprint(PointSpan points, const std::vector<int>& indices,
                     const Eigen::Matrix3f& R_PF, const Eigen::Vector3f& t_F, double bin) {
  const Eigen::Vector3f ex = R_PF.row(0).transpose(), ey = R_PF.row(1).transpose();
  const float ox = ex.dot(t_F), oy = ey.dot(t_F);
  // The orientation comes from at most kMaxHullPoints evenly strided points (a big table has 10^5).
  constexpr std::size_t kMaxHullPoints = 16384;
  const std::size_t stride = std::max<std::size_t>(1, indices.size() / kMaxHullPoints);
  float xmin = std::numeric_limits<float>::infinity(), xmax = -xmin;
  for (std::size_t k = 0; k < indices.size(); k += stride) {
    const float x = ex.dot(points[indices[k]]) - ox;
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
  }
  const std::size_t nb = std::size_t(std::max(1.0, std::min(double(indices.size()), std::floor((xmax - xmin) / bin) + 1)));
  const float scale = float(double(nb) / std::max(1e-9, double(xmax - xmin) * (1 + 1e-6)));
  std::vector<Eigen::Vector2f> lo(nb, Eigen::Vector2f(0, std::numeric_limits<float>::infinity()));
  std::vector<Eigen::Vector2f> hi(nb, Eigen::Vector2f(0, -std::numeric_limits<float>::infinity()));
  for (std::size_t k = 0; k < indices.size(); k += stride) {
    const int i = indices[k];
    const float x = ex.dot(points[i]) - ox, y = ey.dot(points[i]) - oy;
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
  const Eigen::Vector3f du = (ex * float(u.x()) + ey * float(u.y())), dw = (ex * float(w.x()) + ey * float(w.y()));
  const float ou = float(u.x()) * ox + float(u.y()) * oy, ow = float(w.x()) * ox + float(w.y()) * oy;
  float umin = std::numeric_limits<float>::infinity(), umax = -umin, wmin = umin, wmax = -umin;
  for (int i : indices) {
    const float a = du.dot(points[i]) - ou, c = dw.dot(points[i]) - ow;
    umin = std::min(umin, a);
    umax = std::max(umax, a);
    wmin = std::min(wmin, c);
    wmax = std::max(wmax, c);
  }
  rect.size = {double(umax) - umin, double(wmax) - wmin};
  rect.center = u * (double(umin) + umax) / 2 + w * (double(wmin) + wmax) / 2;
  return rect;
}

// The k-th smallest (0-based) of the values added: a max-heap of the k + 1 smallest.
class SmallestK {
 public:
  explicit SmallestK(std::size_t k) : size_(k + 1) { heap_.reserve(size_); }
  void Add(float v) {
    if (heap_.size() < size_) {
      heap_.push_back(v);
      std::push_heap(heap_.begin(), heap_.end());
    } else if (v < heap_.front()) {
      std::pop_heap(heap_.begin(), heap_.end());
      heap_.back() = v;
      std::push_heap(heap_.begin(), heap_.end());
    }
  }
  /// @pre at least k + 1 values added.
  double Value() const { return double(heap_.front()); }

 private:
  std::size_t size_;
  std::vector<float> heap_;
};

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
  const float on = n.dot(t_F);
  float hmin = std::numeric_limits<float>::infinity(), hmax = -hmin;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(hmin), hi = Eigen::Vector3f::Constant(-hmin);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3f& p = points[i];
    const float h = n.dot(p) - on;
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
  const Rectangle2 exact = Footprint(points, indices, R_PF, t_F, params.hull_bin);
  const Eigen::Vector2d u = exact.axis, w(-u.y(), u.x());
  double e_u0 = exact.center.dot(u) - exact.size.x() / 2, e_u1 = e_u0 + exact.size.x();
  double e_w0 = exact.center.dot(w) - exact.size.y() / 2, e_w1 = e_w0 + exact.size.y();
  double r_u0 = e_u0, r_u1 = e_u1, r_w0 = e_w0, r_w1 = e_w1, r_top = hmax;
  const std::size_t m = indices.size();
  const std::size_t k_lo = std::size_t(params.trim_fraction * double(m));
  if (k_lo > 0 && 2 * k_lo < m) {
    const Eigen::Vector3f du = R_PF.row(0).transpose() * float(u.x()) + R_PF.row(1).transpose() * float(u.y());
    const Eigen::Vector3f dw = R_PF.row(0).transpose() * float(w.x()) + R_PF.row(1).transpose() * float(w.y());
    const float ou = du.dot(t_F), ow = dw.dot(t_F);
    // The k_lo-th smallest and largest along each axis and the k_lo-th largest height, in one pass:
    // k_lo is small (trim_fraction of the points), so a bounded heap per quantile beats sorting.
    SmallestK a_lo(k_lo), a_hi(k_lo), b_lo(k_lo), b_hi(k_lo), h_hi(k_lo);
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector3f& p = points[indices[k]];
      const float a = du.dot(p) - ou, b = dw.dot(p) - ow, h = n.dot(p) - on;
      a_lo.Add(a);
      a_hi.Add(-a);
      b_lo.Add(b);
      b_hi.Add(-b);
      h_hi.Add(-h);
    }
    r_u0 = a_lo.Value();
    r_u1 = -a_hi.Value();
    r_w0 = b_lo.Value();
    r_w1 = -b_hi.Value();
    r_top = std::max(bottom, -double(h_hi.Value()));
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
  Rectangle2 rect = Footprint(points, inliers, X_FP.linear().transpose().cast<float>(),
                              X_FP.translation().cast<float>(), hull_bin);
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
