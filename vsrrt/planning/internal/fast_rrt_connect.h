#pragma once
// Internal: RRT-Connect with balanced trees on the batch collision checker, without OMPL (its per-call
// set-up, state allocation and virtual calls dominate problems solved in microseconds), and the path
// simplification that goes with it.

#include <cstdint>
#include <vector>

#include "vsrrt/common/geometry.h"
#include "vsrrt/planning/batch_collision_checker.h"

namespace vsrrt::internal {

struct FastRrtConnectParams {
  double range = 0.5;              ///< Max extension per step (joint-space L2 distance) [rad].
  int larger_tree_period = 1000;   ///< Every this many iterations the larger tree is extended (>= 1).
  double time_limit_s = 1.0;
  std::uint64_t seed = 0;
  double resolution_m = 0.02;      ///< Motion resolution (GroupCollisionChecker::MotionSteps).
};

struct FastRrtConnectResult {
  bool solved = false;
  std::vector<VectorX> path;       ///< Group values, start to goal.
  std::size_t num_states = 0;      ///< In both trees.
  std::uint64_t iterations = 0;
};

/// Balanced RRT-Connect (as BalancedRrtConnect: the smaller tree grows toward a uniform sample, the other
/// connects greedily; the larger grows every larger_tree_period-th iteration). The straight motion from the
/// start to each goal is tried first. Start and goals must be valid; bounds are the joint limits.
FastRrtConnectResult FastRrtConnect(const BatchCollisionChecker& checker, const VectorX& lower, const VectorX& upper,
                                    const VectorX& start, const std::vector<VectorX>& goals,
                                    const FastRrtConnectParams& params);

/// Shortens a valid path: vertices skipped where the straight motion is free, shortcuts between random
/// points of two segments, corners cut (Chaikin) where the cuts are free, within `time_limit_s`. Every
/// change is checked when it is made, so the result is valid; the ends stay.
std::vector<VectorX> ShortcutPath(const BatchCollisionChecker& checker, std::vector<VectorX> path, double resolution_m,
                                  double time_limit_s, std::uint64_t seed);

}  // namespace vsrrt::internal
