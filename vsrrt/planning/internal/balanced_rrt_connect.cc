#include "vsrrt/planning/internal/balanced_rrt_connect.h"

#include <limits>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vsrrt::internal {

BalancedRrtConnect::BalancedRrtConnect(const ob::SpaceInformationPtr& si) : ob::Planner(si, "BalancedRRTConnect") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  specs_.approximateSolutions = true;
  declareParam<double>("range", this, &BalancedRrtConnect::setRange, &BalancedRrtConnect::getRange, "0.:1.:10000.");
  declareParam<int>("larger_tree_period", this, &BalancedRrtConnect::setLargerTreePeriod,
                    &BalancedRrtConnect::getLargerTreePeriod, "1:1:1000000");
}

BalancedRrtConnect::~BalancedRrtConnect() {
  FreeMemory();
  if (scratch_ != nullptr) si_->freeState(scratch_);
}

void BalancedRrtConnect::setup() {
  ob::Planner::setup();
  ompl::tools::SelfConfig config(si_, getName());
  config.configurePlannerRange(range_);
  for (Tree* tree : {&start_tree_, &goal_tree_}) {
    if (!*tree) tree->reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
    (*tree)->setDistanceFunction([this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
  }
  if (scratch_ == nullptr) scratch_ = si_->allocState();
}

void BalancedRrtConnect::FreeMemory() {
  for (Tree* tree : {&start_tree_, &goal_tree_}) {
    if (!*tree) continue;
    std::vector<Motion*> motions;
    (*tree)->list(motions);
    for (Motion* m : motions) {
      si_->freeState(m->state);
      delete m;
    }
    (*tree)->clear();
  }
  connection_ = {nullptr, nullptr};
  iterations_ = 0;
}

void BalancedRrtConnect::clear() {
  ob::Planner::clear();
  sampler_.reset();
  FreeMemory();
}

BalancedRrtConnect::Motion* BalancedRrtConnect::AddMotion(Tree& tree, const ob::State* state, Motion* parent) {
  auto* m = new Motion;
  m->state = si_->cloneState(state);
  m->parent = parent;
  tree->add(m);
  return m;
}

BalancedRrtConnect::Grow BalancedRrtConnect::Extend(Tree& tree, bool start_tree, Motion* from, const ob::State* target,
                                                    Motion** added) {
  const ob::State* to = target;
  bool reach = true;
  const double d = si_->distance(from->state, target);
  if (d > range_) {
    si_->getStateSpace()->interpolate(from->state, target, range_ / d, scratch_);
    to = scratch_;
    reach = false;
  }
  // Both trees' edges are checked start side first (checkMotion assumes its first state valid).
  const bool free = start_tree ? si_->checkMotion(from->state, to) : si_->isValid(to) && si_->checkMotion(to, from->state);
  if (!free) return Grow::kTrapped;
  *added = AddMotion(tree, to, from);
  return reach ? Grow::kReached : Grow::kAdvanced;
}

ob::PlannerStatus BalancedRrtConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  while (const ob::State* s = pis_.nextStart()) AddMotion(start_tree_, s, nullptr);
  if (start_tree_->size() == 0) return ob::PlannerStatus::INVALID_START;
  if (!goal->couldSample()) return ob::PlannerStatus::INVALID_GOAL;
  if (!sampler_) sampler_ = si_->allocStateSampler();

  Motion* approximate = nullptr;
  double approximate_distance = std::numeric_limits<double>::infinity();
  const auto note_start_motion = [&](Motion* m) {
    double distance = 0;
    goal->isSatisfied(m->state, &distance);
    if (distance < approximate_distance) {
      approximate_distance = distance;
      approximate = m;
    }
  };
  {
    std::vector<Motion*> roots;
    start_tree_->list(roots);
    for (Motion* m : roots) note_start_motion(m);
  }

  Motion sample;
  sample.state = si_->allocState();
  bool solved = false;
  while (!ptc && !solved) {
    if (goal_tree_->size() == 0 || pis_.getSampledGoalsCount() < goal_tree_->size() / 2) {
      const ob::State* g = goal_tree_->size() == 0 ? pis_.nextGoal(ptc) : pis_.nextGoal();
      if (g != nullptr) AddMotion(goal_tree_, g, nullptr);
      if (goal_tree_->size() == 0) break;  // no valid goal state before the budget ran out
    }
    const bool larger_turn = ++iterations_ % static_cast<std::uint64_t>(larger_tree_period_) == 0;
    const bool start_side = (start_tree_->size() <= goal_tree_->size()) != larger_turn;
    Tree& tree = start_side ? start_tree_ : goal_tree_;
    Tree& other = start_side ? goal_tree_ : start_tree_;

    sampler_->sampleUniform(sample.state);
    Motion* added = nullptr;
    if (Extend(tree, start_side, tree->nearest(&sample), sample.state, &added) == Grow::kTrapped) continue;
    if (start_side) note_start_motion(added);

    // Connect the other tree to the new state, straight, step by step.
    Motion* tip = other->nearest(added);
    Grow g = Grow::kAdvanced;
    while (g == Grow::kAdvanced) {
      Motion* next = nullptr;
      g = Extend(other, !start_side, tip, added->state, &next);
      if (g == Grow::kTrapped) break;
      tip = next;
      if (!start_side) note_start_motion(tip);
    }
    if (g != Grow::kReached) continue;

    // `tip` (other tree) is a copy of `added`: keep the start-tree one, skip the goal-tree one.
    Motion* start_end = start_side ? added : tip;
    Motion* goal_end = start_side ? tip : added;
    connection_ = {start_end, goal_end};
    std::vector<Motion*> to_start;
    for (Motion* m = start_end; m != nullptr; m = m->parent) to_start.push_back(m);
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (auto it = to_start.rbegin(); it != to_start.rend(); ++it) path->append((*it)->state);
    for (Motion* m = goal_end->parent; m != nullptr; m = m->parent) path->append(m->state);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    solved = true;
  }
  si_->freeState(sample.state);
  if (solved) return ob::PlannerStatus::EXACT_SOLUTION;
  if (approximate != nullptr && approximate->parent != nullptr) {
    std::vector<Motion*> to_start;
    for (Motion* m = approximate; m != nullptr; m = m->parent) to_start.push_back(m);
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (auto it = to_start.rbegin(); it != to_start.rend(); ++it) path->append((*it)->state);
    pdef_->addSolutionPath(path, true, approximate_distance, getName());
    return ob::PlannerStatus::APPROXIMATE_SOLUTION;
  }
  return ob::PlannerStatus::TIMEOUT;
}

void BalancedRrtConnect::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  std::vector<Motion*> motions;
  if (start_tree_) start_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) data.addStartVertex(ob::PlannerDataVertex(m->state, 1));
    else data.addEdge(ob::PlannerDataVertex(m->parent->state, 1), ob::PlannerDataVertex(m->state, 1));
  }
  motions.clear();
  if (goal_tree_) goal_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) data.addGoalVertex(ob::PlannerDataVertex(m->state, 2));
    else data.addEdge(ob::PlannerDataVertex(m->state, 2), ob::PlannerDataVertex(m->parent->state, 2));
  }
  if (connection_.first != nullptr && connection_.second != nullptr && connection_.second->parent != nullptr)
    data.addEdge(data.vertexIndex(connection_.first->state), data.vertexIndex(connection_.second->parent->state));
}

}  // namespace vsrrt::internal
