#include "vsrrt/planning/internal/fast_rrt_connect.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/split_mix64.h"
#include "vsrrt/planning/internal/nearest_kernel.h"

namespace vsrrt::internal {

namespace {

// A tree of states stored flat (d values per state), each with its parent (-1 for a root), and in float
// blocks for the nearest-neighbour scan.
class Tree {
 public:
  explicit Tree(int d) : d_(d), blocks_(d) {}
  int Add(const double* q, int parent) {
    states_.insert(states_.end(), q, q + d_);
    parent_.push_back(parent);
    blocks_.Add(q);
    return static_cast<int>(parent_.size()) - 1;
  }
  int size() const { return static_cast<int>(parent_.size()); }
  const double* state(int i) const { return states_.data() + static_cast<std::size_t>(i) * d_; }
  int parent(int i) const { return parent_[i]; }
  // Nearest state by squared L2 distance (a linear scan in SIMD lanes: the trees of these problems stay
  // small).
  int Nearest(const double* q) const { return blocks_.Nearest(q); }
  // States from the root to i.
  std::vector<VectorX> Branch(int i) const {
    std::vector<VectorX> out;
    for (; i >= 0; i = parent_[i]) out.push_back(Eigen::Map<const VectorX>(state(i), d_));
    std::reverse(out.begin(), out.end());
    return out;
  }

 private:
  int d_;
  std::vector<double> states_;
  std::vector<int> parent_;
  NearestBlocks blocks_;
};

// Uniform samples in the joint limits from SplitMix64: a few cycles per joint, where std::mt19937_64 with
// uniform_real_distribution was 5 % of planning.
class UniformSampler {
 public:
  UniformSampler(std::uint64_t seed, const VectorX& lower, const VectorX& upper)
      : rng_(seed), lower_(lower), width_(upper - lower) {}
  void Sample(double* q) {
    for (int k = 0, d = static_cast<int>(lower_.size()); k < d; ++k) q[k] = lower_[k] + width_[k] * rng_.Uniform();
  }

 private:
  SplitMix64 rng_;
  VectorX lower_, width_;
};

enum class Grow { kTrapped, kAdvanced, kReached };

class Planner {
 public:
  Planner(const BatchCollisionChecker& checker, const FastRrtConnectParams& params)
      : checker_(checker), p_(params), d_(checker.dim()), tmp_(d_) {}

  // Extends `tree` toward q by at most range; the new state's index in *added. `near`: the tree's state
  // nearest to q when the caller knows it, else -1.
  Grow Extend(Tree* tree, const double* q, int* added, int near = -1) {
    if (near < 0) near = tree->Nearest(q);
    const double* from = tree->state(near);
    double dist2 = 0;
    for (int k = 0; k < d_; ++k) dist2 += (q[k] - from[k]) * (q[k] - from[k]);
    const double dist = std::sqrt(dist2);
    const bool reach = dist <= p_.range;
    const double* to = q;
    if (!reach) {
      const double t = p_.range / dist;
      for (int k = 0; k < d_; ++k) tmp_[k] = from[k] + t * (q[k] - from[k]);
      to = tmp_.data();
    }
    if (!checker_.IsMotionFree(from, to, p_.resolution_m)) return Grow::kTrapped;
    *added = tree->Add(to, near);
    return reach ? Grow::kReached : Grow::kAdvanced;
  }

