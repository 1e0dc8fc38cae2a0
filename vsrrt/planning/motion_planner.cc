#include "vsrrt/planning/motion_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <spdlog/spdlog.h>

#include "vsrrt/common/cpu_time.h"
#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/batch_collision_checker.h"
#include "vsrrt/planning/internal/balanced_rrt_connect.h"
#include "vsrrt/planning/internal/fast_rrt_connect.h"
#include "vsrrt/planning/internal/motion_check.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace vsrrt {

std::string to_string(CollisionBackend backend) {
  switch (backend) {
    case CollisionBackend::kSpheres: return "spheres";
    case CollisionBackend::kFclSpheres: return "fcl_spheres";
    case CollisionBackend::kFclPrimitives: return "fcl_primitives";
  }
  return "unknown";
}

std::string to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kInvalidInput: return "invalid_input";
    case PlanStatus::kStartInCollision: return "start_in_collision";
    case PlanStatus::kGoalInCollision: return "goal_in_collision";
    case PlanStatus::kNoIkSolution: return "no_ik_solution";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kApproximateOnly: return "approximate_only";
    case PlanStatus::kPlannerFailure: return "planner_failure";
  }
  return "unknown";
}

PlannerParams ParsePlannerParams(const YAML::Node& node, const std::string& context) {
  PlannerParams p;
  if (!node || node.IsNull()) return p;
  CheckFields(node,
              {"planner", "time_limit_s", "seed", "range", "goal_bias", "planner_params", "motion_resolution_m",
               "simplify", "simplify_time_s", "ik_solutions", "ik_attempts_per_solution", "collision_backend"},
              context);
  p.planner = ReadFieldOr(node, "planner", context, p.planner);
  p.time_limit_s = ReadFieldOr(node, "time_limit_s", context, p.time_limit_s);
  p.seed = ReadFieldOr(node, "seed", context, p.seed);
  p.range = ReadFieldOr(node, "range", context, p.range);
  p.goal_bias = ReadFieldOr(node, "goal_bias", context, p.goal_bias);
  p.motion_resolution_m = ReadFieldOr(node, "motion_resolution_m", context, p.motion_resolution_m);
  p.simplify = ReadFieldOr(node, "simplify", context, p.simplify);
  p.simplify_time_s = ReadFieldOr(node, "simplify_time_s", context, p.simplify_time_s);
  p.ik_solutions = ReadFieldOr(node, "ik_solutions", context, p.ik_solutions);
  p.ik_attempts_per_solution = ReadFieldOr(node, "ik_attempts_per_solution", context, p.ik_attempts_per_solution);
  if (node["planner_params"]) {
    if (!node["planner_params"].IsMap()) Throw("{}: 'planner_params' must be a map of name: value", context);
    for (const auto& kv : node["planner_params"]) p.planner_params[kv.first.as<std::string>()] = kv.second.as<std::string>();
  }
  if (node["collision_backend"]) {
    const std::string b = ReadField<std::string>(node, "collision_backend", context);
    if (b == "spheres") p.collision_backend = CollisionBackend::kSpheres;
    else if (b == "fcl_spheres") p.collision_backend = CollisionBackend::kFclSpheres;
    else if (b == "fcl_primitives") p.collision_backend = CollisionBackend::kFclPrimitives;
    else Throw("{}: collision_backend '{}' is not one of spheres, fcl_spheres, fcl_primitives", context, b);
  }
  return p;
}

nlohmann::json ToJson(const PlannerParams& p) {
  return {{"planner", p.planner},
          {"time_limit_s", p.time_limit_s},
          {"seed", p.seed},
          {"range", p.range},
          {"goal_bias", p.goal_bias},
          {"planner_params", p.planner_params},
          {"motion_resolution_m", p.motion_resolution_m},
          {"simplify", p.simplify},
          {"simplify_time_s", p.simplify_time_s},
          {"ik_solutions", p.ik_solutions},
          {"ik_attempts_per_solution", p.ik_attempts_per_solution},
          {"collision_backend", to_string(p.collision_backend)}};
}

namespace {

// ---- OMPL's console goes to spdlog (debug), never to stdout ----
class SpdlogOutputHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*file*/, int /*line*/) override {
    spdlog::debug("[ompl {}] {}", static_cast<int>(level), text);
  }
};

