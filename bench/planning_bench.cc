// Planning benchmarks.
//
//   planning_bench [--benchmark_filter=...]   Google Benchmark: one collision check per configuration,
//                                             ours (sphere checker) vs FCL, on a tabletop scene.
//   planning_bench --reach [--seeds=100] [--time=1.0] [--planners=RRT,RRTstar,RRTConnect]
//                  [--backends=spheres,fcl_primitives] [--out=DIR]
//                                             Tabletop reach problems (seeds 0..N-1): table top z = -0.19,
//                                             0.8 x 1.4 x 0.04 at x = 0.8, 3-6 random boxes / cylinders,
//                                             goal = the left wrist camera looking down at an object. Every
//                                             planner with our checker and with FCL (the baseline); prints
//                                             a summary and writes DIR/tabletop_reach.log (OMPL's benchmark
//                                             log format, for ompl_benchmark_statistics.py / Planner Arena)
//                                             and DIR/tabletop_reach.json.
//   planning_bench --mbm-dir=DIR [--urdf=F --srdf=F --package-path=D,...] [--planners=A,B] [--time=1]
//                  [--range=0.5] [--resolution=0.03] [--mesh-excess=0.01] [--seed=0] [--seeds=1] [--limit=N]
//                  [--collision=moveit|spheres|spheres+exact] [--simplify-time=0.1 (0: off)]
//                  [--planner-params=name=value,...] --out=FILE.json
//                                             Every scene*.yaml / request*.yaml pair under DIR (any robot;
//                                             default models/baxter): validity of start and goal in the exact
//                                             model (FCL on the URDF shapes), then each planner; one record per
//                                             problem, planner and seed (--seeds=N: seeds seed..seed+N-1, for
//                                             steadier figures and profiles dominated by the planning), a summary
//                                             per planner and per scene type over all of them
//                                             (valid, solved, refused, median, p95, simplification).
//                                             spheres+exact is `vsrrt plan`'s policy: the spheres alone, and
//                                             MoveIt's exact geometry when they refuse the start or the goal
//                                             (its planning time added to the refused attempt's).
//   planning_bench --mbm=DIR [--runs=10] [--time=10] [--range=0.25] [--resolution=0.03]
//                  [--planners=BalancedRRTConnect,RRTConnect]
//                                             The MotionBenchMaker Baxter problems in DIR (seeds 0..runs-1)
//                                             with our balanced RRT-Connect and OMPL's RRTConnect.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>

#include <ompl/config.h>

#include "vsrrt/common/cpu_time.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/statistics.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/group_collision_checker.h"
#include "vsrrt/planning/moveit_io.h"
#include "vsrrt/planning/moveit_problem.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

// models/baxter/baxter.urdf with its SRDF, loaded once.
const RobotDescription& BaxterDescription() {
  static const RobotDescription d = LoadRobotDescription(
      {ResolveDataPath("models/baxter/baxter.urdf"), ResolveDataPath("models/baxter/baxter.srdf"), {}, {}});
  return d;
}

std::shared_ptr<const RobotModel> Baxter() { return BaxterDescription().model; }

std::shared_ptr<const RobotCollisionModel> BaxterCollision() {
  static const auto model = std::make_shared<const RobotCollisionModel>(BaxterDescription());
  return model;
}

VectorX Neutral() {
  return Baxter()->PositionsFromMap({{"left_s1", -0.55}, {"left_e1", 0.75}, {"left_w1", 1.26},
                                     {"right_s1", -0.55}, {"right_e1", 0.75}, {"right_w1", 1.26}});
}

Pose LookingDown(double x, double y, double z, double yaw) {
  Pose X = Pose::Identity();
  Eigen::Matrix3d R;
  R << 0, 1, 0,  //
      1, 0, 0,   //
      0, 0, -1;
  X.linear() = AxisAngle(Vector3::UnitZ(), yaw) * R;
  X.translation() = Vector3(x, y, z);
  return X;
}

// ---- Tabletop reach problems ----
struct ReachProblem {
  std::uint64_t seed = 0;
  std::vector<CollisionObject> obstacles;
  std::string target;
  Pose goal = Pose::Identity();
};

