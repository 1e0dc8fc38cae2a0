// The batch collision kernel, compiled once per SIMD target (Google Highway's foreach_target) and
// dispatched at run time to the best this CPU has. One configuration per lane.
//
// Same answer on every target: each lane runs the same IEEE float operations (add, sub, mul, div, sqrt,
// floor, min/max, compares; no fused multiply-add, and this file is compiled with -ffp-contract=off),
// so a configuration's verdict does not depend on the vector width it ran in.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vsrrt/planning/internal/batch_kernel.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <string>

#include "vsrrt/planning/internal/batch_kernel.h"

HWY_BEFORE_NAMESPACE();
namespace vsrrt::internal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;

struct V3 {
  V x, y, z;
};

// sin and cos to ~1e-7 (float rounding; 1.0e-7 the largest error of an exact emulation over |x| <= 100) for
// |x| < 1e4: the quadrant j = round(x / (pi/2)), r = x - j pi/2 in [-pi/4, pi/4]
// (pi/2 split in three parts whose products with j are exact), the Taylor polynomials of sin (degree 9,
// error < 2e-9 there) and cos (degree 8, < 2.5e-8), and the quadrant's swap and signs.
HWY_INLINE void SinCos(D d, V x, V* s, V* c) {
  const hn::RebindToSigned<D> di;
  const V j = hn::Floor(hn::Add(hn::Mul(x, hn::Set(d, 0.63661977f)), hn::Set(d, 0.5f)));
  V r = hn::Sub(x, hn::Mul(j, hn::Set(d, 1.5703125f)));
  r = hn::Sub(r, hn::Mul(j, hn::Set(d, 4.837512969970703125e-4f)));
  r = hn::Sub(r, hn::Mul(j, hn::Set(d, 7.54978995489188216e-8f)));
  const V r2 = hn::Mul(r, r);
  V p = hn::Set(d, 2.7557319e-6f);
  p = hn::Add(hn::Mul(p, r2), hn::Set(d, -1.9841270e-4f));
  p = hn::Add(hn::Mul(p, r2), hn::Set(d, 8.3333333e-3f));
  p = hn::Add(hn::Mul(p, r2), hn::Set(d, -1.6666667e-1f));
  const V sin_r = hn::Add(r, hn::Mul(hn::Mul(r, r2), p));
  V q = hn::Set(d, 2.4801587e-5f);
  q = hn::Add(hn::Mul(q, r2), hn::Set(d, -1.3888889e-3f));
  q = hn::Add(hn::Mul(q, r2), hn::Set(d, 4.1666667e-2f));
  q = hn::Add(hn::Mul(q, r2), hn::Set(d, -0.5f));
  const V cos_r = hn::Add(hn::Set(d, 1.0f), hn::Mul(r2, q));
  // x = r + j pi/2: (sin, cos) = (sin r, cos r), (cos r, -sin r), (-sin r, -cos r), (-cos r, sin r) for j mod 4.
  const auto ji = hn::ConvertTo(di, j);
  const auto one = hn::Set(di, 1), two = hn::Set(di, 2);
  const auto odd = hn::RebindMask(d, hn::Eq(hn::And(ji, one), one));
  const auto negate_sin = hn::RebindMask(d, hn::Eq(hn::And(ji, two), two));
  const auto negate_cos = hn::RebindMask(d, hn::Eq(hn::And(hn::Add(ji, one), two), two));
  const V sn = hn::IfThenElse(odd, cos_r, sin_r), cs = hn::IfThenElse(odd, sin_r, cos_r);
  *s = hn::IfThenElse(negate_sin, hn::Neg(sn), sn);
  *c = hn::IfThenElse(negate_cos, hn::Neg(cs), cs);
}

HWY_INLINE V Dot3(V a0, V a1, V a2, V b0, V b1, V b2) {
  return hn::Add(hn::Add(hn::Mul(a0, b0), hn::Mul(a1, b1)), hn::Mul(a2, b2));
}

// T * (x, y, z) for a point constant over the lanes; T = 12 vectors (rotation row-major, translation).
HWY_INLINE V3 Apply(D d, const V* T, const float* p) {
  const V x = hn::Set(d, p[0]), y = hn::Set(d, p[1]), z = hn::Set(d, p[2]);
  return {hn::Add(Dot3(T[0], T[1], T[2], x, y, z), T[9]), hn::Add(Dot3(T[3], T[4], T[5], x, y, z), T[10]),
          hn::Add(Dot3(T[6], T[7], T[8], x, y, z), T[11])};
}

