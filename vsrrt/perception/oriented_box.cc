#include "vsrrt/perception/oriented_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace vsrrt {
namespace {

using Vec2 = Eigen::Vector2d;

// The points less their centroid (`mean`), as floats for OpenCV's geometry (centring keeps float's
// relative precision for coordinates far from the origin).
std::vector<cv::Point2f> CentredFloatPoints(const std::vector<Vec2>& points, Vec2* centroid = nullptr) {
  Vec2 mean = Vec2::Zero();
  for (const auto& p : points) mean += p;
  mean /= double(points.size());
  if (centroid) *centroid = mean;
  std::vector<cv::Point2f> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = cv::Point2f(float(points[i].x() - mean.x()), float(points[i].y() - mean.y()));
  return out;
}

// A convex polygon in 3D (vertices in order).
using Polygon3 = std::vector<Vector3>;

// Keeps the part of `poly` with n.p <= d (Sutherland-Hodgman against one plane); collects the points
// created on the plane into `cut`. Distances within 1e-12 m count as on the plane; `coplanar` is set
// when the whole polygon lies on it.
Polygon3 ClipPolygon(const Polygon3& poly, const Vector3& n, double d, std::vector<Vector3>* cut, bool* coplanar) {
  Polygon3 out;
  const std::size_t m = poly.size();
  std::vector<double> dist(m);
  bool all_on = true;
  for (std::size_t i = 0; i < m; ++i) {
    dist[i] = n.dot(poly[i]) - d;
    if (std::abs(dist[i]) < 1e-12) dist[i] = 0;
    all_on = all_on && dist[i] == 0;
  }
  if (all_on) {
    *coplanar = true;
    return poly;
  }
  for (std::size_t i = 0; i < m; ++i) {
    const Vector3& a = poly[i];
    const Vector3& b = poly[(i + 1) % m];
    const double da = dist[i], db = dist[(i + 1) % m];
    if (da <= 0) out.push_back(a);
    if (da == 0) cut->push_back(a);
    if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
      const Vector3 p = a + (b - a) * (da / (da - db));
      out.push_back(p);
      cut->push_back(p);
    }
  }
  return out;
}

// Orders coplanar points of a convex polygon by angle about their centroid in the plane with normal n.
Polygon3 OrderOnPlane(std::vector<Vector3> pts, const Vector3& n) {
  if (pts.size() < 3) return {};
  Vector3 c = Vector3::Zero();
  for (const auto& p : pts) c += p;
  c /= double(pts.size());
  const Vector3 e1 = (std::abs(n.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY()).cross(n).normalized();
  const Vector3 e2 = n.cross(e1);
  std::sort(pts.begin(), pts.end(), [&](const Vector3& a, const Vector3& b) {
    return std::atan2((a - c).dot(e2), (a - c).dot(e1)) < std::atan2((b - c).dot(e2), (b - c).dot(e1));
  });
  return pts;
}

// Volume of a closed polyhedron given by its faces (any orientation of each face's vertex order is
// fixed up from the polyhedron's interior point `inside`).
double PolyhedronVolume(const std::vector<Polygon3>& faces, const Vector3& inside) {
  double volume = 0;
  for (const auto& f : faces) {
    if (f.size() < 3) continue;
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      volume += std::abs((f[0] - inside).dot((f[i] - inside).cross(f[i + 1] - inside))) / 6.0;
  }
  return volume;
}

}  // namespace

bool OrientedBox::Contains(const Vector3& p_F, double margin) const {
  const Vector3 p_B = X_FB.inverse() * p_F;
  return (p_B.array().abs() <= (size.array() / 2 + margin)).all();
}

std::array<Vector3, 8> OrientedBox::Corners() const {
  std::array<Vector3, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Vector3 s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    c[i] = X_FB * Vector3(s.cwiseProduct(size));
  }
  return c;
}

bool AxisAlignedBox::Contains(const Vector3& p, double margin) const {
  return (p.array() >= min.array() - margin).all() && (p.array() <= max.array() + margin).all();
}

OrientedBox AxisAlignedBox::ToOriented() const {
  OrientedBox b;
  b.X_FB.translation() = center();
  b.size = size();
  return b;
}

std::vector<Vec2> ConvexHull2(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  // OpenCV's hull (Sklansky) on float coordinates about the centroid; the hull keeps the input's doubles.
  const std::vector<cv::Point2f> f = CentredFloatPoints(p);
  std::vector<int> index;
  cv::convexHull(f, index, /*clockwise=*/false, /*returnPoints=*/false);
  std::vector<Vec2> hull;
  hull.reserve(index.size());
  for (int i : index) hull.push_back(p[std::size_t(i)]);
  return hull;
}