ReachProblem MakeReachProblem(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  PlanningScene scene(BaxterCollision());
  const KinematicChain chain(*Baxter(), "base", "left_hand_camera");
  const double top = -0.19;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    ReachProblem p;
    p.seed = seed;
    p.obstacles.push_back(MakeBox("table", Vector3(0.8, 1.4, 0.04), MakePose(Vector3(0.8, 0, top - 0.02))));
    const int n = 3 + static_cast<int>(u(rng) * 4);  // 3..6
    std::vector<std::pair<Vector3, double>> footprints;  // centre, radius
    for (int i = 0; i < n; ++i) {
      for (int tries = 0; tries < 100; ++tries) {
        const bool box = u(rng) < 0.6;
        const double a = uniform(0.05, 0.18), b = uniform(0.05, 0.18), h = uniform(0.04, 0.25);
        const Vector3 c(uniform(0.5, 1.1), uniform(-0.55, 0.6), top + h / 2);
        const double r = box ? 0.5 * std::hypot(a, b) : a / 2;
        bool clear = true;
        for (const auto& [fc, fr] : footprints)
          clear &= std::hypot(c.x() - fc.x(), c.y() - fc.y()) > r + fr + 0.04;
        if (!clear) continue;
        footprints.emplace_back(c, r);
        const std::string name = fmt::format("object_{}", i);
        if (box) p.obstacles.push_back(MakeBox(name, Vector3(a, b, h), MakePose(c, Vector3(0, 0, uniform(-1.5, 1.5)))));
        else p.obstacles.push_back(MakeCylinder(name, a / 2, h, MakePose(c)));
        break;
      }
    }
    scene.SetObstacles(p.obstacles);
    // The target: a low-enough object whose top-down view has a collision-free IK solution.
    std::vector<int> order(p.obstacles.size() - 1);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i) + 1;
    std::shuffle(order.begin(), order.end(), rng);
    for (int k : order) {
      const CollisionObject& o = p.obstacles[k];
      const double height = o.type == ShapeType::kBox ? o.size.z() : o.size[1];
      if (height > 0.15) continue;
      const Vector3 c = o.X_WO.translation();
      const Pose goal = LookingDown(c.x(), c.y(), top + height + uniform(0.25, 0.35), uniform(-0.8, 0.8));
      IkOptions ik;
      ik.seed = seed;
      for (const IkResult& s : SolveIkMany(chain, goal, 8, ik).solutions) {
        VectorX q = Neutral();
        for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = s.q[i];
        if (scene.IsCollisionFree(q)) {
          p.target = o.name;
          p.goal = goal;
          return p;
        }
      }
    }
  }
  Throw("reach problem {}: no reachable target after 1000 draws", seed);
}