HWY_INLINE V3 Broadcast(D d, const float* p) { return {hn::Set(d, p[0]), hn::Set(d, p[1]), hn::Set(d, p[2])}; }

// Lanes where a sphere at l (the primitive's frame; a sphere primitive's: any frame centred on it) of
// radius `reach` (the robot's padding included) meets the padded primitive.
HWY_INLINE M HitsInFrame(D d, const BatchPrimitive& o, const V3& l, V reach) {
  const V r = hn::Add(reach, hn::Set(d, o.padding));
  const V zero = hn::Zero(d);
  if (o.type == 2) {
    const V s = hn::Add(r, hn::Set(d, o.half[0]));
    return hn::Lt(Dot3(l.x, l.y, l.z, l.x, l.y, l.z), hn::Mul(s, s));
  }
  if (o.type == 0) {
    const V ex = hn::Max(hn::Sub(hn::Abs(l.x), hn::Set(d, o.half[0])), zero);
    const V ey = hn::Max(hn::Sub(hn::Abs(l.y), hn::Set(d, o.half[1])), zero);
    const V ez = hn::Max(hn::Sub(hn::Abs(l.z), hn::Set(d, o.half[2])), zero);
    return hn::Lt(Dot3(ex, ey, ez, ex, ey, ez), hn::Mul(r, r));
  }
  const V rho = hn::Sqrt(hn::Add(hn::Mul(l.x, l.x), hn::Mul(l.y, l.y)));
  const V er = hn::Max(hn::Sub(rho, hn::Set(d, o.half[0])), zero);
  const V ez = hn::Max(hn::Sub(hn::Abs(l.z), hn::Set(d, o.half[1])), zero);
  return hn::Lt(hn::Add(hn::Mul(er, er), hn::Mul(ez, ez)), hn::Mul(r, r));
}

// Lanes where a sphere (world centre c, radius `reach` including the robot's padding) meets the padded
// primitive: c relative to the primitive, rotated into its frame (a sphere primitive needs no rotation).
HWY_INLINE M Hits(D d, const BatchPrimitive& o, const V3& c, V reach) {
  const V3 rel{hn::Sub(c.x, hn::Set(d, o.p_WO[0])), hn::Sub(c.y, hn::Set(d, o.p_WO[1])), hn::Sub(c.z, hn::Set(d, o.p_WO[2]))};
  if (o.type == 2) return HitsInFrame(d, o, rel, reach);
  const float* R = o.R_OW;
  const auto row = [&](int k) {
    return Dot3(hn::Set(d, R[3 * k]), hn::Set(d, R[3 * k + 1]), hn::Set(d, R[3 * k + 2]), rel.x, rel.y, rel.z);
  };
  return HitsInFrame(d, o, V3{row(0), row(1), row(2)}, reach);
}

HWY_INLINE M SpheresHit(const V3& a, V ra, const V3& b, V rb) {
  const V dx = hn::Sub(a.x, b.x), dy = hn::Sub(a.y, b.y), dz = hn::Sub(a.z, b.z);
  const V s = hn::Add(ra, rb);
  return hn::Lt(Dot3(dx, dy, dz, dx, dy, dz), hn::Mul(s, s));
}

class Kernel {
 public:
  Kernel(const BatchModel& model, BatchScratch* scratch) : m_(model), s_(*scratch), n_(hn::Lanes(d_)) {}

  std::uint64_t Run(bool first_hit, bool recent_hits_first) {
    first_hit_ = first_hit;
    ++s_.stamp;
    if (s_.stamp == 0) {  // wrapped: stale stamps could match
      std::fill(s_.cluster_stamp.begin(), s_.cluster_stamp.end(), 0u);
      std::fill(s_.cluster_center_stamp.begin(), s_.cluster_center_stamp.end(), 0u);
      std::fill(s_.posed_stamp.begin(), s_.posed_stamp.end(), 0u);
      s_.stamp = 1;
    }
    hit_ = hn::FirstN(d_, 0);
    const V lane = hn::Min(hn::Iota(d_, 0.0f), hn::Set(d_, static_cast<float>(s_.count - 1)));
    t_ = hn::Div(hn::Add(hn::Set(d_, static_cast<float>(s_.first)), hn::Mul(lane, hn::Set(d_, static_cast<float>(s_.stride)))),
                 hn::Set(d_, static_cast<float>(s_.steps)));
    // Consecutive queries tend to meet the same obstacle: the last one hit is tried first, with the
    // kinematics of its body's chain only.
    if (first_hit && recent_hits_first) {
      for (int i = 0; i < kRecentHits && s_.recent[i].kind == 1; ++i) {
        Kinematics(m_.chains[s_.recent[i].a]);
        if (RecentHit(i)) {
          std::rotate(s_.recent, s_.recent + i, s_.recent + i + 1);  // to the front
          return Bits();
        }
      }
    }
    Kinematics(m_.all_slots);
    if (Obstacles(first_hit) && first_hit) return Bits();
    SelfPairs(first_hit);
    return Bits();
  }

