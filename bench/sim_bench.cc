// Speed of the simulation stage on the default scene (scenes/tabletop.yaml): one physics step, renders
// of each camera, and one control period of the closed loop (1/30 s of physics + RGB-D of the pedestal
// camera + RGB of the wrist camera). Run pinned to one core: taskset -c 0 build/bench/sim_bench
// (llvmpipe then renders with one thread; LP_NUM_THREADS=N changes that).

#include <cmath>
#include <memory>

#include <benchmark/benchmark.h>

#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {
namespace {

// One simulator for all benchmarks (the GL context is per process anyway), warmed up: the first render
// of each kind creates the GL context, uploads textures and compiles llvmpipe's shaders.
Simulator& Sim() {
  static std::unique_ptr<Simulator> sim = [] {
    auto s = std::make_unique<Simulator>(LoadScene(DefaultScenePath()));
    s->RenderRgbd(SimCamera::kDepth);
    s->RenderRgb(SimCamera::kWrist);
    s->RenderOverview(1280, 960);
    return s;
  }();
  return *sim;
}

// A slow sinusoid on the left arm around the initial pose, so the servo and contacts do real work.
void CommandWave(Simulator& sim, const VectorX& q0, double t) {
  VectorX q = q0;
  for (int i = 0; i < std::min<int>(7, int(q.size())); ++i) q[i] += 0.15 * std::sin(2 * M_PI * 0.5 * t + i);
  sim.CommandJointPositions(q);
}

void BM_SimulatorConstruction(benchmark::State& state) {
  const Scene scene = LoadScene(DefaultScenePath());
  for (auto _ : state) {
    Simulator sim(scene);
    benchmark::DoNotOptimize(sim.time());
  }
}
BENCHMARK(BM_SimulatorConstruction)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_PhysicsStep(benchmark::State& state) {
  Simulator& sim = Sim();
  const VectorX q0 = sim.nominal_robot().PositionsFromMap(sim.scene().robot.initial_q);
  for (auto _ : state) {
    CommandWave(sim, q0, sim.time());
    sim.Step(1);
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(double(state.iterations()) * sim.timestep(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();

void BM_RenderDepthCameraRgb(benchmark::State& state) {
  Simulator& sim = Sim();
  for (auto _ : state) benchmark::DoNotOptimize(sim.RenderRgb(SimCamera::kDepth).data.data());
}
BENCHMARK(BM_RenderDepthCameraRgb)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_RenderDepthCameraDepth(benchmark::State& state) {
  Simulator& sim = Sim();
  for (auto _ : state) benchmark::DoNotOptimize(sim.RenderDepth(SimCamera::kDepth).data.data());
}
BENCHMARK(BM_RenderDepthCameraDepth)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_RenderDepthCameraRgbd(benchmark::State& state) {
  Simulator& sim = Sim();
  for (auto _ : state) benchmark::DoNotOptimize(sim.RenderRgbd(SimCamera::kDepth).depth.data.data());
}
BENCHMARK(BM_RenderDepthCameraRgbd)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_RenderWristRgb(benchmark::State& state) {
  Simulator& sim = Sim();
  for (auto _ : state) benchmark::DoNotOptimize(sim.RenderRgb(SimCamera::kWrist).data.data());
}
BENCHMARK(BM_RenderWristRgb)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_RenderOverview(benchmark::State& state) {
  Simulator& sim = Sim();
  for (auto _ : state) benchmark::DoNotOptimize(sim.RenderOverview(1280, 960).data.data());
}
BENCHMARK(BM_RenderOverview)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// One 30 Hz control period: 1/30 s of physics, then what the loop reads from both cameras.
void BM_StepPlusRenderBothCameras(benchmark::State& state) {
  Simulator& sim = Sim();
  const VectorX q0 = sim.nominal_robot().PositionsFromMap(sim.scene().robot.initial_q);
  const int steps = int(std::lround(1.0 / 30 / sim.timestep()));
  for (auto _ : state) {
    CommandWave(sim, q0, sim.time());
    sim.Step(steps);
    const RgbdImage pedestal = sim.RenderRgbd(SimCamera::kDepth);
    const ImageU8 wrist = sim.RenderRgb(SimCamera::kWrist);
    benchmark::DoNotOptimize(pedestal.depth.data.data());
    benchmark::DoNotOptimize(wrist.data.data());
  }
  state.counters["Hz"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepPlusRenderBothCameras)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
}  // namespace vsrrt

BENCHMARK_MAIN();
