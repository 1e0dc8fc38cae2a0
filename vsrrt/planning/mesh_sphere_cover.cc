#include "vsrrt/planning/mesh_sphere_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <map>
#include <queue>
#include <unordered_map>
#include <cstdint>
#include <set>
#include <array>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// A small triangle of the subdivided surface, the unit the cover must contain.
struct Unit {
  Vector3 v[3];
  Vector3 centroid;
  Vector3 normal;  // unit normal of the source triangle (its side is unknown: both are tried)
  double radius;   // max distance from the centroid to a vertex
};

std::vector<Unit> Subdivide(const TriangleMesh& mesh, double max_edge) {
  std::vector<Unit> units;
  for (const auto& t : mesh.triangles) {
    const Vector3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vector3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-15) continue;  // zero area: its points lie on the other triangles' edges
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int k = std::max(1, static_cast<int>(std::ceil(longest / max_edge)));
    const auto at = [&](int i, int j) -> Vector3 { return a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k); };
    const auto add = [&](const Vector3& p, const Vector3& q, const Vector3& r) {
      Unit u{{p, q, r}, (p + q + r) / 3, n.normalized(), 0};
      for (const Vector3& v : u.v) u.radius = std::max(u.radius, (v - u.centroid).norm());
      units.push_back(u);
    };
    for (int i = 0; i < k; ++i)
      for (int j = 0; i + j < k; ++j) {
        add(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j < k - 1) add(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  return units;
}

bool Covers(const MeshSphere& s, const Unit& u) {
  const double reach = s.radius + u.radius;
  if ((u.centroid - s.center).squaredNorm() > reach * reach) return false;
  for (const Vector3& v : u.v)
    if ((v - s.center).squaredNorm() > s.radius * s.radius) return false;
  return true;
}

// The sphere centred at c whose excess over the solid is `excess` (radius <= 0: none).
MeshSphere SphereAt(const MeshSolid& solid, const Vector3& c, double excess) {
  const double d = solid.SurfaceDistance(c);
  return {c, solid.Contains(c) ? d + excess : excess - d};
}

// Spheres containing unit u with centres on the ray from its centroid along +-normal: for each side the
// one at the largest depth that still contains u, and one at half that depth (smaller, flatter spheres
// cover more of a curved or edged surface).
std::vector<MeshSphere> GrowFrom(const MeshSolid& solid, const Unit& u, double excess, double max_depth) {
  std::vector<MeshSphere> out{SphereAt(solid, u.centroid, excess)};
  for (const double side : {1.0, -1.0}) {
    const Vector3 dir = u.normal * side;
    double covered_t = 0, failed_t = -1;
    for (double t = excess / 4; t <= max_depth; t *= 2) {
      const MeshSphere s = SphereAt(solid, u.centroid + dir * t, excess);
      if (s.radius > 0 && Covers(s, u)) {
        covered_t = t;
      } else {
        failed_t = t;
        break;
      }
    }
    // Refine between the last covering step and the first failing one.
    for (int i = 0; i < 5 && failed_t > 0; ++i) {
      const double t = 0.5 * (covered_t + failed_t);
      const MeshSphere s = SphereAt(solid, u.centroid + dir * t, excess);
      (s.radius > 0 && Covers(s, u) ? covered_t : failed_t) = t;
    }
    if (covered_t <= 0) continue;
    for (const double t : {covered_t, covered_t / 2}) {
      const MeshSphere s = SphereAt(solid, u.centroid + dir * t, excess);
      if (s.radius > 0 && Covers(s, u)) out.push_back(s);
    }
  }
  return out;
}

// Units bucketed by centroid in a uniform grid, for sphere range queries.
class UnitIndex {
 public:
  UnitIndex(const std::vector<Unit>& units, double cell) : units_(units), cell_(cell) {
    for (std::size_t i = 0; i < units.size(); ++i) {
      max_radius_ = std::max(max_radius_, units[i].radius);
      grid_[Key(Cell(units[i].centroid))].push_back(static_cast<int>(i));
    }
  }
  // Indices of the units the sphere contains, ascending.
  std::vector<int> Covered(const MeshSphere& s) const {
    std::vector<int> out;
    const double reach = s.radius + max_radius_;
    const Eigen::Vector3i lo = Cell(s.center - Vector3::Constant(reach)), hi = Cell(s.center + Vector3::Constant(reach));
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const auto it = grid_.find(Key({x, y, z}));
          if (it == grid_.end()) continue;
          for (int k : it->second)
            if (Covers(s, units_[k])) out.push_back(k);
        }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  Eigen::Vector3i Cell(const Vector3& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
            static_cast<int>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t Key(const Eigen::Vector3i& c) {
    const auto part = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1fffff); };
    return part(c.x()) | part(c.y()) << 21 | part(c.z()) << 42;
  }
  const std::vector<Unit>& units_;
  double cell_;
  double max_radius_ = 0;
  std::unordered_map<std::uint64_t, std::vector<int>> grid_;
};

}  // namespace

