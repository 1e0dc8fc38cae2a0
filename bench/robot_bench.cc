// Speed of the robot stage: FK, Jacobian, IK of Baxter's left arm (base -> left_hand_camera), and the
// spread of the kinematic error model. Run pinned to one core: taskset -c 0 build/bench/robot_bench

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "vsrrt/common/file_io.h"
#include "vsrrt/common/statistics.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/kinematic_error.h"

namespace vsrrt {
namespace {

const RobotModel& Baxter() {
  static const RobotModel model = RobotModel::FromUrdfFile(ResolveDataPath("models/baxter/baxter.urdf"));
  return model;
}

const KinematicChain& LeftArm() {
  static const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  return chain;
}

VectorX LeftReady() {
  VectorX q(7);
  q << -0.08, -1.0, -1.19, 1.94, 0.67, 1.03, -0.50;
  return q;
}

std::vector<VectorX> RandomPositions(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<VectorX> qs;
  for (int i = 0; i < n; ++i) qs.push_back(LeftArm().RandomPosition(rng));
  return qs;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const auto qs = RandomPositions(1024, 1);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(LeftArm().ForwardKinematics(qs[i++ & 1023]));
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_Jacobian(benchmark::State& state) {
  const auto qs = RandomPositions(1024, 2);
  Matrix6X J(6, 7);
  size_t i = 0;
  for (auto _ : state) {
    LeftArm().ForwardKinematicsAndJacobian(qs[i++ & 1023], nullptr, &J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_Jacobian);

void BM_FkAndJacobian(benchmark::State& state) {
  const auto qs = RandomPositions(1024, 3);
  Pose X;
  Matrix6X J(6, 7);
  size_t i = 0;
  for (auto _ : state) {
    LeftArm().ForwardKinematicsAndJacobian(qs[i++ & 1023], &X, &J);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_FkAndJacobian);

void BM_FkAndJacobianFixedSize(benchmark::State& state) {
  const auto qs = RandomPositions(1024, 3);
  std::vector<Eigen::Matrix<double, 7, 1>> fixed(qs.begin(), qs.end());
  Pose X;
  Eigen::Matrix<double, 6, 7> J;
  size_t i = 0;
  for (auto _ : state) {
    LeftArm().ForwardKinematicsAndJacobian(fixed[i++ & 1023], &X, J);
    benchmark::DoNotOptimize(J.data());
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_FkAndJacobianFixedSize);

// IK of random reachable targets (FK of random in-limit q), 512 of them cycled: the mean time per
// call (Time), the median and 90th percentile per call, the success rate and mean iterations.
void RunIk(benchmark::State& state, bool random_seed) {
  const int kTargets = 512;
  std::mt19937_64 rng(4);
  std::vector<Pose> targets;
  std::vector<VectorX> seeds;
  for (int i = 0; i < kTargets; ++i) {
    targets.push_back(LeftArm().ForwardKinematics(LeftArm().RandomPosition(rng)));
    seeds.push_back(random_seed ? LeftArm().RandomPosition(rng) : LeftReady());
  }
  long successes = 0, calls = 0, iterations = 0;
  std::vector<double> micros;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % kTargets;
    const auto start = std::chrono::steady_clock::now();
    const IkResult r = SolveIk(LeftArm(), targets[k], seeds[k]);
    micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    successes += r.ok();
    iterations += r.iterations;
    ++calls;
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["median_us"] = Median(micros);
  state.counters["p90_us"] = Quantile(micros, 0.9);
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(calls);
  state.counters["iterations"] = static_cast<double>(iterations) / static_cast<double>(calls);
}

void BM_Ik(benchmark::State& state) { RunIk(state, false); }
BENCHMARK(BM_Ik)->Unit(benchmark::kMicrosecond)->Iterations(2048)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_IkRandomSeed(benchmark::State& state) { RunIk(state, true); }
BENCHMARK(BM_IkRandomSeed)->Unit(benchmark::kMicrosecond)->Iterations(2048)->Repetitions(5)->ReportAggregatesOnly(true);

// IK to table-top views (camera looking down over the table) from the ready pose.
void BM_IkTableTop(benchmark::State& state) {
  std::vector<Pose> targets;
  for (double x : {0.6, 0.7, 0.8})
    for (double y : {0.0, 0.2, 0.4})
      for (double z : {-0.1, 0.05, 0.2}) {
        Pose X = Pose::Identity();
        X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        X.translation() = Vector3(x, y, z);
        targets.push_back(X);
      }
  const VectorX seed = LeftReady();
  size_t i = 0;
  long successes = 0, calls = 0;
  for (auto _ : state) {
    const IkResult r = SolveIk(LeftArm(), targets[i++ % targets.size()], seed);
    successes += r.ok();
    ++calls;
  }
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(calls);
}
BENCHMARK(BM_IkTableTop)->Unit(benchmark::kMicrosecond);

void BM_IkMany8(benchmark::State& state) {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  X.translation() = Vector3(0.7, 0.2, 0.05);
  size_t found = 0;
  for (auto _ : state) found = SolveIkMany(LeftArm(), X, 8).solutions.size();
  state.counters["solutions"] = static_cast<double>(found);
}
BENCHMARK(BM_IkMany8)->Unit(benchmark::kMicrosecond);

// Not a speed figure: the spread of the default kinematic error at the left camera over 100 seeds x
// 18 table-top reaching configurations (camera looking down at x 0.6-0.8, y 0.1-0.3, z -0.1..0.2).
void BM_KinematicErrorSpread(benchmark::State& state) {
  std::vector<VectorX> qs;
  for (double x : {0.6, 0.7, 0.8})
    for (double y : {0.1, 0.3})
      for (double z : {-0.1, 0.05, 0.2}) {
        Pose X = Pose::Identity();
        X.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        X.translation() = Vector3(x, y, z);
        const IkResult r = SolveIk(LeftArm(), X, LeftReady());
        if (r.ok()) qs.push_back(r.q);
      }
  std::vector<double> cm, deg;
  for (auto _ : state) {
    cm.clear();
    deg.clear();
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      KinematicErrorParams params = DefaultKinematicError();
      params.seed = seed;
      const KinematicChain truth(ApplyKinematicError(Baxter(), params), "base", "left_hand_camera");
      for (const VectorX& q : qs) {
        const Pose a = LeftArm().ForwardKinematics(q), b = truth.ForwardKinematics(q);
        cm.push_back(PositionError(a, b) * 100);
        deg.push_back(OrientationError(a, b) * 180 / M_PI);
      }
    }
  }
  const auto fraction_in = [](const std::vector<double>& v, double lo, double hi) {
    return static_cast<double>(std::count_if(v.begin(), v.end(), [&](double x) { return x >= lo && x <= hi; })) /
           static_cast<double>(v.size());
  };
  state.counters["configs"] = static_cast<double>(qs.size());
  for (auto [name, f] : {std::pair{"p10", 0.1}, {"p25", 0.25}, {"p50", 0.5}, {"p75", 0.75}, {"p90", 0.9}}) {
    state.counters[std::string("cm_") + name] = Quantile(cm, f);
    state.counters[std::string("deg_") + name] = Quantile(deg, f);
  }
  state.counters["cm_in_1_3"] = fraction_in(cm, 1, 3);
  state.counters["deg_in_1_3"] = fraction_in(deg, 1, 3);
}
BENCHMARK(BM_KinematicErrorSpread)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace vsrrt

BENCHMARK_MAIN();