std::vector<Vec2> HullCandidates(const std::vector<Vec2>& points, double bin) {
  if (points.size() < 64 || !(bin > 0)) return points;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (const auto& p : points) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
  }
  const double buckets = std::floor((xmax - xmin) / bin) + 1;
  if (!(buckets < double(points.size()) / 2)) return points;  // too sparse to gain anything
  const std::size_t nb = std::size_t(buckets);
  std::vector<int> lo(nb, -1), hi(nb, -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t b = std::min(nb - 1, std::size_t((points[i].x() - xmin) / bin));
    if (lo[b] < 0 || points[i].y() < points[lo[b]].y()) lo[b] = int(i);
    if (hi[b] < 0 || points[i].y() > points[hi[b]].y()) hi[b] = int(i);
  }
  std::vector<Vec2> out;
  out.reserve(2 * nb);
  for (std::size_t b = 0; b < nb; ++b) {
    if (lo[b] < 0) continue;
    out.push_back(points[lo[b]]);
    if (hi[b] != lo[b]) out.push_back(points[hi[b]]);
  }
  return out;
}

Rectangle2 MinAreaRectangle(const std::vector<Vec2>& points) {
  Rectangle2 best;
  if (points.empty()) return best;
  if (points.size() == 1) {
    best.center = points[0];
    return best;
  }
  // OpenCV's rotating calipers on float coordinates about the centroid (its width runs along
  // (cos angle, sin angle), RotatedRect's convention).
  Vec2 mean;
  const cv::RotatedRect r = cv::minAreaRect(CentredFloatPoints(points, &mean));
  const double angle = double(r.angle) * M_PI / 180.0;
  best.axis = Vec2(std::cos(angle), std::sin(angle));
  best.size = Vec2(r.size.width, r.size.height);
  best.center = mean + Vec2(r.center.x, r.center.y);
  // Canonical orientation: the axis within 45 degrees of +x (swap sides and turn by 90 degrees as needed).
  Vec2 axis = best.axis;
  Vec2 size = best.size;
  for (int k = 0; k < 4 && !(axis.x() >= std::abs(axis.y()) - 1e-12); ++k) {
    axis = Vec2(-axis.y(), axis.x());
    size = Vec2(size.y(), size.x());
  }
  best.axis = axis;
  best.size = size;
  return best;
}

double IntersectionVolume(const OrientedBox& a, const OrientedBox& b) {
  if (a.volume() <= 0 || b.volume() <= 0) return 0;
  // Quick reject: bounding spheres.
  if ((a.X_FB.translation() - b.X_FB.translation()).norm() > (a.size.norm() + b.size.norm()) / 2) return 0;
  // Faces of a, each a quad of corners (consistent with Corners()' bit order).
  const std::array<Vector3, 8> c = a.Corners();
  static const int kFaces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  std::vector<Polygon3> faces;
  for (const auto& f : kFaces) faces.push_back({c[f[0]], c[f[1]], c[f[2]], c[f[3]]});
  // Clip against the six half-spaces of b: n.p <= d.
  const Eigen::Matrix3d R = b.X_FB.linear();
  const Vector3 t = b.X_FB.translation();
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {1, -1}) {
      const Vector3 n = sign * R.col(axis);
      const double d = n.dot(t) + b.size[axis] / 2;
      std::vector<Vector3> cut;
      std::vector<Polygon3> clipped;
      bool coplanar = false;
      for (const auto& f : faces) {
        Polygon3 g = ClipPolygon(f, n, d, &cut, &coplanar);
        if (g.size() >= 3) clipped.push_back(std::move(g));
      }
      // Close the polyhedron with the cap on the cutting plane.
      std::sort(cut.begin(), cut.end(), [](const Vector3& p, const Vector3& q) {
        return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
      });
      cut.erase(std::unique(cut.begin(), cut.end(),
                            [](const Vector3& p, const Vector3& q) { return (p - q).norm() < 1e-12; }),
                cut.end());
      if (!coplanar) {  // a face already on the plane closes the polyhedron there
        Polygon3 cap = OrderOnPlane(cut, n);
        if (cap.size() >= 3) clipped.push_back(std::move(cap));
      }
      faces = std::move(clipped);
      if (faces.size() < 4) return 0;
    }
  Vector3 inside = Vector3::Zero();
  int count = 0;
  for (const auto& f : faces)
    for (const auto& p : f) {
      inside += p;
      ++count;
    }
  inside /= double(count);
  return PolyhedronVolume(faces, inside);
}

double BoxIoU(const OrientedBox& a, const OrientedBox& b) {
  const double inter = IntersectionVolume(a, b);
  const double uni = a.volume() + b.volume() - inter;
  return uni > 0 ? std::clamp(inter / uni, 0.0, 1.0) : 0.0;
}

}  // namespace vsrrt
