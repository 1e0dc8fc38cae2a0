#include "vsrrt/planning/internal/pair_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

namespace vsrrt::internal {

namespace {

constexpr double kCellSlack = 0.002;   // [m] a far sphere moves at most this per joint from a cell's centre
constexpr std::size_t kMaxBuiltTables = 64;  // kept per process
constexpr double kLimitSlack = 1e-3;   // [rad] the grid reaches past the joint limits (float rounding)
constexpr double kIndexSlack = 1e-5;   // [rad] a lane's float cell index may be off by less
constexpr double kGapSlack = 1e-5;     // [m] beyond the float kernel's error: a cleared pair it would call free

// The bodies below `near` down to `far` (parents first); empty when near is not an ancestor of far.
std::vector<int> PathBelow(const RobotCollisionModel& m, int near, int far) {
  std::vector<int> path;
  for (int b = far; b >= 0; b = m.bodies()[b].parent) {
    if (b == near) {
      std::reverse(path.begin(), path.end());
      return path;
    }
    path.push_back(b);
  }
  return {};
}

// A sphere of the near body and one of the far body (indices into RobotCollisionModel::spheres()).
struct SpherePair {
  int near, far;
};

enum class Proximity { kApart, kNear, kOverlap };

// The pair's geometry: the near body's spheres in its frame, the far body's in its own, and the chain
// between them with its one or two active joints.
class PairGeometry {
 public:
  PairGeometry(const RobotCollisionModel& m, const VectorX& q_fixed, int near, int far, std::vector<int> path,
               std::vector<int> active_at, double margin)
      : m_(m), q_fixed_(q_fixed), near_(m.bodies()[near]), far_(m.bodies()[far]), path_(std::move(path)),
        active_at_(std::move(active_at)), pad_(m.params().self_padding + margin) {}

  int num_joints() const { return static_cast<int>(active_at_.size()); }

  // Pose of path bodies [from, to) composed, the active joints at q (the others at q_fixed).
  RigidTransform Chain(std::size_t from, std::size_t to, const double* q) const {
    RigidTransform X;
    for (std::size_t i = from; i < to; ++i) {
      const RigidBody& b = m_.bodies()[path_[i]];
      const auto at = std::find(active_at_.begin(), active_at_.end(), static_cast<int>(i));
      const double v = at == active_at_.end() ? q_fixed_[b.joint] : q[at - active_at_.begin()];
      X = X * (b.X_PJ * b.Motion(v));
    }
    return X;
  }

  // R_j of the bound (pair_table.h): how far a far sphere centre moves per radian of joint j at most.
  double Lever(int j) const {
    if (j + 1 == num_joints()) return FarReach(j, /*to_axis=*/true);
    // The next joint's origin in this joint's body frame (its distance to this origin is constant), plus
    // the far spheres' distance to that origin.
    const double q[2] = {0, 0};
    const std::size_t at = active_at_[j], next = active_at_[j + 1];
    const double between = (Chain(at + 1, next, q) * m_.bodies()[path_[next]].X_PJ).p.norm();
    return between + FarReach(j + 1, /*to_axis=*/false);
  }

  // The sphere pairs the kernel tests (those of allowed link pairs left out), far sphere by far sphere.
  std::vector<SpherePair> CheckedPairs() const {
    std::vector<SpherePair> out;
    for (int f = far_.sphere_begin; f < far_.sphere_end; ++f)
      for (int n = near_.sphere_begin; n < near_.sphere_end; ++n)
        if (!m_.link_allowed(m_.spheres()[n].link, m_.spheres()[f].link)) out.push_back({n, f});
    return out;
  }

  // Every value the table depends on but the active joints' rows and limits (the key of built tables).
  std::vector<double> Key() const {
    std::vector<double> key{pad_};
    for (const RigidBody* body : {&near_, &far_})
      for (int s = body->sphere_begin; s < body->sphere_end; ++s) {
        const CollisionSphere& c = m_.spheres()[s];
        key.insert(key.end(), {c.p_BS.x(), c.p_BS.y(), c.p_BS.z(), c.radius, static_cast<double>(c.link)});
      }
    for (int a : near_.links)
      for (int b : far_.links) key.push_back(m_.link_allowed(a, b));
    for (std::size_t i = 0; i < path_.size(); ++i) {
      const RigidBody& b = m_.bodies()[path_[i]];
      key.insert(key.end(), b.X_PJ.R.data(), b.X_PJ.R.data() + 9);
      key.insert(key.end(), {b.X_PJ.p.x(), b.X_PJ.p.y(), b.X_PJ.p.z(), b.axis.x(), b.axis.y(), b.axis.z(),
                             static_cast<double>(b.prismatic)});
      const bool active = std::find(active_at_.begin(), active_at_.end(), static_cast<int>(i)) != active_at_.end();
      key.push_back(active ? std::numeric_limits<double>::infinity() : q_fixed_[b.joint]);
    }
    return key;
  }