void InstallOmplLogging() {
  static std::once_flag once;
  static SpdlogOutputHandler handler;
  std::call_once(once, [] {
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  });
}

using PlannerFactory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::vector<std::pair<std::string, PlannerFactory>>& Factories() {
  static const std::vector<std::pair<std::string, PlannerFactory>> kFactories = {
      {"RRT", [](const auto& si) { return std::make_shared<og::RRT>(si); }},
      {"RRTstar", [](const auto& si) { return std::make_shared<og::RRTstar>(si); }},
      {"RRTConnect", [](const auto& si) { return std::make_shared<og::RRTConnect>(si); }},
      // RRT-Connect growing the smaller tree each iteration (ours): solves goals in pockets (see its header).
      {"BalancedRRTConnect", [](const auto& si) { return std::make_shared<internal::BalancedRrtConnect>(si); }},
      // Balanced RRT-Connect without OMPL on the SIMD batch checker (ours; no factory: PlanFast runs it).
      {"FastRRTConnect", nullptr},
      {"InformedRRTstar", [](const auto& si) { return std::make_shared<og::InformedRRTstar>(si); }},
      {"SORRTstar", [](const auto& si) { return std::make_shared<og::SORRTstar>(si); }},
      {"RRTsharp", [](const auto& si) { return std::make_shared<og::RRTsharp>(si); }},
      // BIT* / ABIT* without graph pruning: OMPL 1.5 can prune the goal vertex of the current solution when
      // there are several goal states (our IK goals) and then crashes in bestPathFromGoalToStart()
      // (ompl/ompl#949, fixed in 1.6 by ompl/ompl#1070).
      {"BITstar", [](const auto& si) { auto p = std::make_shared<og::BITstar>(si); p->setPruning(false); return p; }},
      {"ABITstar", [](const auto& si) { auto p = std::make_shared<og::ABITstar>(si); p->setPruning(false); return p; }},
      {"AITstar", [](const auto& si) { return std::make_shared<og::AITstar>(si); }},
      {"PRM", [](const auto& si) { return std::make_shared<og::PRM>(si); }},
      {"PRMstar", [](const auto& si) { return std::make_shared<og::PRMstar>(si); }},
      {"LazyPRMstar", [](const auto& si) { return std::make_shared<og::LazyPRMstar>(si); }},
      {"LazyRRT", [](const auto& si) { return std::make_shared<og::LazyRRT>(si); }},
      {"TRRT", [](const auto& si) { return std::make_shared<og::TRRT>(si); }},
      {"BiTRRT", [](const auto& si) { return std::make_shared<og::BiTRRT>(si); }},
      {"LBTRRT", [](const auto& si) { return std::make_shared<og::LBTRRT>(si); }},
      {"EST", [](const auto& si) { return std::make_shared<og::EST>(si); }},
      {"BiEST", [](const auto& si) { return std::make_shared<og::BiEST>(si); }},
      {"SBL", [](const auto& si) { return std::make_shared<og::SBL>(si); }},
      {"KPIECE1", [](const auto& si) { return std::make_shared<og::KPIECE1>(si); }},
      {"BKPIECE1", [](const auto& si) { return std::make_shared<og::BKPIECE1>(si); }},
      {"LBKPIECE1", [](const auto& si) { return std::make_shared<og::LBKPIECE1>(si); }},
      {"FMT", [](const auto& si) { return std::make_shared<og::FMT>(si); }},
      {"BFMT", [](const auto& si) { return std::make_shared<og::BFMT>(si); }},
  };
  return kFactories;
}

std::string CanonicalPlannerName(const std::string& name) {
  std::string n = name;
  const std::string suffix = "kConfigDefault";
  if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
    n.resize(n.size() - suffix.size());
  const auto dot = n.rfind("::");  // "geometric::RRTConnect"
  if (dot != std::string::npos) n = n.substr(dot + 2);
  return n;
}

const PlannerFactory& FindFactory(const std::string& name) {
  const std::string n = CanonicalPlannerName(name);
  for (const auto& [known, factory] : Factories())
    if (known == n) return factory;
  std::string names;
  for (const auto& [known, factory] : Factories()) names += (names.empty() ? "" : ", ") + known;
  Throw("unknown planner '{}' (known: {})", name, names);
}