 private:
  V Ld(const float* p) const { return hn::LoadU(d_, p); }
  const float* TransformPtr(int slot) const { return s_.transforms.data() + static_cast<std::size_t>(slot) * 12 * n_; }
  float* TransformPtr(int slot) { return s_.transforms.data() + static_cast<std::size_t>(slot) * 12 * n_; }
  void LoadTransform(int slot, V* out) const {
    const float* p = TransformPtr(slot);
    for (int i = 0; i < 12; ++i) out[i] = Ld(p + i * n_);
  }

  // Poses of the moving bodies in `slots` not posed yet in this query (parents first).
  void Kinematics(const std::vector<int>& slots) {
    // The joints' sines first, in a loop without dependencies between its turns (their polynomials
    // overlap in the pipeline instead of each waiting on the chain's previous transform).
    for (int slot : slots) {
      const BatchBody& b = m_.bodies[slot];
      if (s_.posed_stamp[slot] == s_.stamp || b.joint == BatchJoint::kFixed || b.joint == BatchJoint::kPrismatic) continue;
      V sn, cs;
      SinCos(d_, JointValue(b.q_row), &sn, &cs);
      hn::StoreU(sn, d_, s_.sines.data() + static_cast<std::size_t>(slot) * 2 * n_);
      hn::StoreU(cs, d_, s_.sines.data() + (static_cast<std::size_t>(slot) * 2 + 1) * n_);
    }
    V last[12];  // the transform posed last: a chain's next body starts from it without a reload
    int last_slot = -1;
    for (int slot : slots) {
      if (s_.posed_stamp[slot] == s_.stamp) continue;
      s_.posed_stamp[slot] = s_.stamp;
      const BatchBody& b = m_.bodies[slot];
      V RJ[12];
      if (b.parent_slot < 0) {
        for (int i = 0; i < 12; ++i) RJ[i] = hn::Set(d_, b.X_WJ.r[i]);
        Turn(b, RJ);
      } else {
        V P[12];
        if (b.parent_slot == last_slot) {
          for (int i = 0; i < 12; ++i) P[i] = last[i];
        } else {
          LoadTransform(b.parent_slot, P);
        }
        ComposeAndTurn(b, P, RJ);
      }
      float* out = TransformPtr(slot);
      for (int i = 0; i < 12; ++i) hn::StoreU(RJ[i], d_, out + i * n_), last[i] = RJ[i];
      last_slot = slot;
      if (b.bound_radius >= 0) Store(Apply(d_, RJ, b.bound_center), s_.bounds.data() + static_cast<std::size_t>(slot) * 3 * n_);
    }
  }

  // RJ = P X_PJ then the joint's motion (Compose, Turn); for a signed-permutation X_PJ and a joint about
  // +-z in one pass over registers (the permutation a template argument, not an index into memory).
  void ComposeAndTurn(const BatchBody& b, const V* P, V* RJ) const {
    if (b.perm[0] >= 0 && (b.joint == BatchJoint::kRevoluteZ || b.joint == BatchJoint::kRevoluteMinusZ)) {
      switch (b.perm[0] * 3 + b.perm[1]) {
        case 1: return ComposeTurnZ<0, 1, 2>(b, P, RJ);
        case 2: return ComposeTurnZ<0, 2, 1>(b, P, RJ);
        case 3: return ComposeTurnZ<1, 0, 2>(b, P, RJ);
        case 5: return ComposeTurnZ<1, 2, 0>(b, P, RJ);
        case 6: return ComposeTurnZ<2, 0, 1>(b, P, RJ);
        case 7: return ComposeTurnZ<2, 1, 0>(b, P, RJ);
      }
    }
    Compose(b, P, RJ);
    Turn(b, RJ);
  }