  // The far body in the near body's frame with the active joints at q.
  RigidTransform FarPose(const double* q) const { return Chain(0, path_.size(), q); }
  // The pair's far sphere centre in the far body's frame.
  const Vector3& FarCentre(const SpherePair& p) const { return m_.spheres()[p.far].p_BS; }

  // Whether the pair's padded spheres (the far centre p_far in the near body's frame) are more than
  // `slack` apart, within it, or overlap by more than it.
  Proximity Compare(const SpherePair& p, const Vector3& p_far, double slack) const {
    const CollisionSphere &n = m_.spheres()[p.near], &f = m_.spheres()[p.far];
    const double d2 = (p_far - n.p_BS).squaredNorm(), touch = n.radius + f.radius + 2 * pad_;
    if (d2 > (touch + slack) * (touch + slack)) return Proximity::kApart;
    return touch > slack && d2 < (touch - slack) * (touch - slack) ? Proximity::kOverlap : Proximity::kNear;
  }

 private:
  // The far sphere centres' largest distance to joint j's axis (to_axis) or to its origin (constant as
  // the joints turn: the far body turns about that axis, or about axes through points before it).
  double FarReach(int j, bool to_axis) const {
    const double q[2] = {0, 0};
    const std::size_t at = active_at_[j];
    const RigidTransform X_JF = Chain(at + 1, path_.size(), q);  // far body in joint j's body frame
    const Vector3& axis = m_.bodies()[path_[at]].axis;
    double reach = 0;
    for (int s = far_.sphere_begin; s < far_.sphere_end; ++s) {
      const Vector3 u = X_JF * m_.spheres()[s].p_BS;
      reach = std::max(reach, to_axis ? (u - u.dot(axis) * axis).norm() : u.norm());
    }
    return reach;
  }