// ---- The validity oracle: the sphere checker, or FCL with the same motion discretization ----
class Backend {
 public:
  Backend(const PlanningScene& scene, const std::vector<int>& joints, const VectorX& q_start, CollisionBackend kind)
      : batch_(scene, joints, q_start), tmp_(joints.size()) {
    // FCL specialized for the same group and fixed joints as ours (a symmetric baseline).
    if (kind == CollisionBackend::kFclSpheres)
      fcl_ = std::make_unique<FclCollisionChecker>(scene, FclGeometry::kSpheres, joints, q_start);
    else if (kind == CollisionBackend::kFclPrimitives)
      fcl_ = std::make_unique<FclCollisionChecker>(scene, FclGeometry::kLinkPrimitives, joints, q_start);
  }
  const GroupCollisionChecker& group() const { return batch_.group(); }
  const BatchCollisionChecker& batch() const { return batch_; }
  bool IsFree(const double* q) {
    if (!fcl_) return batch_.IsFree(q);
    ++fcl_checks_;
    for (std::size_t i = 0; i < group().active().size(); ++i) q_full_[group().active()[i]] = q[i];
    return fcl_->IsFree(q_full_);
  }
  void PrepareFull() { q_full_ = group().FullConfiguration(tmp_.data()); }
  bool IsMotionFree(const double* a, const double* b, double res) {
    if (!fcl_) return batch_.IsMotionFree(a, b, res);
    if (!IsFree(b)) return false;
    return internal::InteriorFreeBisection(a, b, group().dim(), group().MotionSteps(a, b, res), tmp_.data(),
                                           [this](const double* q) { return IsFree(q); });
  }
  bool MotionPrefix(const double* a, const double* b, double res, double* last_valid) {
    if (!fcl_) return group().CheckMotionPrefix(a, b, res, last_valid);
    return internal::PrefixFree(a, b, group().dim(), group().MotionSteps(a, b, res), tmp_.data(), last_valid,
                                [this](const double* q) { return IsFree(q); });
  }
  std::uint64_t num_checks() const { return group().num_checks() + batch_.num_states() + fcl_checks_; }

 private:
  BatchCollisionChecker batch_;
  std::unique_ptr<FclCollisionChecker> fcl_;
  std::vector<double> tmp_;
  VectorX q_full_;
  std::uint64_t fcl_checks_ = 0;
};

const double* Values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
double* Values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

class ValidityChecker : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, Backend* backend) : ob::StateValidityChecker(si), backend_(backend) {}
  bool isValid(const ob::State* state) const override { return backend_->IsFree(Values(state)); }

 private:
  Backend* backend_;
};

class MotionValidator : public ob::MotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, Backend* backend, double resolution)
      : ob::MotionValidator(si), backend_(backend), resolution_(resolution) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = backend_->IsMotionFree(Values(s1), Values(s2), resolution_);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    double fraction = 1;
    const bool ok = backend_->MotionPrefix(Values(s1), Values(s2), resolution_, &fraction);
    if (!ok) {
      last_valid.second = fraction;
      if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, fraction, last_valid.first);
      ++invalid_;
    } else {
      ++valid_;
    }
    return ok;
  }

 private:
  Backend* backend_;
  double resolution_;
};

void ValidateParams(const PlannerParams& p) {
  if (!(p.time_limit_s > 0) || !std::isfinite(p.time_limit_s))
    Throw("planner parameter time_limit_s = {} s must be finite and > 0", p.time_limit_s);
  if (p.seed < -1 || p.seed > 4294967294LL) Throw("planner parameter seed = {} must be in [-1, 4294967294]", p.seed);
  if (!(p.range >= 0) || !std::isfinite(p.range)) Throw("planner parameter range = {} rad must be >= 0", p.range);
  if (!(p.goal_bias >= 0 && p.goal_bias <= 1)) Throw("planner parameter goal_bias = {} must be in [0, 1]", p.goal_bias);
  if (!(p.motion_resolution_m > 0) || !std::isfinite(p.motion_resolution_m))
    Throw("planner parameter motion_resolution_m = {} m must be > 0", p.motion_resolution_m);
  if (!(p.simplify_time_s >= 0) || !std::isfinite(p.simplify_time_s))
    Throw("planner parameter simplify_time_s = {} s must be >= 0", p.simplify_time_s);
  if (p.ik_solutions < 1) Throw("planner parameter ik_solutions = {} must be >= 1", p.ik_solutions);
  if (p.ik_attempts_per_solution < 1)
    Throw("planner parameter ik_attempts_per_solution = {} must be >= 1", p.ik_attempts_per_solution);
}