  // Compose then Turn for X_PJ's columns the parent's columns P0, P1, P2 times perm_sign and a joint about
  // +-z, with the same values: c (sign p) = (sign c) p exactly, as a product with +-1 is exact.
  template <int P0, int P1, int P2>
  void ComposeTurnZ(const BatchBody& b, const V* P, V* RJ) const {
    const std::size_t slot = static_cast<std::size_t>(&b - m_.bodies.data());
    V s = Ld(s_.sines.data() + slot * 2 * n_);
    const V c = Ld(s_.sines.data() + (slot * 2 + 1) * n_);
    if (b.joint == BatchJoint::kRevoluteMinusZ) s = hn::Neg(s);
    const auto sign = [](float sign, V v) { return sign < 0 ? hn::Neg(v) : v; };
    const V c0 = sign(b.perm_sign[0], c), s0 = sign(b.perm_sign[0], s);
    const V c1 = sign(b.perm_sign[1], c), s1 = sign(b.perm_sign[1], s);
    for (int r = 0; r < 3; ++r) {
      const V a = P[3 * r + P0], e = P[3 * r + P1];
      RJ[3 * r] = hn::Add(hn::Mul(c0, a), hn::Mul(s1, e));
      RJ[3 * r + 1] = hn::Sub(hn::Mul(c1, e), hn::Mul(s0, a));
      RJ[3 * r + 2] = sign(b.perm_sign[2], P[3 * r + P2]);
    }
    const float* J = b.X_PJ.r;
    for (int r = 0; r < 3; ++r) {  // as Compose's, its zero terms left out (adding an exact zero changes nothing)
      V t = P[9 + r];
      for (int k = 0; k < 3; ++k)
        if (J[9 + k] != 0.0f) t = hn::Add(t, hn::Mul(P[3 * r + k], hn::Set(d_, J[9 + k])));
      RJ[9 + r] = t;
    }
  }

  // X_WJ = X_WP X_PJ. Each entry is the sum p[0] j0 + p[1] j1 + p[2] j2 in that order with IEEE mul and add
  // (zero terms add an exact zero, a unit one multiplies exactly), so a signed permutation's columns are the
  // parent's columns times +-1: the same values with 9 multiplications instead of 27 and no branches.
  void Compose(const BatchBody& b, const V* P, V* RJ) const {
    const float* J = b.X_PJ.r;
    for (int r = 0; r < 3; ++r) {
      const V* p = P + 3 * r;
      if (b.perm[0] >= 0) {
        for (int c = 0; c < 3; ++c) RJ[3 * r + c] = hn::Mul(p[b.perm[c]], hn::Set(d_, b.perm_sign[c]));
      } else {
        for (int c = 0; c < 3; ++c)
          RJ[3 * r + c] = hn::Add(hn::Add(hn::Mul(p[0], hn::Set(d_, J[c])), hn::Mul(p[1], hn::Set(d_, J[3 + c]))),
                                  hn::Mul(p[2], hn::Set(d_, J[6 + c])));
      }
      RJ[9 + r] = hn::Add(hn::Add(hn::Add(P[9 + r], hn::Mul(p[0], hn::Set(d_, J[9]))), hn::Mul(p[1], hn::Set(d_, J[10]))),
                          hn::Mul(p[2], hn::Set(d_, J[11])));
    }
  }

  // The lanes' values of the joint in row `row`.
  V JointValue(int row) const {
    return hn::Add(hn::Set(d_, s_.q_from[row]), hn::Mul(t_, hn::Set(d_, s_.q_delta[row])));
  }

  // Applies the joint's motion to X_WJ (in place; a revolute joint's sin and cos from Kinematics).
  void Turn(const BatchBody& b, V* X) const {
    if (b.joint == BatchJoint::kFixed) return;
    if (b.joint == BatchJoint::kPrismatic) {
      const V q = JointValue(b.q_row);
      for (int r = 0; r < 3; ++r) {
        const V along = Dot3(X[3 * r], X[3 * r + 1], X[3 * r + 2], hn::Set(d_, b.axis[0]), hn::Set(d_, b.axis[1]),
                             hn::Set(d_, b.axis[2]));
        X[9 + r] = hn::Add(X[9 + r], hn::Mul(along, q));
      }
      return;
    }
    const std::size_t slot = static_cast<std::size_t>(&b - m_.bodies.data());
    V s = Ld(s_.sines.data() + slot * 2 * n_);
    const V c = Ld(s_.sines.data() + (slot * 2 + 1) * n_);
    if (b.joint == BatchJoint::kRevoluteMinusZ) s = hn::Neg(s);
    if (b.joint != BatchJoint::kRevolute) {
      for (int r = 0; r < 3; ++r) {
        const V a = X[3 * r], e = X[3 * r + 1];
        X[3 * r] = hn::Add(hn::Mul(c, a), hn::Mul(s, e));
        X[3 * r + 1] = hn::Sub(hn::Mul(c, e), hn::Mul(s, a));
      }
      return;
    }
    // Rot = c I + s [a]x + (1 - c) a a^T; X.R = X.R * Rot.
    const float* a = b.axis;
    const V one_c = hn::Sub(hn::Set(d_, 1.0f), c);
    V Rot[9];
    const float K[9] = {0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        V e = hn::Add(hn::Mul(s, hn::Set(d_, K[3 * i + j])), hn::Mul(one_c, hn::Set(d_, a[i] * a[j])));
        if (i == j) e = hn::Add(e, c);
        Rot[3 * i + j] = e;
      }
    for (int r = 0; r < 3; ++r) {
      const V x0 = X[3 * r], x1 = X[3 * r + 1], x2 = X[3 * r + 2];
      for (int j = 0; j < 3; ++j) X[3 * r + j] = Dot3(x0, x1, x2, Rot[j], Rot[3 + j], Rot[6 + j]);
    }
  }