MeshSolid::MeshSolid(const TriangleMesh& mesh) : mesh_(mesh), bvh_(mesh) {
  // Watertight when every edge borders exactly two triangles.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
  watertight_ = std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; });
}

double MeshSolid::SurfaceDistance(const Vector3& p) const { return std::sqrt(bvh_.SquaredDistance(p)); }

bool MeshSolid::Contains(const Vector3& p) const {
  if (watertight_) return bvh_.Contains(p);
  // The generalized winding number (sum of solid angles / 4 pi): robust to stray open triangles, which
  // would flip a ray's crossing parity.
  double omega = 0;
  for (const auto& t : mesh_.triangles) {
    const Vector3 A = mesh_.vertices[t[0]] - p, B = mesh_.vertices[t[1]] - p, C = mesh_.vertices[t[2]] - p;
    const double la = A.norm(), lb = B.norm(), lc = C.norm();
    omega += 2 * std::atan2(A.dot(B.cross(C)), la * lb * lc + A.dot(B) * lc + A.dot(C) * lb + B.dot(C) * la);
  }
  return std::abs(omega) > 2 * std::numbers::pi;
}

std::vector<MeshSphere> CoverMeshWithSpheres(const TriangleMesh& mesh, double max_excess) {
  if (!(max_excess > 0) || !std::isfinite(max_excess)) Throw("mesh sphere cover: max_excess = {} m must be > 0", max_excess);
  if (mesh.triangles.empty()) Throw("mesh sphere cover: the mesh has no triangles");
  const MeshSolid solid(mesh);
  const std::vector<Unit> units = Subdivide(mesh, max_excess);
  const UnitIndex index(units, 2 * max_excess);
  const double max_depth = (mesh.max() - mesh.min()).norm();

  // Candidates grown from one unit per cell of a grid twice the unit size, with what each contains.
  std::vector<MeshSphere> candidates;
  std::vector<std::vector<int>> contents;
  std::set<std::array<long, 3>> seeded;
  const double cell = 2 * max_excess;
  const auto add = [&](const MeshSphere& s) {
    candidates.push_back({s.center, s.radius + 1e-9});  // rounding must not leave a vertex outside
    contents.push_back(index.Covered(candidates.back()));
  };
  for (const Unit& u : units) {
    const std::array<long, 3> key{std::lround(std::floor(u.centroid.x() / cell)), std::lround(std::floor(u.centroid.y() / cell)),
                                  std::lround(std::floor(u.centroid.z() / cell))};
    if (!seeded.insert(key).second) continue;
    for (const MeshSphere& s : GrowFrom(solid, u, max_excess, max_depth)) add(s);
  }

  // Lazy greedy set cover: the candidate containing the most uncovered units first.
  std::vector<int> count(units.size(), 0);
  std::vector<MeshSphere> spheres;
  std::vector<std::vector<int>> chosen_contents;
  const auto gain = [&](int c) {
    int g = 0;
    for (int k : contents[c]) g += count[k] == 0;
    return g;
  };
  std::priority_queue<std::pair<int, int>> queue;  // (gain, -index): ties go to the earlier candidate
  for (int c = 0; c < static_cast<int>(candidates.size()); ++c) queue.emplace(static_cast<int>(contents[c].size()), -c);
  while (!queue.empty()) {
    const int c = -queue.top().second;
    queue.pop();
    const int g = gain(c);
    if (g == 0) continue;
    if (!queue.empty() && g < queue.top().first) {
      queue.emplace(g, -c);
      continue;
    }
    for (int k : contents[c]) ++count[k];
    spheres.push_back(candidates[c]);
    chosen_contents.push_back(contents[c]);
  }
  // Units no candidate contains (between seeds on sharp features) grow their own spheres.
  for (std::size_t i = 0; i < units.size(); ++i) {
    if (count[i] > 0) continue;
    MeshSphere best{};
    for (const MeshSphere& s : GrowFrom(solid, units[i], max_excess, max_depth))
      if (s.radius > best.radius) best = s;
    best.radius += 1e-9;
    std::vector<int> covered = index.Covered(best);
    if (std::find(covered.begin(), covered.end(), static_cast<int>(i)) == covered.end())
      Throw("mesh sphere cover: internal error, a sphere grown from a unit does not contain it");
    for (int k : covered) ++count[k];
    spheres.push_back(best);
    chosen_contents.push_back(std::move(covered));
  }
  // Drop, smallest first, spheres whose units all have another.
  std::vector<int> order(spheres.size());
  for (std::size_t s = 0; s < order.size(); ++s) order[s] = static_cast<int>(s);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return spheres[a].radius < spheres[b].radius; });
  std::vector<bool> keep(spheres.size(), true);
  for (int s : order) {
    const auto& in = chosen_contents[s];
    if (!std::all_of(in.begin(), in.end(), [&](int k) { return count[k] >= 2; })) continue;
    keep[s] = false;
    for (int k : in) --count[k];
  }
  std::vector<MeshSphere> out;
  for (std::size_t s = 0; s < spheres.size(); ++s)
    if (keep[s]) out.push_back(spheres[s]);
  return out;
}

}  // namespace vsrrt