// Group values of the limits as OMPL bounds (unlimited joints: [-pi, pi]).
ob::RealVectorBounds Bounds(const RobotModel& model, const std::vector<int>& joints) {
  ob::RealVectorBounds bounds(static_cast<unsigned>(joints.size()));
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = model.joints()[model.movable_joints()[joints[i]]];
    bounds.setLow(static_cast<unsigned>(i), std::isfinite(j.lower) ? j.lower : -M_PI);
    bounds.setHigh(static_cast<unsigned>(i), std::isfinite(j.upper) ? j.upper : M_PI);
  }
  return bounds;
}

// First joint outside the limits, as a message; empty when all are inside.
std::string LimitViolation(const RobotModel& model, const std::vector<int>& joints, const VectorX& q_group,
                           const std::string& what) {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = model.joints()[model.movable_joints()[joints[i]]];
    if (q_group[i] < j.lower - 1e-9 || q_group[i] > j.upper + 1e-9)
      return fmt::format("{}: joint '{}' = {} rad is outside [{}, {}]", what, j.name, q_group[i], j.lower, j.upper);
  }
  return "";
}

VectorX GroupValues(const VectorX& q_full, const std::vector<int>& joints) {
  VectorX v(joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) v[i] = q_full[joints[i]];
  return v;
}

}  // namespace

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Factories()) names.push_back(name);
  return names;
}

double PathLength(const std::vector<VectorX>& path) {
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

double LinkPathLength(const RobotCollisionModel& model, const std::vector<VectorX>& path, int link, double resolution) {
  if (path.size() < 2) return 0;
  if (!(resolution > 0)) Throw("LinkPathLength: resolution = {} m must be > 0", resolution);
  if (link < 0 || link >= static_cast<int>(model.robot().links().size())) Throw("LinkPathLength: no link with index {}", link);
  for (const VectorX& q : path)
    if (q.size() != model.num_joints())
      Throw("LinkPathLength: a configuration has {} values, the robot has {} movable joints", q.size(), model.num_joints());
  // Only the bodies from the root to the link's are posed at each sample (thousands of samples per path).
  const int body = model.body_of_link(link);
  std::vector<int> chain;
  for (int b = body; b > 0; b = model.bodies()[b].parent) chain.push_back(b);
  std::reverse(chain.begin(), chain.end());
  std::vector<RigidTransform> X_WB;
  model.BodyPoses(path[0].data(), &X_WB);
  const Vector3 p_BL = model.X_BL(link).p;
  VectorX q = path[0];
  const auto position = [&] {
    model.UpdateBodyPoses(q.data(), chain, &X_WB);
    return Vector3(X_WB[body] * p_BL);
  };
  double length = 0;
  Vector3 previous = position();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(model.MotionBound(path[i - 1], path[i]) / resolution)));
    for (int k = 1; k <= n; ++k) {
      q = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / n);
      const Vector3 p = position();
      length += (p - previous).norm();
      previous = p;
    }
  }
  return length;
}