  // World centres of a moving cluster's spheres (computed once per batch).
  void EnsureCenters(int cluster, const V* X) {
    if (s_.cluster_stamp[cluster] == s_.stamp) return;
    s_.cluster_stamp[cluster] = s_.stamp;
    const BatchCluster& cl = m_.clusters[cluster];
    for (int t = cl.sphere_begin; t < cl.sphere_end; ++t) {
      const float p[3] = {m_.sx[t], m_.sy[t], m_.sz[t]};
      Store(Apply(d_, X, p), s_.centers.data() + static_cast<std::size_t>(t) * 3 * n_);
    }
  }
  V3 Center(int sphere) const { return Load3(s_.centers.data() + static_cast<std::size_t>(sphere) * 3 * n_); }
  // World centre of a moving body's bounding sphere.
  V3 Bound(int slot) const { return Load3(s_.bounds.data() + static_cast<std::size_t>(slot) * 3 * n_); }
  // World centre of a moving cluster's bounding sphere (computed once per call).
  V3 ClusterCenter(int cluster, const V* X) {
    float* p = s_.cluster_centers.data() + static_cast<std::size_t>(cluster) * 3 * n_;
    if (s_.cluster_center_stamp[cluster] != s_.stamp) {
      s_.cluster_center_stamp[cluster] = s_.stamp;
      Store(Apply(d_, X, m_.clusters[cluster].center), p);
    }
    return Load3(p);
  }
  V3 Load3(const float* p) const { return {Ld(p), Ld(p + n_), Ld(p + 2 * n_)}; }
  void Store(const V3& v, float* p) const {
    hn::StoreU(v.x, d_, p);
    hn::StoreU(v.y, d_, p + n_);
    hn::StoreU(v.z, d_, p + 2 * n_);
  }

  M None() const { return hn::FirstN(d_, 0); }
  void Add(M m) { hit_ = hn::Or(hit_, m); }
  bool Any() const { return !hn::AllFalse(d_, hit_); }
  std::uint64_t Bits() const {
    std::uint8_t bits[8] = {0};
    hn::StoreMaskBits(d_, hit_, bits);
    std::uint64_t out = 0;
    for (int i = 0; i < 8; ++i) out |= static_cast<std::uint64_t>(bits[i]) << (8 * i);
    return out;
  }

  // Moving spheres against the obstacles: body bound, cluster bound, spheres.
  bool Obstacles(bool first_hit) {
    const V pad = hn::Set(d_, m_.link_padding + m_.margin);
    for (std::size_t slot = 0; slot < m_.bodies.size(); ++slot) {
      const BatchBody& b = m_.bodies[slot];
      if (b.bound_radius < 0 || m_.obstacles.empty()) continue;
      V X[12];
      LoadTransform(static_cast<int>(slot), X);
      const V3 bc = Bound(static_cast<int>(slot));
      const bool several = b.cluster_end - b.cluster_begin > 1;
      const V rb = hn::Add(hn::Set(d_, b.bound_radius), pad);
      for (int index : m_.slot_obstacles[slot]) {
        const BatchPrimitive& o = m_.obstacles[index];
        // The obstacle's bounding sphere first (cheaper than the exact test), then the exact test.
        if (hn::AllFalse(d_, SpheresHit(bc, rb, Broadcast(d_, o.p_WO), hn::Set(d_, o.bound_radius + o.padding)))) continue;
        if (hn::AllFalse(d_, Hits(d_, o, bc, rb))) continue;
        V L[12];
        InObstacleFrame(o, X, L);
        for (int c = b.cluster_begin; c < b.cluster_end; ++c) {
          if (ClusterMeetsObstacle(c, L, o, /*bound_first=*/several, pad) && first_hit) {
            Remember({1, static_cast<int>(slot), index, c});
            return true;
          }
        }
      }
    }
    return Any();
  }