  const RobotCollisionModel& m_;
  const VectorX& q_fixed_;
  const RigidBody& near_;
  const RigidBody& far_;
  std::vector<int> path_;
  std::vector<int> active_at_;  // indices into path_ of the bodies with active joints
  double pad_;
};

// A uniform grid over the active joints' ranges.
struct Grid {
  int n = 1;
  double lo[2] = {0, 0}, cell[2] = {1, 1}, lever[2] = {0, 0};
  int cells[2] = {1, 1};
};

// Clears the cells of the box [b0, e0) x [b1, e1) where its `near` sphere pairs (the other pairs are apart
// in the whole box) are apart, splitting the box where they are not. A pair apart at the centre by more
// than the box's motion bound is apart in every box inside it (a box inside is nearer its own centre
// than that bound by the distance between the centres): the children get only the pairs still near.
void Clear(const PairGeometry& g, const Grid& grid, const int b[2], const int e[2], const std::vector<SpherePair>& near,
           BatchPairTable* t) {
  double q[2], slack = kGapSlack, reach[2] = {0, 0};
  bool leaf = true;
  for (int j = 0; j < grid.n; ++j) {
    q[j] = grid.lo[j] + 0.5 * (b[j] + e[j]) * grid.cell[j];
    reach[j] = grid.lever[j] * (0.5 * (e[j] - b[j]) * grid.cell[j] + kIndexSlack);
    slack += reach[j];
    leaf = leaf && e[j] - b[j] == 1;
  }
  const RigidTransform X = g.FarPose(q);
  std::vector<SpherePair> still_near;
  Vector3 p_far;
  for (std::size_t i = 0; i < near.size(); ++i) {
    const SpherePair& p = near[i];
    if (i == 0 || p.far != near[i - 1].far) p_far = X * g.FarCentre(p);  // the pairs come far sphere by far sphere
    const Proximity proximity = g.Compare(p, p_far, slack);
    if (proximity == Proximity::kOverlap) return;  // these spheres meet everywhere in the box: no cell clears
    if (proximity == Proximity::kNear) still_near.push_back(p);
  }
  if (still_near.empty()) {
    for (int i = b[0]; i < e[0]; ++i)
      for (int k = b[1]; k < e[1]; ++k) t->may_collide[static_cast<std::size_t>(i) * grid.cells[1] + k] = 0;
    return;
  }
  if (leaf) return;  // a single cell: tested sphere by sphere
  const int split = grid.n == 2 && (e[0] - b[0] == 1 || (e[1] - b[1] > 1 && reach[1] > reach[0])) ? 1 : 0;
  const int mid = (b[split] + e[split]) / 2;
  int e_low[2] = {e[0], e[1]}, b_high[2] = {b[0], b[1]};
  e_low[split] = mid;
  b_high[split] = mid;
  Clear(g, grid, b, e_low, still_near, t);
  Clear(g, grid, b_high, e, still_near, t);
}

// Cells about 2 kCellSlack / R_j wide over the joints' ranges (at most kMaxPairTableCells), in the
// table's float lo and 1 / cell, which define the cells for the kernel and for the build alike.
Grid MakeGrid(const PairGeometry& g, const double range[2], BatchPairTable* t) {
  Grid grid;
  grid.n = t->num_joints = g.num_joints();
  double count = 1;
  for (int j = 0; j < grid.n; ++j) {
    grid.lever[j] = g.Lever(j);
    grid.cells[j] = std::max(1, static_cast<int>(std::ceil(range[j] * grid.lever[j] / (2 * kCellSlack))));
    count *= grid.cells[j];
  }
  const double shrink = count > kMaxPairTableCells ? std::pow(count / kMaxPairTableCells, 1.0 / grid.n) : 1.0;
  for (int j = 0; j < grid.n; ++j) {
    grid.cells[j] = std::max(1, static_cast<int>(std::floor(grid.cells[j] / shrink)));
    t->cells[j] = grid.cells[j];
    t->inv_cell[j] = static_cast<float>(grid.cells[j] / range[j]);
    grid.lo[j] = t->lo[j];
    grid.cell[j] = 1.0 / static_cast<double>(t->inv_cell[j]);
  }
  t->may_collide.assign(static_cast<std::size_t>(grid.cells[0]) * grid.cells[1], 1);
  return grid;
}

}  // namespace

std::optional<BatchPairTable> BuildPairTable(const RobotCollisionModel& model, const std::vector<int>& active,
                                             const VectorX& q_fixed, int body_a, int body_b, double margin) {
  int near = body_a, far = body_b;
  std::vector<int> path = PathBelow(model, near, far);
  if (path.empty()) std::swap(near, far), path = PathBelow(model, near, far);
  if (path.empty() || model.bodies()[near].bound_radius < 0 || model.bodies()[far].bound_radius < 0) return std::nullopt;
  std::vector<int> active_at;
  BatchPairTable t;
  double range[2] = {0, 0};
  for (std::size_t i = 0; i < path.size(); ++i) {
    const RigidBody& b = model.bodies()[path[i]];
    const auto row = std::find(active.begin(), active.end(), b.joint);
    if (row == active.end()) continue;
    if (b.prismatic || active_at.size() == 2) return std::nullopt;
    const Joint& joint = model.robot().joints()[model.robot().movable_joints()[b.joint]];
    if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) return std::nullopt;
    const int j = static_cast<int>(active_at.size());
    t.q_row[j] = static_cast<int>(row - active.begin());
    t.lo[j] = static_cast<float>(joint.lower - kLimitSlack);
    range[j] = joint.upper - joint.lower + 2 * kLimitSlack;
    active_at.push_back(static_cast<int>(i));
  }
  if (active_at.empty()) return std::nullopt;
  const PairGeometry g(model, q_fixed, near, far, std::move(path), std::move(active_at), margin);
  // Built once per process and geometry (a checker is built per plan, the Panda's table takes ~15 ms).
  std::vector<double> key = g.Key();
  key.insert(key.end(), {static_cast<double>(t.q_row[0]), static_cast<double>(t.q_row[1]), t.lo[0], t.lo[1], range[0], range[1]});
  static std::mutex mutex;
  static std::map<std::vector<double>, BatchPairTable> built;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = built.find(key); it != built.end()) return it->second;
  const Grid grid = MakeGrid(g, range, &t);
  const int b[2] = {0, 0}, e[2] = {grid.cells[0], grid.cells[1]};
  Clear(g, grid, b, e, g.CheckedPairs(), &t);
  if (built.size() >= kMaxBuiltTables) built.clear();  // e.g. a fixed finger opening per problem
  built.emplace(std::move(key), t);
  return t;
}

}  // namespace vsrrt::internal