  const BatchCollisionChecker& checker_;
  const FastRrtConnectParams& p_;
  int d_;
  std::vector<double> tmp_;
};

}  // namespace

FastRrtConnectResult FastRrtConnect(const BatchCollisionChecker& checker, const VectorX& lower, const VectorX& upper,
                                    const VectorX& start, const std::vector<VectorX>& goals,
                                    const FastRrtConnectParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  const int d = checker.dim();
  FastRrtConnectResult result;
  for (const VectorX& g : goals) {
    if (checker.IsMotionFree(start.data(), g.data(), params.resolution_m)) {
      result.solved = true;
      result.path = {start, g};
      result.num_states = 2;
      return result;
    }
  }
  Planner planner(checker, params);
  Tree trees[2] = {Tree(d), Tree(d)};
  trees[0].Add(start.data(), -1);
  for (const VectorX& g : goals) trees[1].Add(g.data(), -1);
  UniformSampler sampler(params.seed, lower, upper);
  std::vector<double> sample(d), target(d);
  for (std::uint64_t iter = 1;; ++iter) {
    if (iter % 32 == 0 &&
        SecondsSince(t0) > params.time_limit_s) {
      result.iterations = iter;
      break;
    }
    int grow = trees[0].size() <= trees[1].size() ? 0 : 1;
    if (iter % params.larger_tree_period == 0) grow = 1 - grow;
    sampler.Sample(sample.data());
    int added = -1;
    if (planner.Extend(&trees[grow], sample.data(), &added) == Grow::kTrapped) continue;
    std::copy(trees[grow].state(added), trees[grow].state(added) + d, target.begin());
    Tree& other = trees[1 - grow];
    // Each step toward the target ends nearer to it than every other state of the tree (by the range it
    // advanced): the next step starts there without a search.
    int reached = -1;
    Grow g = planner.Extend(&other, target.data(), &reached);
    while (g == Grow::kAdvanced) g = planner.Extend(&other, target.data(), &reached, reached);
    if (g != Grow::kReached) continue;
    const int in_start = grow == 0 ? added : reached, in_goal = grow == 0 ? reached : added;
    result.path = trees[0].Branch(in_start);
    std::vector<VectorX> back = trees[1].Branch(in_goal);
    back.pop_back();  // the meeting state, already at the end of the start branch
    result.path.insert(result.path.end(), back.rbegin(), back.rend());
    result.solved = true;
    result.iterations = iter;
    break;
  }
  result.num_states = trees[0].size() + trees[1].size();
  return result;
}

namespace {

double Length(const std::vector<VectorX>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

// Drops vertices: from each kept vertex, the farthest later one reachable by a free straight motion.
void SkipVertices(const BatchCollisionChecker& checker, std::vector<VectorX>* path, double resolution) {
  std::vector<VectorX> out{path->front()};
  std::size_t i = 0;
  while (i + 1 < path->size()) {
    std::size_t j = path->size() - 1;
    while (j > i + 1 && !checker.IsMotionFree((*path)[i].data(), (*path)[j].data(), resolution)) --j;
    out.push_back((*path)[j]);
    i = j;
  }
  *path = std::move(out);
}

// Between random points of two different segments, when the straight motion is free and shorter.
bool RandomShortcut(const BatchCollisionChecker& checker, std::vector<VectorX>* path, double resolution,
                    std::mt19937_64& rng) {
  const int segments = static_cast<int>(path->size()) - 1;
  if (segments < 2) return false;
  std::uniform_int_distribution<int> pick(0, segments - 1);
  std::uniform_real_distribution<double> unit(0, 1);
  int s1 = pick(rng), s2 = pick(rng);
  if (s1 == s2) return false;
  if (s1 > s2) std::swap(s1, s2);
  const double t1 = unit(rng), t2 = unit(rng);
  const VectorX a = (*path)[s1] + t1 * ((*path)[s1 + 1] - (*path)[s1]);
  const VectorX b = (*path)[s2] + t2 * ((*path)[s2 + 1] - (*path)[s2]);
  double old_length = ((*path)[s1 + 1] - a).norm() + (b - (*path)[s2]).norm();
  for (int k = s1 + 1; k < s2; ++k) old_length += ((*path)[k + 1] - (*path)[k]).norm();
  if ((b - a).norm() >= old_length - 1e-9) return false;
  if (!checker.IsMotionFree(a.data(), b.data(), resolution)) return false;
  // The pieces kept of the two segments, re-checked at their own discretization (the motion checks a).
  if (!checker.IsMotionFree((*path)[s1].data(), a.data(), resolution) ||
      !checker.IsMotionFree(b.data(), (*path)[s2 + 1].data(), resolution))
    return false;
  std::vector<VectorX> out(path->begin(), path->begin() + s1 + 1);
  out.push_back(a);
  out.push_back(b);
  out.insert(out.end(), path->begin() + s2 + 1, path->end());
  *path = std::move(out);
  return true;
}

// Cuts each corner at a quarter of its two segments (Chaikin) where the three new motions are free.
void CutCorners(const BatchCollisionChecker& checker, std::vector<VectorX>* path, double resolution) {
  std::vector<VectorX> out{path->front()};
  for (std::size_t i = 1; i + 1 < path->size(); ++i) {
    const VectorX& v = (*path)[i];
    const VectorX a = v + 0.25 * (out.back() - v);
    const VectorX b = v + 0.25 * ((*path)[i + 1] - v);
    if (checker.IsMotionFree(out.back().data(), a.data(), resolution) &&
        checker.IsMotionFree(a.data(), b.data(), resolution) &&
        checker.IsMotionFree(b.data(), (*path)[i + 1].data(), resolution)) {
      out.push_back(a);
      out.push_back(b);
    } else {
      out.push_back(v);
    }
  }
  out.push_back(path->back());
  *path = std::move(out);
}

}  // namespace

std::vector<VectorX> ShortcutPath(const BatchCollisionChecker& checker, std::vector<VectorX> path, double resolution,
                                  double time_limit_s, std::uint64_t seed) {
  if (path.size() < 3) return path;
  const auto t0 = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    return SecondsSince(t0) > time_limit_s;
  };
  std::mt19937_64 rng(seed);
  SkipVertices(checker, &path, resolution);
  for (int round = 0; round < 3 && path.size() > 2 && !out_of_time(); ++round) {
    const double before = Length(path);
    for (int k = 0; k < 4 * static_cast<int>(path.size()) + 20 && !out_of_time(); ++k)
      RandomShortcut(checker, &path, resolution, rng);
    SkipVertices(checker, &path, resolution);
    if (out_of_time()) break;
    CutCorners(checker, &path, resolution);
    SkipVertices(checker, &path, resolution);
    if (Length(path) > before - 1e-4 * before) break;
  }
  return path;
}

}  // namespace vsrrt::internal