  // Adds the lanes where the spheres of `cluster` meet obstacle o, after the cluster's bounding sphere when
  // `bound_first`; L: the cluster's body in o's frame (InObstacleFrame). True when some lane has hit so far.
  bool ClusterMeetsObstacle(int cluster, const V* L, const BatchPrimitive& o, bool bound_first, V pad) {
    const BatchCluster& cl = m_.clusters[cluster];
    if (bound_first && hn::AllFalse(d_, HitsLocal(o, L, cl.center, hn::Add(hn::Set(d_, cl.radius), pad)))) return Any();
    M hit = None();  // a local mask: the member would carry each test through memory
    for (int t = cl.sphere_begin; t < cl.sphere_end; ++t) {
      const float p[3] = {m_.sx[t], m_.sy[t], m_.sz[t]};
      hit = hn::Or(hit, HitsLocal(o, L, p, hn::Set(d_, m_.r_obstacle[t])));
      if (first_hit_ && !hn::AllFalse(d_, hit)) break;  // the query ends at this hit
    }
    Add(hit);
    return Any();
  }

  // The body posed by X in obstacle o's frame: rotation R_OW R_WB, translation R_OW (p_WB - p_WO) (the
  // spheres' coordinates there are one transform away, instead of the world's and then o's).
  void InObstacleFrame(const BatchPrimitive& o, const V* X, V* L) const {
    const float* R = o.R_OW;
    const V dx = hn::Sub(X[9], hn::Set(d_, o.p_WO[0]));
    const V dy = hn::Sub(X[10], hn::Set(d_, o.p_WO[1]));
    const V dz = hn::Sub(X[11], hn::Set(d_, o.p_WO[2]));
    for (int r = 0; r < 3; ++r) {
      const V a = hn::Set(d_, R[3 * r]), b = hn::Set(d_, R[3 * r + 1]), c = hn::Set(d_, R[3 * r + 2]);
      for (int k = 0; k < 3; ++k) L[3 * r + k] = Dot3(a, b, c, X[k], X[3 + k], X[6 + k]);
      L[9 + r] = Dot3(a, b, c, dx, dy, dz);
    }
  }

  // Lanes where a sphere at p (body frame; L its body in o's frame) of radius `reach` meets the primitive.
  M HitsLocal(const BatchPrimitive& o, const V* L, const float* p, V reach) const {
    return HitsInFrame(d_, o, Apply(d_, L, p), reach);
  }

  // The spheres of the cluster that met an obstacle in the last query, against that obstacle.
  bool RecentHit(int i) {
    const BatchHit& h = s_.recent[i];
    V X[12], L[12];
    LoadTransform(h.a, X);
    const BatchPrimitive& o = m_.obstacles[h.b];
    InObstacleFrame(o, X, L);
    return ClusterMeetsObstacle(h.cluster, L, o, /*bound_first=*/true, hn::Set(d_, m_.link_padding + m_.margin));
  }

  // Puts a hit at the front of the recent ones (the last falls off).
  void Remember(const BatchHit& h) {
    std::copy_backward(s_.recent, s_.recent + kRecentHits - 1, s_.recent + kRecentHits);
    s_.recent[0] = h;
  }


  bool Allowed(bool masked, int link_a, int link_b) const {
    return masked && m_.link_allowed[static_cast<std::size_t>(link_a) * m_.num_links + link_b] != 0;
  }

  void SelfPairs(bool first_hit) {
    const V pad = hn::Set(d_, m_.self_padding + m_.margin);
    for (const BatchPair& p : m_.pairs) {
      const BatchBody& A = m_.bodies[p.a];
      const V3 ca = Bound(p.a);
      const V ra = hn::Add(hn::Set(d_, A.bound_radius), pad);
      if (p.b_static) {
        PairWithStatics(p, ca, ra, pad);
      } else if (p.b_slot >= 0) {
        PairWithMoving(p, ca, ra, pad);
      } else {
        PairWithFixed(p, ca, ra, pad);
      }
      if (first_hit && Any()) return;
    }
  }

  void PairWithStatics(const BatchPair& p, const V3& ca, V ra, V pad) {
    const BatchBody& A = m_.bodies[p.a];
    V XA[12];
    bool loaded = false;
    for (int i = m_.statics_begin[p.b_body]; i < m_.statics_end[p.b_body]; ++i) {
      const BatchPrimitive& prim = m_.statics[i];
      if (hn::AllFalse(d_, Hits(d_, prim, ca, ra))) continue;
      if (!loaded) LoadTransform(p.a, XA), loaded = true;
      for (int c = A.cluster_begin; c < A.cluster_end; ++c) {
        const BatchCluster& cl = m_.clusters[c];
        if (Allowed(p.masked, cl.link, prim.link)) continue;
        if (hn::AllFalse(d_, Hits(d_, prim, ClusterCenter(c, XA), hn::Add(hn::Set(d_, cl.radius), pad)))) continue;
        EnsureCenters(c, XA);
        M hit = None();
        for (int t = cl.sphere_begin; t < cl.sphere_end; ++t) hit = hn::Or(hit, Hits(d_, prim, Center(t), hn::Set(d_, m_.r_self[t])));
        Add(hit);
      }
    }
  }