nlohmann::json ToJson(const PlanResult& r, const RobotModel& model) {
  const auto names = model.movable_joint_names();
  std::vector<std::string> group_names;
  for (int k : r.joints) group_names.push_back(names[k]);
  const auto rows = [&](const std::vector<VectorX>& path) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& q : path) {
      std::vector<double> v;
      for (int k : r.joints) v.push_back(q[k]);
      list.push_back(v);
    }
    return list;
  };
  nlohmann::json j = {{"status", to_string(r.status)},
                      {"message", r.message},
                      {"planner", r.planner},
                      {"group", r.group},
                      {"tip_link", r.tip_link},
                      {"joint_names", group_names},
                      {"ik_time_s", r.ik_time_s},
                      {"planning_time_s", r.planning_time_s},
                      {"simplify_time_s", r.simplify_time_s},
                      {"simplified", r.simplified},
                      {"raw_path_length_rad", r.raw_path_length_rad},
                      {"path_length_rad", r.path_length_rad},
                      {"ee_path_length_m", r.ee_path_length_m},
                      {"collision_checks", r.collision_checks},
                      {"num_goal_states", r.goal_states.size()},
                      {"waypoints", rows(r.path)},
                      {"raw_waypoints", rows(r.raw_path)}};
  if (r.status == PlanStatus::kApproximateOnly) j["goal_distance_rad"] = r.goal_distance_rad;
  if (r.collision.in_collision) {
    nlohmann::json contacts = nlohmann::json::array();
    for (const auto& c : r.collision.contacts)
      contacts.push_back({{"link", c.link}, {"other", c.other}, {"with_obstacle", c.with_obstacle}, {"depth_m", c.depth}});
    j["contacts"] = contacts;
  }
  return j;
}

namespace {
// What every planner gets: the scene, the parameters, the checker, the start and the goal states (group values).
struct PlanProblem {
  const PlanningScene& scene;
  const PlannerParams& params;
  Backend& backend;
  const VectorX& start_group;
  const std::vector<VectorX>& goals;
};
}  // namespace

// An OMPL planner (seeded before any OMPL generator is created), then OMPL's PathSimplifier.
void PlanWithOmpl(const PlanProblem& p, const PlannerFactory& factory, PlanResult* result) {
  const GroupCollisionChecker& checker = p.backend.group();
  const int d = checker.dim();
  const VectorX& start_group = p.start_group;
  const std::vector<VectorX>& goals = p.goals;
  if (p.params.seed >= 0) ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(p.params.seed + 1));
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(d));
  space->setBounds(Bounds(p.scene.robot(), result->joints));
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ValidityChecker>(si, &p.backend));
  si->setMotionValidator(std::make_shared<MotionValidator>(si, &p.backend, p.params.motion_resolution_m));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<ob::RealVectorStateSpace> s(space);
    for (int i = 0; i < d; ++i) s[i] = start_group[i];
    pdef->addStartState(s);
  }
  auto goal = std::make_shared<ob::GoalStates>(si);
  for (const auto& g : goals) {
    ob::ScopedState<ob::RealVectorStateSpace> s(space);
    for (int i = 0; i < d; ++i) s[i] = g[i];
    goal->addState(s);
  }
  pdef->setGoal(goal);
  pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

  ob::PlannerPtr planner = factory(si);
  if (p.params.range > 0 && planner->params().hasParam("range"))
    planner->params().setParam("range", fmt::format("{}", p.params.range));
  if (planner->params().hasParam("goal_bias")) planner->params().setParam("goal_bias", fmt::format("{}", p.params.goal_bias));
  for (const auto& [name, value] : p.params.planner_params) {
    if (!planner->params().hasParam(name)) {
      std::vector<std::string> names;
      planner->params().getParamNames(names);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      Throw("planner '{}' has no parameter '{}' (it has: {})", result->planner, name, list);
    }
    if (!planner->params().setParam(name, value))
      Throw("planner '{}': parameter '{}' does not accept the value '{}'", result->planner, name, value);
  }
  planner->setProblemDefinition(pdef);

  const auto t_plan = std::chrono::steady_clock::now();
  const double cpu_plan = ThreadCpuSeconds();
  planner->setup();
  const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(p.params.time_limit_s));
  result->planning_time_s = SecondsSince(t_plan);
  result->planning_cpu_s = ThreadCpuSeconds() - cpu_plan;

  const auto to_full = [&](const og::PathGeometric& path) {
    std::vector<VectorX> out;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(checker.FullConfiguration(Values(path.getState(i))));
    return out;
  };

  if (status != ob::PlannerStatus::EXACT_SOLUTION && status != ob::PlannerStatus::APPROXIMATE_SOLUTION) {
    if (status == ob::PlannerStatus::TIMEOUT) {
      result->status = PlanStatus::kTimeout;
      result->message = fmt::format("{} found no path within {} s", result->planner, p.params.time_limit_s);
    } else {
      result->status = PlanStatus::kPlannerFailure;
      result->message = fmt::format("{} failed: {}", result->planner, status.asString());
    }
    return;
  }
  auto* solution = pdef->getSolutionPath()->as<og::PathGeometric>();
  const bool approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION || pdef->hasApproximateSolution();
  if (approximate) {
    // OMPL 1.5's RRTConnect can return a branch of its goal tree as the approximate solution (it starts at
    // the goal and ends `range` away from it, "range rad from the goal"): only a path from the start counts.
    bool from_start = solution->getStateCount() > 0;
    for (int i = 0; from_start && i < d; ++i) from_start = Values(solution->getState(0))[i] == start_group[i];
    if (!from_start) {
      result->status = PlanStatus::kTimeout;
      result->message = fmt::format("{} found no path within {} s (its approximate solution does not begin at the "
                                    "start: a branch of the goal tree, dropped)",
                                    result->planner, p.params.time_limit_s);
      return;
    }
  }
  result->raw_path = to_full(*solution);
  result->raw_path_length_rad = PathLength(result->raw_path);
  if (approximate) {
    result->status = PlanStatus::kApproximateOnly;
    result->goal_distance_rad = pdef->getSolutionDifference();
    result->path = result->raw_path;
    result->message = fmt::format("{} found only an approximate path ending {:.3f} rad from the goal within {} s",
                                  result->planner, result->goal_distance_rad, p.params.time_limit_s);
    return;
  }

  // ---- Simplify, then check the simplified path again (states and motions) ----
  result->status = PlanStatus::kSuccess;
  result->path = result->raw_path;
  if (p.params.simplify && solution->getStateCount() > 2) {
    const auto t_simplify = std::chrono::steady_clock::now();
    og::PathGeometric simplified(*solution);
    og::PathSimplifier simplifier(si, goal);
    simplifier.simplify(simplified, p.params.simplify_time_s);
    bool valid = simplified.getStateCount() >= 2;
    for (std::size_t i = 0; valid && i < simplified.getStateCount(); ++i)
      valid = p.backend.IsFree(Values(simplified.getState(i)));
    for (std::size_t i = 1; valid && i < simplified.getStateCount(); ++i)
      valid = p.backend.IsMotionFree(Values(simplified.getState(i - 1)), Values(simplified.getState(i)),
                                     p.params.motion_resolution_m);
    valid = valid && goal->isSatisfied(simplified.getState(simplified.getStateCount() - 1));
    if (!valid) {
      result->message = "the simplified path failed the collision re-check; the raw path is returned";
    } else if (simplified.length() > solution->length()) {
      result->message = "simplification did not shorten the path; the raw path is returned";
    } else {
      result->path = to_full(simplified);
      result->simplified = true;
    }
    result->simplify_time_s = SecondsSince(t_simplify);
  }
}

