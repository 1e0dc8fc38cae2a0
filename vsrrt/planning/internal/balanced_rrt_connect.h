#pragma once
// Internal (OMPL types; included only by motion_planner.cc and the tests): RRT-Connect with balanced trees.

#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/StateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>

namespace vsrrt::internal {

/// RRT-Connect (Kuffner & LaValle, ICRA 2000) whose two trees are kept balanced: every iteration extends
/// the tree with fewer states (the start tree on a tie) by at most `range` toward a uniform sample, then
/// greedily connects the other tree to the new state along the straight segment (steps of `range`).
/// Every `larger_tree_period`-th iteration extends the larger tree instead, so that a tree that cannot
/// grow at all (a goal enclosed by obstacles) does not stop the other one.
///
/// OMPL's RRTConnect alternates the trees instead. When the goal sits in a pocket (a gripper between
/// objects on a shelf), nearly every extension of the goal tree fails: its tree stays at a few states
/// while the start tree fills the free space elsewhere, and the two never meet (MotionBenchMaker two-arm
/// "hard": 22 goal-tree vs 49,000 start-tree states after 10 s). Balancing gives the small tree the
/// iterations until it has grown out of its pocket (docs/BENCHMARKS.md, MoveIt problems).
///
/// Goals: a GoalSampleableRegion; goal-tree roots are sampled as OMPL's RRTConnect does (one more each
/// time the goal tree has over twice as many states as roots sampled). Motions are checked start tree
/// outwards as OMPL's RRTConnect does: a start-tree edge with checkMotion(parent, child), a goal-tree edge
/// with isValid(child) && checkMotion(child, parent). Without an exact solution the start-tree branch
/// ending nearest the goal is added as an approximate solution. Parameters: "range" (state-space distance;
/// 0 = 0.2 x the space's maximum extent, as OMPL's default), "larger_tree_period" (>= 1, default 1000).
class BalancedRrtConnect : public ompl::base::Planner {
 public:
  explicit BalancedRrtConnect(const ompl::base::SpaceInformationPtr& si);
  ~BalancedRrtConnect() override;

  /// Max extension per step (state-space distance); 0 selects the default in setup().
  void setRange(double range) { range_ = range; }
  double getRange() const { return range_; }
  /// Every this many iterations the larger tree is extended instead of the smaller (>= 1).
  void setLargerTreePeriod(int period) { larger_tree_period_ = period < 1 ? 1 : period; }
  int getLargerTreePeriod() const { return larger_tree_period_; }

  void setup() override;
  void clear() override;
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

 private:
  struct Motion {
    ompl::base::State* state = nullptr;
    Motion* parent = nullptr;
  };
  using Tree = std::shared_ptr<ompl::NearestNeighbors<Motion*>>;
  enum class Grow { kTrapped, kAdvanced, kReached };

  // Extends `tree` from `from` toward `target` by at most range_; the new motion in *added.
  Grow Extend(Tree& tree, bool start_tree, Motion* from, const ompl::base::State* target, Motion** added);
  Motion* AddMotion(Tree& tree, const ompl::base::State* state, Motion* parent);
  void FreeMemory();

  double range_ = 0;
  int larger_tree_period_ = 1000;
  std::uint64_t iterations_ = 0;
  Tree start_tree_, goal_tree_;
  ompl::base::StateSamplerPtr sampler_;
  ompl::base::State* scratch_ = nullptr;  // interpolated state of Extend()
  std::pair<Motion*, Motion*> connection_{nullptr, nullptr};
};

}  // namespace vsrrt::internal