// ---- Micro benchmarks: one state check ----
std::vector<VectorX> RandomConfigurations(int n) {
  std::mt19937_64 rng(1);
  std::vector<VectorX> out;
  const RobotModel& m = *Baxter();
  for (int i = 0; i < n; ++i) {
    VectorX q(m.num_movable());
    for (int k = 0; k < m.num_movable(); ++k) {
      const Joint& j = m.joints()[m.movable_joints()[k]];
      q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

// Left arm random, right arm at neutral: the configurations a left-arm planner asks about.
std::vector<VectorX> LeftArmConfigurations(int n) {
  auto out = RandomConfigurations(n);
  const auto left = MakePlanningGroup(*Baxter(), BaxterDescription().srdf, "left_arm").joints;
  const VectorX neutral = Neutral();
  for (auto& q : out)
    for (int k = 0; k < q.size(); ++k)
      if (std::find(left.begin(), left.end(), k) == left.end()) q[k] = neutral[k];
  return out;
}

PlanningScene& BenchScene() {
  static PlanningScene scene = [] {
    PlanningScene s(BaxterCollision());
    s.SetObstacles(MakeReachProblem(0).obstacles);
    return s;
  }();
  return scene;
}

void BM_StateCheckOursWholeRobot(benchmark::State& state) {
  const auto qs = RandomConfigurations(4096);
  std::vector<int> all(Baxter()->num_movable());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
  GroupCollisionChecker checker(BenchScene(), all, Neutral());
  std::size_t i = 0, free = 0;
  for (auto _ : state) free += checker.IsFree(qs[i++ % qs.size()]);
  state.counters["free_fraction"] = static_cast<double>(free) / state.iterations();
}
BENCHMARK(BM_StateCheckOursWholeRobot);

void BM_StateCheckOursLeftArm(benchmark::State& state) {
  const auto qs = LeftArmConfigurations(4096);
  const auto left = MakePlanningGroup(*Baxter(), BaxterDescription().srdf, "left_arm").joints;
  GroupCollisionChecker checker(BenchScene(), left, Neutral());
  std::vector<VectorX> active;
  for (const auto& q : qs) {
    VectorX a(left.size());
    for (std::size_t j = 0; j < left.size(); ++j) a[j] = q[left[j]];
    active.push_back(a);
  }
  std::size_t i = 0, free = 0;
  for (auto _ : state) free += checker.IsFree(active[i++ % active.size()]);
  state.counters["free_fraction"] = static_cast<double>(free) / state.iterations();
}
BENCHMARK(BM_StateCheckOursLeftArm);

// FCL specialized like ours: the left arm alone moves (right arm at neutral, posed once).
std::unique_ptr<FclCollisionChecker> FclChecker(FclGeometry geometry, bool left_arm) {
  if (!left_arm) return std::make_unique<FclCollisionChecker>(BenchScene(), geometry);
  const auto left = MakePlanningGroup(*Baxter(), BaxterDescription().srdf, "left_arm").joints;
  return std::make_unique<FclCollisionChecker>(BenchScene(), geometry, left, Neutral());
}

void FclStateCheck(benchmark::State& state, FclGeometry geometry, bool left_arm) {
  const auto qs = left_arm ? LeftArmConfigurations(4096) : RandomConfigurations(4096);
  const auto checker = FclChecker(geometry, left_arm);
  std::size_t i = 0, free = 0;
  for (auto _ : state) free += checker->IsFree(qs[i++ % qs.size()]);
  state.counters["free_fraction"] = static_cast<double>(free) / state.iterations();
}
void BM_StateCheckFclPrimitivesWholeRobot(benchmark::State& s) { FclStateCheck(s, FclGeometry::kLinkPrimitives, false); }
void BM_StateCheckFclPrimitivesLeftArm(benchmark::State& s) { FclStateCheck(s, FclGeometry::kLinkPrimitives, true); }
void BM_StateCheckFclSpheresWholeRobot(benchmark::State& s) { FclStateCheck(s, FclGeometry::kSpheres, false); }
void BM_StateCheckFclSpheresLeftArm(benchmark::State& s) { FclStateCheck(s, FclGeometry::kSpheres, true); }
BENCHMARK(BM_StateCheckFclPrimitivesWholeRobot);
BENCHMARK(BM_StateCheckFclPrimitivesLeftArm);
BENCHMARK(BM_StateCheckFclSpheresWholeRobot);
BENCHMARK(BM_StateCheckFclSpheresLeftArm);

// ---- The reach driver ----
struct Run {
  PlanResult result;
  std::int64_t seed = 0;  ///< The planner's seed of this run.
};

// The project's one median and percentile (vsrrt/common/statistics.h); NaN for no value.
double Median(const std::vector<double>& v) { return FiniteMedian(v); }
double Percentile(const std::vector<double>& v, double p) { return v.empty() ? NAN : Quantile(v, p / 100); }

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// OMPL's PlannerStatus names, in its enum order (for the log's enum line).
const char* kOmplStatus[] = {"Unknown status", "Invalid start",        "Invalid goal",   "Unrecognized goal type",
                             "Timeout",        "Approximate solution", "Exact solution", "Crash",
                             "Abort"};
int OmplStatusIndex(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess: return 6;
    case PlanStatus::kApproximateOnly: return 5;
    case PlanStatus::kTimeout: return 4;
    case PlanStatus::kStartInCollision: return 1;
    case PlanStatus::kGoalInCollision:
    case PlanStatus::kNoIkSolution: return 2;
    default: return 0;
  }
}

void WriteOmplLog(const std::string& path, const std::string& experiment, double time_limit, int runs,
                  double total_s, const std::vector<std::pair<std::string, std::vector<Run>>>& planners,
                  const std::string& setup) {
  std::ostringstream out;
  char host[256] = "unknown";
  gethostname(host, sizeof(host) - 1);
  out << "OMPL version " << OMPL_MAJOR_VERSION << "." << OMPL_MINOR_VERSION << "." << OMPL_PATCH_VERSION << "\n";
  out << "Experiment " << experiment << "\n";
  out << "Running on " << host << "\n";
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char date[64];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  out << "Starting at " << date << "\n";
  out << "<<<|\n" << setup << "|>>>\n";
  // OMPL's header has one seed and a memory limit: each run's own seed is a run property ("seed"); no
  // memory limit was set, so the line gives what this process used at most (peak resident set).
  const std::int64_t first_seed = planners.empty() || planners.front().second.empty() ? 0 : planners.front().second.front().seed;
  out << first_seed << " is the random seed\n";
  out << time_limit << " seconds per run\n";
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  out << (usage.ru_maxrss + 1023) / 1024 << " MB per run\n";
  out << runs << " runs per planner\n";
  out << total_s << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus";
  for (const char* s : kOmplStatus) out << "|" << s;
  out << "\n" << planners.size() << " planners\n";
  const std::vector<std::string> props = {"approximate solution BOOLEAN", "collision checks INTEGER",
                                          "correct solution BOOLEAN",     "ee path length REAL",
                                          "ik time REAL",                 "simplification time REAL",
                                          "simplified correct solution BOOLEAN", "simplified solution length REAL",
                                          "simplified solution segments INTEGER", "solution difference REAL",
                                          "solution length REAL",         "solution segments INTEGER",
                                          "solved BOOLEAN",               "status ENUM",
                                          "time REAL",                    "seed INTEGER"};
  for (const auto& [name, rs] : planners) {
    out << name << "\n0 common properties\n" << props.size() << " properties for each run\n";
    for (const auto& p : props) out << p << "\n";
    out << rs.size() << " runs\n";
    for (const Run& run : rs) {
      const PlanResult& r = run.result;
      const bool solved = r.status == PlanStatus::kSuccess || r.status == PlanStatus::kApproximateOnly;
      const bool exact = r.status == PlanStatus::kSuccess;
      const auto opt = [&](bool have, double v) { return have ? fmt::format("{}", v) : std::string(); };
      out << (r.status == PlanStatus::kApproximateOnly) << "; " << r.collision_checks << "; " << opt(solved, exact)
          << "; " << opt(solved, r.ee_path_length_m) << "; " << r.ik_time_s << "; " << opt(exact, r.simplify_time_s)
          << "; " << opt(exact, exact) << "; " << opt(exact, r.path_length_rad) << "; "
          << opt(exact, r.path.empty() ? 0.0 : r.path.size() - 1.0) << "; " << opt(solved, r.goal_distance_rad) << "; "
          << opt(solved, r.raw_path_length_rad) << "; " << opt(solved, r.raw_path.empty() ? 0.0 : r.raw_path.size() - 1.0)
          << "; " << solved << "; " << OmplStatusIndex(r.status) << "; " << r.planning_time_s << "; " << run.seed
          << "; \n";
    }
    out << ".\n";
  }
  WriteFileAtomic(path, out.str());
}

std::string Arg(int argc, char** argv, const std::string& key, const std::string& fallback) {
  const std::string prefix = "--" + key + "=";
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind(prefix, 0) == 0) return std::string(argv[i]).substr(prefix.size());
  return fallback;
}

// FastRRTConnect runs on the sphere checker only (its FCL baseline is OMPL's RRTConnect's).
bool RunsOn(const std::string& planner, const std::string& backend) {
  return planner != "FastRRTConnect" || backend == "spheres";
}

int RunReach(int argc, char** argv) {
  const int seeds = std::stoi(Arg(argc, argv, "seeds", "100"));
  const double time_limit = std::stod(Arg(argc, argv, "time", "1.0"));
  const auto planners = Split(Arg(argc, argv, "planners", "RRT,RRTstar,RRTConnect"));
  const auto backends = Split(Arg(argc, argv, "backends", "spheres,fcl_primitives"));
  const std::string out_dir = Arg(argc, argv, "out", ".");
  MakeDirectories(out_dir);
  const auto t_start = std::chrono::steady_clock::now();

  std::vector<ReachProblem> problems;
  for (int s = 0; s < seeds; ++s) problems.push_back(MakeReachProblem(static_cast<std::uint64_t>(s)));
  std::map<std::string, std::vector<Run>> runs;  // key: planner/backend
  for (const ReachProblem& problem : problems) {
    PlanningScene scene(BaxterCollision());
    scene.SetObstacles(problem.obstacles);
    PlanRequest request;
    request.group = "left_arm";
    request.start = Neutral();
    request.goal_pose = problem.goal;
    for (const auto& backend : backends) {
      for (const auto& planner : planners) {
        if (!RunsOn(planner, backend)) continue;
        PlannerParams params = ParsePlannerParams(YAML::Load(fmt::format("{{collision_backend: {}}}", backend)), "bench");
        params.planner = planner;
        params.time_limit_s = time_limit;
        params.seed = static_cast<std::int64_t>(problem.seed);
        runs[planner + "/" + backend].push_back({Plan(scene, request, params), params.seed});
      }
    }
    std::fprintf(stderr, "\rproblem %llu / %d", static_cast<unsigned long long>(problem.seed + 1), seeds);
  }
  std::fprintf(stderr, "\n");
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  // Summary.
  nlohmann::json summary = nlohmann::json::object();
  fmt::print("tabletop reach: {} problems (seeds 0..{}), left arm, start = neutral, {} s budget\n", seeds, seeds - 1,
             time_limit);
  fmt::print("{:<24} {:>9} {:>9} {:>9} {:>8} {:>10} {:>10} {:>10} {:>10}\n", "planner/backend", "median ms", "mean ms",
             "p90 ms", "solved%", "raw rad", "simpl rad", "ee m", "checks");
  std::vector<std::pair<std::string, std::vector<Run>>> log;
  for (const auto& backend : backends)
    for (const auto& planner : planners) {
      if (!RunsOn(planner, backend)) continue;
      const std::string key = planner + "/" + backend;
      const auto& rs = runs[key];
      std::vector<double> t, raw, simp, ee, checks;
      int solved = 0;
      for (const Run& r : rs) {
        t.push_back(r.result.planning_time_s * 1e3);
        checks.push_back(static_cast<double>(r.result.collision_checks));
        if (!r.result.ok()) continue;
        ++solved;
        raw.push_back(r.result.raw_path_length_rad);
        simp.push_back(r.result.path_length_rad);
        ee.push_back(r.result.ee_path_length_m);
      }
      const double p90 = Percentile(t, 90);
      double mean = 0;
      for (double x : t) mean += x / t.size();
      fmt::print("{:<24} {:>9.3f} {:>9.3f} {:>9.3f} {:>8.1f} {:>10.3f} {:>10.3f} {:>10.3f} {:>10.0f}\n", key, Median(t),
                 mean, p90, 100.0 * solved / rs.size(), Median(raw), Median(simp), Median(ee), Median(checks));
      summary[key] = {{"median_time_ms", Median(t)},          {"mean_time_ms", mean},
                      {"p90_time_ms", p90},                   {"solved_fraction", static_cast<double>(solved) / rs.size()},
                      {"median_raw_length_rad", Median(raw)}, {"median_simplified_length_rad", Median(simp)},
                      {"median_ee_length_m", Median(ee)},     {"median_collision_checks", Median(checks)}};
      log.emplace_back("geometric_" + planner + (backend == "spheres" ? "" : "_" + backend), rs);
    }
  // Ratios the targets name.
  const auto median_of = [&](const std::string& key) {
    return summary.contains(key) ? summary[key]["median_time_ms"].get<double>() : NAN;
  };
  for (const auto& planner : planners)
    if (summary.contains(planner + "/spheres") && summary.contains(planner + "/fcl_primitives"))
      fmt::print("speed-up vs FCL baseline, {}: {:.1f}x (median time)\n", planner,
                 median_of(planner + "/fcl_primitives") / median_of(planner + "/spheres"));
  if (runs.count("RRT/spheres") && runs.count("RRTstar/spheres")) {
    const auto& a = runs["RRT/spheres"];
    const auto& b = runs["RRTstar/spheres"];
    std::vector<double> shorter;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
      if (a[i].result.ok() && b[i].result.ok())
        shorter.push_back(1 - b[i].result.raw_path_length_rad / a[i].result.raw_path_length_rad);
    double mean = 0;
    for (double x : shorter) mean += x / shorter.size();
    fmt::print("RRT* path vs RRT unsimplified path (paired, {} problems): median {:.1f}% shorter, mean {:.1f}%\n",
               shorter.size(), 100 * Median(shorter), 100 * mean);
    fmt::print("RRT*/RRT median time ratio: {:.1f}x\n", median_of("RRTstar/spheres") / median_of("RRT/spheres"));
    summary["rrtstar_vs_rrt_raw_shorter_median"] = Median(shorter);
    summary["rrtstar_vs_rrt_raw_shorter_mean"] = mean;
    summary["rrtstar_over_rrt_time_ratio"] = median_of("RRTstar/spheres") / median_of("RRT/spheres");
  }
  summary["seeds"] = seeds;
  summary["time_limit_s"] = time_limit;
  summary["total_s"] = total_s;
  const std::string setup = fmt::format(
      "vsrrt tabletop reach: Baxter left arm (7 joints) from the neutral pose to a top-down view of an object;\n"
      "table 0.8 x 1.4 x 0.04 m at x = 0.8 (top z = -0.19) with 3-6 random boxes and cylinders; seeds 0..{};\n"
      "one run per seed; planners without suffix use the sphere checker, _fcl_primitives the FCL baseline.\n",
      seeds - 1);
  WriteOmplLog(out_dir + "/tabletop_reach.log", "vsrrt_tabletop_reach", time_limit, seeds, total_s, log, setup);
  WriteJson(out_dir + "/tabletop_reach.json", summary);
  fmt::print("wrote {}/tabletop_reach.log and tabletop_reach.json ({:.0f} s)\n", out_dir, total_s);
  return 0;
}

int RunMbm(int argc, char** argv) {
  const std::string dir = Arg(argc, argv, "mbm", "");
  const int n = std::stoi(Arg(argc, argv, "runs", "10"));
  const double time_limit = std::stod(Arg(argc, argv, "time", "10"));
  const double range = std::stod(Arg(argc, argv, "range", "0.25"));
  const double resolution = std::stod(Arg(argc, argv, "resolution", "0.03"));
  const auto planners = Split(Arg(argc, argv, "planners", "BalancedRRTConnect,RRTConnect"));
  for (const std::string& planner : planners) {
    for (const std::string level : {"easy", "medium", "hard"}) {
      const MoveItScene ms = LoadMoveItScene(dir + "/" + level + "_scene0007.yaml");
      const MoveItRequest mr = LoadMoveItRequest(dir + "/" + level + "_request0007.yaml");
      CollisionModelParams cp;  // as MoveIt: the scene's ACM, no robot padding
      cp.link_padding = 0;
      cp.allowed_links = AllowedLinksIn(ms, *Baxter());
      cp.allowed_links.emplace_back("left_upper_elbow_visual", "torso");
      cp.allowed_links.emplace_back("right_upper_elbow_visual", "torso");
      PlanningScene scene(BaxterDescription(), cp);
      scene.SetObstacles(ms.obstacles);
      const PlanRequest request = ToPlanRequest(mr, *Baxter(), ms.robot_state);
      std::vector<double> times;
      int solved = 0;
      for (int s = 0; s < n; ++s) {
        PlannerParams params;
        params.planner = planner;
        params.time_limit_s = time_limit;
        params.range = range;
        params.motion_resolution_m = resolution;
        params.seed = s;
        const PlanResult r = Plan(scene, request, params);
        times.push_back(r.planning_time_s * 1e3);
        solved += r.ok();
      }
      fmt::print("mbm {:<6}: {} (range {} rad, resolution {} m) median {:.1f} ms, solved {}/{} within {} s\n", level,
                 planner, range, resolution, Median(times), solved, n, time_limit);
      std::fflush(stdout);
    }
  }
  return 0;
}



// Every MoveIt problem under a folder, for any robot: validity in the exact model (FCL), then each planner.
int RunMbmDir(int argc, char** argv) {
  const std::string dir = Arg(argc, argv, "mbm-dir", "");
  const std::string urdf = Arg(argc, argv, "urdf", "");
  const auto planners = Split(Arg(argc, argv, "planners", "BalancedRRTConnect"));
  const double time_limit = std::stod(Arg(argc, argv, "time", "1"));
  const std::string range = Arg(argc, argv, "range", "0.5");
  const double resolution = std::stod(Arg(argc, argv, "resolution", "0.03"));
  const std::int64_t seed = std::stoll(Arg(argc, argv, "seed", "0"));
  const int seeds = std::stoi(Arg(argc, argv, "seeds", "1"));
  if (seeds < 1) Throw("--seeds={}: expected at least 1", seeds);
  const std::size_t limit = std::stoul(Arg(argc, argv, "limit", "0"));
  const double simplify_time = std::stod(Arg(argc, argv, "simplify-time", "0.1"));
  const std::string out = Arg(argc, argv, "out", "mbm.json");
  std::map<std::string, std::string> planner_params;  // --planner-params=name=value,... (e.g. larger_tree_period=500)
  for (const std::string& item : Split(Arg(argc, argv, "planner-params", ""))) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) Throw("--planner-params: '{}' is not name=value", item);
    planner_params[item.substr(0, eq)] = item.substr(eq + 1);
  }
  RobotDescription description = BaxterDescription();
  if (!urdf.empty()) {
    RobotDescriptionSource source;
    source.urdf = urdf;
    source.srdf = Arg(argc, argv, "srdf", "");
    source.package_path.paths = Split(Arg(argc, argv, "package-path", ""));
    description = LoadRobotDescription(source);
  }
  const std::string geometry = Arg(argc, argv, "collision", "moveit");
  if (geometry != "moveit" && geometry != "spheres" && geometry != "spheres+exact")
    Throw("--collision={}: expected moveit, spheres or spheres+exact", geometry);
  const bool exact_fallback = geometry == "spheres+exact";
  CollisionModelParams collision = geometry == "moveit" ? MoveItCollisionParams() : MoveItSphereParams();
  collision.mesh_max_excess = std::stod(Arg(argc, argv, "mesh-excess", fmt::format("{}", collision.mesh_max_excess)));
  auto problems = FindMoveItProblems(dir);
  if (limit > 0 && problems.size() > limit) problems.resize(limit);
  if (problems.empty()) Throw("no scene*.yaml / request*.yaml pairs under '{}'", dir);
  fmt::print("planning_bench: {} problems under {}, robot '{}' ({}), planners {}, {} s each\n", problems.size(), dir,
             description.model->name(), description.urdf_path, Arg(argc, argv, "planners", "BalancedRRTConnect"), time_limit);
  std::fflush(stdout);

  nlohmann::json records = nlohmann::json::array();
  struct Stats {
    int problems = 0, valid = 0, solved = 0, refused = 0;
    std::vector<double> times, simplify, lengths;
  };
  std::map<std::string, Stats> per_planner, per_type;  // per_type keyed "planner | type"
  const auto t_all = std::chrono::steady_clock::now();
  for (const auto& [scene_path, request_path] : problems) {
    const MoveItProblem problem = LoadMoveItProblem(description, scene_path, request_path, collision);
    const std::string conflict = ExactModelConflict(problem);
    const bool valid = conflict.empty();
    const std::string type = std::filesystem::path(scene_path).parent_path().filename().string();
    const std::string name = std::filesystem::relative(scene_path, dir).string();
    std::optional<MoveItProblem> exact_problem;  // loaded when the spheres first refuse the problem
    for (int k = 0; k < seeds * static_cast<int>(planners.size()); ++k) {
      const std::string& planner = planners[k / seeds];
      PlannerParams params;
      params.planner = planner;
      params.time_limit_s = time_limit;
      if (!range.empty()) params.range = std::stod(range);
      params.motion_resolution_m = resolution;
      params.seed = seed + k % seeds;
      params.simplify_time_s = simplify_time;
      params.simplify = simplify_time > 0;
      params.planner_params = planner_params;
      const double cpu0 = ThreadCpuSeconds();
      bool fell_back = false;
      double load_cpu_s = 0;  // loading the exact model's files: not part of the call's figure
      PlanResult r;
      if (exact_fallback) {
        // vsrrt plan's policy (PlanSpheresThenExact): the exact model loaded only when the spheres refuse.
        const auto exact = [&]() -> const PlanningScene& {
          if (!exact_problem) {
            const double load0 = ThreadCpuSeconds();
            CollisionModelParams p = MoveItCollisionParams();
            p.mesh_max_excess = collision.mesh_max_excess;
            exact_problem = LoadMoveItProblem(description, scene_path, request_path, p);
            load_cpu_s = ThreadCpuSeconds() - load0;
          }
          return exact_problem->scene;
        };
        r = PlanSpheresThenExact(problem.scene, exact, problem.request, params, &fell_back);
      } else {
        r = Plan(problem.scene, problem.request, params);
      }
      const double cpu_s = ThreadCpuSeconds() - cpu0 - load_cpu_s;
      const auto is_refused = [](const PlanResult& x) {
        return x.status == PlanStatus::kStartInCollision || x.status == PlanStatus::kGoalInCollision;
      };
      const bool refused = valid && is_refused(r);
      for (Stats* st : {&per_planner[planner], &per_type[planner + " | " + type]}) {
        ++st->problems;
        st->valid += valid;
        st->refused += refused;
        if (valid && r.ok()) {
          ++st->solved;
          st->times.push_back(r.planning_time_s);
          st->simplify.push_back(r.simplify_time_s);
          st->lengths.push_back(r.path_length_rad);
        }
      }
      records.push_back({{"problem", name},
                         {"type", type},
                         {"planner", planner},
                         {"seed", params.seed},
                         {"valid", valid},
                         {"exact_model_conflict", conflict},
                         {"status", to_string(r.status)},
                         {"message", r.ok() && !fell_back ? "" : r.message.substr(0, 400)},
                         {"planning_time_s", r.planning_time_s},
                         {"simplify_time_s", r.simplify_time_s},
                         {"plan_call_cpu_s", cpu_s},
                         {"planning_cpu_s", r.planning_cpu_s},
                         {"exact_fallback", fell_back},
                         {"path_length_rad", r.ok() ? nlohmann::json(r.path_length_rad) : nlohmann::json(nullptr)},
                         {"collision_checks", r.collision_checks}});
    }
  }
  const auto summarize = [](const Stats& st) {
    return nlohmann::json{{"problems", st.problems},
                          {"valid", st.valid},
                          {"solved", st.solved},
                          {"refused_valid", st.refused},
                          {"solved_fraction_of_valid", st.valid ? double(st.solved) / st.valid : 0.0},
                          {"median_s", Percentile(st.times, 50)},
                          {"p95_s", Percentile(st.times, 95)},
                          {"median_simplify_s", Percentile(st.simplify, 50)},
                          {"median_path_length_rad", Percentile(st.lengths, 50)}};
  };
  nlohmann::json summary, by_type;
  fmt::print("{:<44} {:>5} {:>5} {:>6} {:>7} {:>10} {:>10} {:>10}\n", "planner | scene type", "all", "valid", "solved",
             "refused", "median ms", "p95 ms", "simpl. ms");
  for (const auto& [key, st] : per_type) {
    by_type[key] = summarize(st);
    fmt::print("{:<44} {:>5} {:>5} {:>6} {:>7} {:>10.3f} {:>10.3f} {:>10.3f}\n", key, st.problems, st.valid, st.solved,
               st.refused, 1e3 * Percentile(st.times, 50), 1e3 * Percentile(st.times, 95), 1e3 * Percentile(st.simplify, 50));
  }
  for (const auto& [planner, st] : per_planner) {
    summary[planner] = summarize(st);
    fmt::print("{:<44} {:>5} {:>5} {:>6} {:>7} {:>10.3f} {:>10.3f} {:>10.3f}\n", planner + " | all", st.problems, st.valid,
               st.solved, st.refused, 1e3 * Percentile(st.times, 50), 1e3 * Percentile(st.times, 95),
               1e3 * Percentile(st.simplify, 50));
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  WriteJson(out, {{"dir", dir},
                  {"robot", description.model->name()},
                  {"urdf", description.urdf_path},
                  {"srdf", description.srdf_path},
                  {"time_limit_s", time_limit},
                  {"range_rad", range.empty() ? nlohmann::json(nullptr) : nlohmann::json(std::stod(range))},
                  {"motion_resolution_m", resolution},
                  {"seed", seed},
                  {"seeds", seeds},
                  {"total_s", total_s},
                  {"summary", summary},
                  {"by_type", by_type},
                  {"problems", records}});
  fmt::print("wrote {} ({:.0f} s)\n", out, total_s);
  return 0;
}

}  // namespace
}  // namespace vsrrt

int main(int argc, char** argv) {
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--reach") return vsrrt::RunReach(argc, argv);
      if (a.rfind("--mbm=", 0) == 0) return vsrrt::RunMbm(argc, argv);
      if (a.rfind("--mbm-dir=", 0) == 0) return vsrrt::RunMbmDir(argc, argv);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "planning_bench: %s\n", e.what());
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