// FastRRTConnect on the batch checker, then ShortcutPath.
void PlanFast(const PlanProblem& p, PlanResult* result) {
  if (p.params.collision_backend != CollisionBackend::kSpheres)
    Throw("planner '{}' runs on the sphere checker only (collision_backend: spheres), not '{}'", result->planner,
          to_string(p.params.collision_backend));
  internal::FastRrtConnectParams fast;
  fast.range = p.params.range > 0 ? p.params.range : fast.range;
  fast.time_limit_s = p.params.time_limit_s;
  fast.seed = static_cast<std::uint64_t>(std::max<std::int64_t>(p.params.seed, 0));
  fast.resolution_m = p.params.motion_resolution_m;
  for (const auto& [name, value] : p.params.planner_params) {
    if (name != "range" && name != "larger_tree_period")
      Throw("planner '{}' has no parameter '{}' (it has: range, larger_tree_period)", result->planner, name);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != 0 || !(v > 0) || (name == "larger_tree_period" && v != std::floor(v)))
      Throw("planner '{}': parameter '{}' does not accept the value '{}'", result->planner, name, value);
    if (name == "range") fast.range = v;
    else fast.larger_tree_period = static_cast<int>(v);
  }
  const RobotModel& model = p.scene.robot();
  VectorX lower(result->joints.size()), upper(result->joints.size());
  for (std::size_t i = 0; i < result->joints.size(); ++i) {
    const Joint& j = model.joints()[model.movable_joints()[result->joints[i]]];
    lower[i] = j.lower;
    upper[i] = j.upper;
  }
  const BatchCollisionChecker& checker = p.backend.batch();
  const auto t_plan = std::chrono::steady_clock::now();
  const double cpu_plan = ThreadCpuSeconds();
  internal::FastRrtConnectResult found =
      internal::FastRrtConnect(checker, lower, upper, p.start_group, p.goals, fast);
  result->planning_time_s = SecondsSince(t_plan);
  result->planning_cpu_s = ThreadCpuSeconds() - cpu_plan;
  if (!found.solved) {
    result->status = PlanStatus::kTimeout;
    result->message = fmt::format("{} found no path within {} s ({} states)", result->planner, p.params.time_limit_s,
                                  found.num_states);
    return;
  }
  const auto to_full = [&](const std::vector<VectorX>& path) {
    std::vector<VectorX> out;
    for (const VectorX& q : path) out.push_back(checker.group().FullConfiguration(q.data()));
    return out;
  };
  result->status = PlanStatus::kSuccess;
  result->raw_path = to_full(found.path);
  result->raw_path_length_rad = PathLength(result->raw_path);
  result->path = result->raw_path;
  if (p.params.simplify && found.path.size() > 2) {
    const auto t_simplify = std::chrono::steady_clock::now();
    const std::vector<VectorX> shorter =
        internal::ShortcutPath(checker, found.path, fast.resolution_m, p.params.simplify_time_s, fast.seed);
    bool valid = true;  // every change was checked as it was made; the whole path once more
    for (std::size_t i = 1; valid && i < shorter.size(); ++i)
      valid = checker.IsMotionFree(shorter[i - 1].data(), shorter[i].data(), fast.resolution_m);
    if (!valid) {
      result->message = "the simplified path failed the collision re-check; the raw path is returned";
    } else if (PathLength(shorter) > PathLength(found.path)) {
      result->message = "simplification did not shorten the path; the raw path is returned";
    } else {
      result->path = to_full(shorter);
      result->simplified = true;
    }
    result->simplify_time_s = SecondsSince(t_simplify);
  }
}