  void PairWithMoving(const BatchPair& p, const V3& ca, V ra, V pad) {
    const BatchBody& A = m_.bodies[p.a];
    const BatchBody& B = m_.bodies[p.b_slot];
    const V3 cb = Bound(p.b_slot);
    const V rb = hn::Add(hn::Set(d_, B.bound_radius), pad);
    if (hn::AllFalse(d_, SpheresHit(ca, ra, cb, rb))) return;
    if (p.table >= 0 && TableClears(m_.pair_tables[p.table])) return;
    V XA[12], XB[12];
    LoadTransform(p.a, XA);
    LoadTransform(p.b_slot, XB);
    // B's clusters that meet A's bound, once (a pair of bodies with 16 clusters each has 256 cluster pairs).
    constexpr int kMaxNear = 64;
    int near_b[kMaxNear], num_near = 0;
    const bool listed = B.cluster_end - B.cluster_begin <= kMaxNear;
    if (listed)
      for (int e = B.cluster_begin; e < B.cluster_end; ++e)
        if (!hn::AllFalse(d_, SpheresHit(ClusterCenter(e, XB), hn::Add(hn::Set(d_, m_.clusters[e].radius), pad), ca, ra)))
          near_b[num_near++] = e;
    for (int c = A.cluster_begin; c < A.cluster_end; ++c) {
      const BatchCluster& cla = m_.clusters[c];
      const V3 pa = ClusterCenter(c, XA);
      const V rca = hn::Add(hn::Set(d_, cla.radius), pad);
      if (hn::AllFalse(d_, SpheresHit(pa, rca, cb, rb))) continue;
      const int count = listed ? num_near : B.cluster_end - B.cluster_begin;
      for (int i = 0; i < count; ++i) {
        const int e = listed ? near_b[i] : B.cluster_begin + i;
        const BatchCluster& clb = m_.clusters[e];
        if (Allowed(p.masked, cla.link, clb.link)) continue;
        const V3 pb = ClusterCenter(e, XB);
        const V rcb = hn::Add(hn::Set(d_, clb.radius), pad);
        if (hn::AllFalse(d_, SpheresHit(pa, rca, pb, rcb))) continue;
        EnsureCenters(c, XA);
        EnsureCenters(e, XB);
        M hit = None();
        for (int s = cla.sphere_begin; s < cla.sphere_end; ++s) {
          const V3 ps = Center(s);
          const V rs = hn::Set(d_, m_.r_self[s]);
          // The sphere against the other cluster's bound first: the covers of two links a joint or two apart
          // keep their clusters' bounds overlapping over much of the joint range.
          if (hn::AllFalse(d_, SpheresHit(ps, rs, pb, rcb))) continue;
          for (int u = clb.sphere_begin; u < clb.sphere_end; ++u)
            hit = hn::Or(hit, SpheresHit(ps, rs, Center(u), hn::Set(d_, m_.r_self[u])));
        }
        Add(hit);
        if (first_hit_ && Any()) return;
      }
    }
  }

  // True when every lane's cell of the pair's table is marked clear (its spheres cannot meet there).
  bool TableClears(const BatchPairTable& t) const {
    V index = hn::Zero(d_);  // exact in float: fewer than 2^24 cells
    for (int j = 0; j < t.num_joints; ++j) {
      const V cell = hn::Floor(hn::Mul(hn::Sub(JointValue(t.q_row[j]), hn::Set(d_, t.lo[j])), hn::Set(d_, t.inv_cell[j])));
      const V cells = hn::Set(d_, static_cast<float>(t.cells[j]));
      if (!hn::AllTrue(d_, hn::And(hn::Ge(cell, hn::Zero(d_)), hn::Lt(cell, cells)))) return false;
      index = hn::Add(hn::Mul(index, cells), cell);
    }
    const hn::RebindToSigned<D> di;
    HWY_ALIGN std::int32_t at[hn::MaxLanes(D())];
    hn::Store(hn::ConvertTo(di, index), di, at);
    for (std::size_t i = 0; i < n_; ++i)
      if (t.may_collide[static_cast<std::size_t>(at[i])]) return false;
    return true;
  }

