#pragma once
// Internal: the inner loops of the sphere checker (sphere vs primitive, sphere vs sphere) on a compact
// form of the primitives. Not part of the public API.

#include <algorithm>
#include <cmath>
#include <vector>

#include "vsrrt/planning/collision_object.h"

namespace vsrrt::internal {

/// A primitive prepared for fast point-distance queries.
struct CompiledPrimitive {
  int type = 0;                          ///< 0 box, 1 cylinder, 2 sphere, 3 mesh (ShapeType's order).
  Eigen::Matrix3d R_OW = Eigen::Matrix3d::Identity();  ///< World-to-primitive rotation.
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();      ///< box half extents; cylinder (radius, half length); sphere radius.
  double padding = 0;                    ///< [m]
  Eigen::Vector3d bound_center_W = Eigen::Vector3d::Zero();  ///< Centre of a sphere containing the unpadded solid.
  double bound_radius = 0;               ///< ...and its radius [m].
  const TriangleBvh* bvh = nullptr;      ///< Mesh: its BVH in frame O (owned by the source CollisionObject).
  const std::vector<HalfSpace>* convex = nullptr;  ///< Mesh: a convex solid's half-spaces (owned by the source).
  int index = -1;                        ///< Index of the source (obstacle or static primitive).
};

inline CompiledPrimitive Compile(const CollisionObject& o, int index) {
  CompiledPrimitive c;
  c.type = static_cast<int>(o.type);
  c.R_OW = o.X_WO.linear().transpose();
  c.p_WO = o.X_WO.translation();
  c.bound_center_W = c.p_WO;
  switch (o.type) {
    case ShapeType::kBox: c.half = o.size / 2; c.bound_radius = c.half.norm(); break;
    case ShapeType::kCylinder:
      c.half = Eigen::Vector3d(o.size[0], o.size[1] / 2, 0);
      c.bound_radius = std::hypot(c.half[0], c.half[1]);
      break;
    case ShapeType::kSphere: c.half = Eigen::Vector3d(o.size[0], 0, 0); c.bound_radius = o.size[0]; break;
    case ShapeType::kMesh: {
      c.bvh = o.bvh.get();
      c.convex = o.convex.get();
      const Eigen::Vector3d center_O = 0.5 * (o.bvh->min() + o.bvh->max());
      c.bound_center_W = o.X_WO * center_O;
      c.bound_radius = 0.5 * (o.bvh->max() - o.bvh->min()).norm();
      break;
    }
  }
  c.padding = o.padding;
  c.index = index;
  return c;
}

/// Squared distance from a world point to the unpadded solid (0 inside; a mesh: to its surface, 0
/// inside a convex one).
inline double SquaredDistance(const CompiledPrimitive& o, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d d_W = p_W - o.p_WO;
  switch (o.type) {
    case 0: {
      const Eigen::Vector3d p = o.R_OW * d_W;
      const double dx = std::max(std::abs(p.x()) - o.half.x(), 0.0);
      const double dy = std::max(std::abs(p.y()) - o.half.y(), 0.0);
      const double dz = std::max(std::abs(p.z()) - o.half.z(), 0.0);
      return dx * dx + dy * dy + dz * dz;
    }
    case 1: {
      const Eigen::Vector3d p = o.R_OW * d_W;
      const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
      const double dr = std::max(rho - o.half.x(), 0.0);
      const double dz = std::max(std::abs(p.z()) - o.half.y(), 0.0);
      return dr * dr + dz * dz;
    }
    case 2: {
      const double d = std::max(d_W.norm() - o.half.x(), 0.0);
      return d * d;
    }
    default: {
      const Eigen::Vector3d p = o.R_OW * d_W;
      if (o.convex && InsideHalfSpaces(*o.convex, p)) return 0.0;
      return o.bvh->SquaredDistance(p);
    }
  }
}

/// True when a sphere (centre p_W, radius r including robot padding) meets the padded primitive.
inline bool SphereHits(const CompiledPrimitive& o, const Eigen::Vector3d& p_W, double r) {
  const double reach = r + o.padding;
  // Cheap reject on the primitive's bounding sphere first.
  const double far = reach + o.bound_radius;
  if ((p_W - o.bound_center_W).squaredNorm() >= far * far) return false;
  if (o.type == 3) {
    const Eigen::Vector3d p = o.R_OW * (p_W - o.p_WO);
    return (o.convex && InsideHalfSpaces(*o.convex, p)) || o.bvh->SphereIntersects(p, reach);
  }
  return SquaredDistance(o, p_W) < reach * reach;
}

/// Penetration depth [m] of a sphere into the padded primitive (> 0 when colliding).
inline double SpherePenetration(const CompiledPrimitive& o, const Eigen::Vector3d& p_W, double r) {
  return r + o.padding - std::sqrt(SquaredDistance(o, p_W));
}

/// True when two spheres overlap.
inline bool SpheresHit(const Eigen::Vector3d& a, double ra, const Eigen::Vector3d& b, double rb) {
  const double s = ra + rb;
  return (a - b).squaredNorm() < s * s;
}

}  // namespace vsrrt::internal