PlanResult Plan(const PlanningScene& scene, const PlanRequest& request, const PlannerParams& params) {
  InstallOmplLogging();
  ValidateParams(params);
  const RobotModel& model = scene.robot();
  const RobotCollisionModel& cmodel = scene.collision_model();
  const PlannerFactory& factory = FindFactory(params.planner);

  PlanResult result;
  result.planner = CanonicalPlannerName(params.planner);
  const PlanningGroup group = MakePlanningGroup(model, scene.srdf(), request.group);
  result.group = group.name;
  result.joints = group.joints;
  result.tip_link = request.tip_link.empty() ? group.tip_link : request.tip_link;
  const int tip = model.LinkIndex(result.tip_link);

  // ---- Malformed input throws; planning outcomes are statuses ----
  if (request.start.size() != model.num_movable())
    Throw("plan request: start has {} joint values, the robot '{}' has {} movable joints", request.start.size(),
          model.name(), model.num_movable());
  for (int k = 0; k < model.num_movable(); ++k)
    if (!std::isfinite(request.start[k]))
      Throw("plan request: start joint '{}' = {} is not finite", model.movable_joint_names()[k], request.start[k]);
  if (request.goal_pose.has_value() == !request.goal_joints.empty())
    Throw("plan request: give exactly one goal: goal_joints ({} given) or goal_pose ({})", request.goal_joints.size(),
          request.goal_pose ? "given" : "not given");
  VectorX goal_full = request.start;
  if (!request.goal_joints.empty()) {
    for (const auto& [name, value] : request.goal_joints) {
      const auto j = model.FindJoint(name);
      if (!j) Throw("plan request: goal joint '{}' is not a joint of robot '{}'", name, model.name());
      const auto it = std::find(group.joint_names.begin(), group.joint_names.end(), name);
      if (it == group.joint_names.end()) Throw("plan request: goal joint '{}' is not in group '{}'", name, group.name);
      if (!std::isfinite(value)) Throw("plan request: goal joint '{}' = {} is not finite", name, value);
      goal_full[group.joints[it - group.joint_names.begin()]] = value;
    }
  }
  if (request.goal_pose && !IsValidPose(*request.goal_pose))
    Throw("plan request: goal pose is not finite or not a rotation: {}", ToString(*request.goal_pose));

  // ---- Start ----
  const VectorX start_group = GroupValues(request.start, group.joints);
  if (auto msg = LimitViolation(model, group.joints, start_group, "start"); !msg.empty()) {
    result.status = PlanStatus::kInvalidInput;
    result.message = msg;
    return result;
  }
  auto backend = std::make_unique<Backend>(scene, group.joints, request.start, params.collision_backend);
  backend->PrepareFull();
  const GroupCollisionChecker& checker = backend->group();
  {
    const CollisionReport report = checker.Check(start_group);
    if (report.in_collision) {
      result.status = PlanStatus::kStartInCollision;
      result.collision = report;
      result.message = "start configuration is in collision: " + report.Describe();
      return result;
    }
  }

  // ---- Goal states ----
  std::vector<VectorX> goals;  // group values
  if (!request.goal_joints.empty()) {
    const VectorX g = GroupValues(goal_full, group.joints);
    if (auto msg = LimitViolation(model, group.joints, g, "goal"); !msg.empty()) {
      result.status = PlanStatus::kInvalidInput;
      result.message = msg;
      return result;
    }
    const CollisionReport report = checker.Check(g);
    if (report.in_collision) {
      result.status = PlanStatus::kGoalInCollision;
      result.collision = report;
      result.message = "goal configuration is in collision: " + report.Describe();
      return result;
    }
    goals.push_back(g);
  } else {
    const auto t0 = std::chrono::steady_clock::now();
    const KinematicChain chain(model, model.links()[0].name, result.tip_link);
    std::vector<int> chain_in_group;
    for (int k : chain.movable_indices()) {
      const auto it = std::find(group.joints.begin(), group.joints.end(), k);
      if (it == group.joints.end())
        Throw("plan request: tip link '{}' is moved by joint '{}', which is not in group '{}'", result.tip_link,
              model.movable_joint_names()[k], group.name);
      chain_in_group.push_back(static_cast<int>(it - group.joints.begin()));
    }
    IkOptions ik;
    ik.seed = static_cast<std::uint64_t>(std::max<std::int64_t>(params.seed, 0));
    ik.attempts_per_solution = params.ik_attempts_per_solution;
    const IkManyResult many = SolveIkMany(chain, *request.goal_pose, params.ik_solutions, ik);
    result.ik_time_s = SecondsSince(t0);
    if (many.status != IkStatus::kSuccess || many.solutions.empty()) {
      result.status = PlanStatus::kNoIkSolution;
      const double distance = (request.goal_pose->translation() - chain.first_joint_position()).norm();
      result.message = fmt::format("no IK solution for '{}' at {} ({}; {} seeds tried; the target is {:.3f} m from the "
                                   "first joint, the arm reaches at most {:.3f} m)",
                                   result.tip_link, ToString(*request.goal_pose), to_string(many.status), many.attempts,
                                   distance, chain.reach());
      return result;
    }
    CollisionReport first_report;
    for (const IkResult& s : many.solutions) {
      VectorX g = start_group;
      for (std::size_t i = 0; i < chain_in_group.size(); ++i) g[chain_in_group[i]] = s.q[static_cast<int>(i)];
      const CollisionReport report = checker.Check(g);
      if (report.in_collision) {
        if (!first_report.in_collision) first_report = report;
        continue;
      }
      goals.push_back(g);
    }
    if (goals.empty()) {
      result.status = PlanStatus::kGoalInCollision;
      result.collision = first_report;
      result.message = fmt::format("all {} IK solutions for '{}' are in collision; the first: {}", many.solutions.size(),
                                   result.tip_link, first_report.Describe());
      return result;
    }
  }
  for (const auto& g : goals) result.goal_states.push_back(checker.FullConfiguration(g.data()));

  const PlanProblem problem{scene, params, *backend, start_group, goals};
  if (factory) PlanWithOmpl(problem, factory, &result);
  else PlanFast(problem, &result);
  if (!result.path.empty()) {
    result.path_length_rad = PathLength(result.path);
    result.ee_path_length_m = LinkPathLength(cmodel, result.path, tip);
  }
  result.collision_checks = backend->num_checks();
  return result;
}

}  // namespace vsrrt