  void PairWithFixed(const BatchPair& p, const V3& ca, V ra, V pad) {
    const BatchBody& A = m_.bodies[p.a];
    const int root = m_.fixed_bodies[p.b_body].root;
    if (!HitsNode(root, ca, ra, pad)) return;
    V XA[12];
    LoadTransform(p.a, XA);
    int stack[64];
    for (int c = A.cluster_begin; c < A.cluster_end; ++c) {
      const BatchCluster& cla = m_.clusters[c];
      const V3 pa = ClusterCenter(c, XA);
      const V rca = hn::Add(hn::Set(d_, cla.radius), pad);
      int top = 0;
      stack[top++] = root;
      while (top > 0) {
        const BatchNode& node = m_.fixed_nodes[stack[--top]];
        if (!HitsNode(static_cast<int>(&node - m_.fixed_nodes.data()), pa, rca, pad)) continue;
        if (node.left >= 0) {
          stack[top++] = node.left;
          stack[top++] = node.right;
          continue;
        }
        for (int e = node.cluster_begin; e < node.cluster_end; ++e) {
          const BatchCluster& clb = m_.fixed_clusters[e];
          if (Allowed(p.masked, cla.link, clb.link)) continue;
          const V3 pb = Broadcast(d_, clb.center);
          const V rcb = hn::Add(hn::Set(d_, clb.radius), pad);
          if (hn::AllFalse(d_, SpheresHit(pa, rca, pb, rcb))) continue;
          EnsureCenters(c, XA);
          M hit = None();
          for (int s = cla.sphere_begin; s < cla.sphere_end; ++s) {
            const V3 ps = Center(s);
            const V rs = hn::Set(d_, m_.r_self[s]);
            if (hn::AllFalse(d_, SpheresHit(ps, rs, pb, rcb))) continue;
            for (int u = clb.sphere_begin; u < clb.sphere_end; ++u) {
              const float pu[3] = {m_.fx[u], m_.fy[u], m_.fz[u]};
              hit = hn::Or(hit, SpheresHit(ps, rs, Broadcast(d_, pu), hn::Set(d_, m_.f_r_self[u])));
            }
          }
          Add(hit);
        }
      }
    }
  }

  // Some lane's sphere (centre c, radius r padded) meets the node's padded bounding sphere.
  bool HitsNode(int node, const V3& c, V r, V pad) const {
    const BatchNode& n = m_.fixed_nodes[node];
    return !hn::AllFalse(d_, SpheresHit(c, r, Broadcast(d_, n.center), hn::Add(hn::Set(d_, n.radius), pad)));
  }

  const BatchModel& m_;
  BatchScratch& s_;
  D d_;
  std::size_t n_;
  M hit_ = hn::FirstN(D(), 0);
  V t_ = hn::Zero(D());  // the lanes' interpolation parameters
  bool first_hit_ = false;
};

std::size_t LanesImpl() { return hn::Lanes(D()); }
const char* TargetNameImpl() { return hwy::TargetName(HWY_TARGET); }
std::uint64_t CollidingLanesImpl(const BatchModel& model, BatchScratch* scratch, bool first_hit,
                                 bool recent_hits_first) {
  return Kernel(model, scratch).Run(first_hit, recent_hits_first);
}

}  // namespace HWY_NAMESPACE
}  // namespace vsrrt::internal
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vsrrt::internal {

HWY_EXPORT(LanesImpl);
HWY_EXPORT(TargetNameImpl);
HWY_EXPORT(CollidingLanesImpl);

std::size_t BatchLanes() { return HWY_DYNAMIC_DISPATCH(LanesImpl)(); }
const char* BatchTargetName() { return HWY_DYNAMIC_DISPATCH(TargetNameImpl)(); }
std::vector<std::int64_t> BatchTargets() {
  std::vector<std::int64_t> out;
  for (std::int64_t t = hwy::SupportedTargets() & HWY_TARGETS; t != 0; t &= t - 1) out.push_back(t & -t);
  return out;
}
void UseBatchTargetForTest(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }
void UseBatchTargetNamed(const char* name) {
  for (std::int64_t t : BatchTargets())
    if (std::string(hwy::TargetName(t)) == name) UseBatchTargetForTest(t);
}
std::uint64_t CollidingLanes(const BatchModel& model, BatchScratch* scratch, bool first_hit,
                             bool recent_hits_first) {
  return HWY_DYNAMIC_DISPATCH(CollidingLanesImpl)(model, scratch, first_hit, recent_hits_first);
}

}  // namespace vsrrt::internal
#endif
