#include "vsrrt/planning/triangle_bvh.h"

#include <algorithm>
#include <limits>

#include "vsrrt/common/error.h"

namespace vsrrt {

Vector3 ClosestPointOnTriangle(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vector3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace {

constexpr int kLeafSize = 4;

double BoxSquaredDistance(const Vector3& p, const Vector3& lo, const Vector3& hi) {
  const Vector3 d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

// Moller-Trumbore: true when the ray p + t d crosses triangle (a, b, c) at some t > 0.
bool RayCrossesTriangle(const Vector3& p, const Vector3& d, const std::array<Vector3, 3>& t) {
  const Vector3 e1 = t[1] - t[0], e2 = t[2] - t[0];
  const Vector3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-18) return false;
  const double inv = 1 / det;
  const Vector3 s = p - t[0];
  const double u = inv * s.dot(h);
  if (u < 0 || u > 1) return false;
  const Vector3 q = s.cross(e1);
  const double v = inv * d.dot(q);
  if (v < 0 || u + v > 1) return false;
  return inv * e2.dot(q) > 0;
}

// True when the ray p + t d (t > 0) meets the box.
bool RayHitsBox(const Vector3& p, const Vector3& d, const Vector3& lo, const Vector3& hi) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (p[k] < lo[k] || p[k] > hi[k]) return false;
      continue;
    }
    double a = (lo[k] - p[k]) / d[k], b = (hi[k] - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) Throw("triangle BVH: the mesh has no triangles");
  triangles_.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles_.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  Build(0, static_cast<int>(triangles_.size()));
}

int TriangleBvh::Build(int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (int i = begin; i < end; ++i)
    for (const Vector3& v : triangles_[i]) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  nodes_[index].begin = begin;
  nodes_[index].end = end;
  if (end - begin <= kLeafSize) return index;
  // Split at the median centroid along the longest axis.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(triangles_.begin() + begin, triangles_.begin() + mid, triangles_.begin() + end,
                   [axis](const auto& a, const auto& b) {
                     return a[0][axis] + a[1][axis] + a[2][axis] < b[0][axis] + b[1][axis] + b[2][axis];
                   });
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double TriangleBvh::SquaredDistance(const Vector3& p) const {
  double best = std::numeric_limits<double>::infinity();
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (BoxSquaredDistance(p, n.lo, n.hi) >= best) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const auto& t = triangles_[i];
        best = std::min(best, (p - ClosestPointOnTriangle(p, t[0], t[1], t[2])).squaredNorm());
      }
      continue;
    }
    // Nearer child last, so that it is visited first.
    const Node& l = nodes_[n.left];
    const Node& r = nodes_[n.right];
    const bool left_first = BoxSquaredDistance(p, l.lo, l.hi) <= BoxSquaredDistance(p, r.lo, r.hi);
    stack[top++] = left_first ? n.right : n.left;
    stack[top++] = left_first ? n.left : n.right;
  }
  return best;
}

bool TriangleBvh::SphereIntersects(const Vector3& center, double radius) const {
  const double r2 = radius * radius;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (BoxSquaredDistance(center, n.lo, n.hi) >= r2) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const auto& t = triangles_[i];
        if ((center - ClosestPointOnTriangle(center, t[0], t[1], t[2])).squaredNorm() < r2) return true;
      }
      continue;
    }
    stack[top++] = n.left;
    stack[top++] = n.right;
  }
  return false;
}

int TriangleBvh::RayCrossings(const Vector3& p, const Vector3& d) const {
  int crossings = 0;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!RayHitsBox(p, d, n.lo, n.hi)) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) crossings += RayCrossesTriangle(p, d, triangles_[i]);
      continue;
    }
    stack[top++] = n.left;
    stack[top++] = n.right;
  }
  return crossings;
}

bool TriangleBvh::Contains(const Vector3& p) const {
  // Directions without a special relation to mesh axes, so that edges and vertices are rarely grazed.
  static const Vector3 kDirections[3] = {Vector3(0.8017, 0.4512, 0.3921).normalized(),
                                         Vector3(-0.3179, 0.8836, -0.3436).normalized(),
                                         Vector3(0.1452, -0.5213, 0.8409).normalized()};
  int inside = 0;
  for (const Vector3& d : kDirections) inside += RayCrossings(p, d) % 2;
  return inside >= 2;
}

}  // namespace vsrrt
