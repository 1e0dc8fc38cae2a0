// Perception speed: this stage as shipped vs. PCL's pipelines as a PCL user would build them, with
// matched parameters (crop, plane threshold and constraint, cluster tolerance, minimum / maximum size,
// box fitting), on the same 640x480 organized frames in the same run:
//   PclVoxel:      CropBox, VoxelGrid 5 mm, SACSegmentation, EuclideanClusterExtraction (k-d tree);
//   PclMultiPlane: CropBox (organized), IntegralImageNormalEstimation, OrganizedMultiPlaneSegmentation,
//                  OrganizedConnectedComponentSegmentation + EuclideanClusterComparator;
//   PclSacSample:  the same with the plane from SACSegmentation on a RandomSample (no normals).
// Frames:
//   - "Tabletop": a synthetic depth frame of the default scene (scenes/tabletop.yaml: table, five objects,
//     Baxter at its neutral pose, pedestal camera, Kinect-like noise); ours from the depth image with the
//     self-filter; "TabletopArmsOverTable" (ours only: the baselines have no self-filter).
//   - "SimulatedFrame": the simulator's own render of the default scene (MuJoCo, pedestal camera), arms
//     neutral ("SimulatedFrameArmOverTable": ours only), scored against the simulator's truth.
//   - "Mosd/N": the five labelled mOSD Kinect scenes (camera preset), scored against their labels.
//   - "Mug": PCL's table_scene_mug_stereo_textured.pcd (real stereo, camera frame; no labels).
// Every benchmark reports the same accuracy counters (ScoreSegmentation against the frame's truth), so
// "faster" is read at "same accuracy". The baselines get the cloud converted once, outside the timing
// (the organized ones in the camera frame, as a depth camera gives it, with the camera pose).
// Run pinned to one core: scripts/run-benchmarks.sh, or taskset -c 0 build/bench/perception_bench.
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/pcl_organized_pipeline.h"
#include "vsrrt/perception/pcl_reference.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/robot_model.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {
namespace {

// Recorded data: $VSRRT_SHARED_DATA_DIR, else ../shared/data beside the source tree.
std::string SharedDataDir() {
  if (const char* env = std::getenv("VSRRT_SHARED_DATA_DIR"); env && *env) return env;
  return DataDir() + "/../shared/data";
}
const std::string kMugPath = SharedDataDir() + "/pcl/table_scene_mug_stereo_textured.pcd";
const int kMosdScenes[] = {0, 17, 25, 33, 40};

// The synthetic tabletop frame, built once.
struct Tabletop {
  RobotModel model;
  VectorX q;
  SyntheticCamera camera;
  SyntheticFrame frame;
  PointCloud cloud_W;
};

// Joint positions from a map of joint names (absent joints at 0).
VectorX JointPositions(const RobotModel& model, const std::map<std::string, double>& values) {
  VectorX q = VectorX::Zero(Eigen::Index(model.movable_joints().size()));
  for (std::size_t k = 0; k < model.movable_joints().size(); ++k)
    if (auto it = values.find(model.joints()[model.movable_joints()[k]].name); it != values.end())
      q[Eigen::Index(k)] = it->second;
  return q;
}

// `reaching`: both arms over the table (hands ~10 cm above it); else Baxter's untucked neutral pose
// of scenes/tabletop.yaml (the arms stay behind the crop box).
Tabletop MakeTabletop(bool reaching) {
  Tabletop t{RobotModel::FromUrdfFile(ResolveDataPath("models/baxter/baxter.urdf")), {}, {}, {}, {}};
  t.q = reaching ? JointPositions(t.model, {{"left_s0", -0.2}, {"left_s1", -0.1}, {"left_e1", 0.7}, {"left_w1", 0.8},
                                            {"right_s0", 0.5}, {"right_s1", -0.05}, {"right_e1", 0.6}, {"right_w1", 0.9}})
                 : JointPositions(t.model, {{"left_s1", -0.55}, {"left_e1", 0.75}, {"left_w1", 1.26},
                                            {"right_s1", -0.55}, {"right_e1", 0.75}, {"right_w1", 1.26}});
  {
    SyntheticScene scene = SyntheticScene::DefaultTabletop();
    scene.AddRobot(t.model, t.q);
    t.camera = SyntheticCamera::DefaultPedestal();
    t.camera.sigma_base = 0.0005;
    t.camera.sigma_quadratic = 0.0015;
    t.camera.seed = 7;
    t.frame = RenderSynthetic(scene, t.camera);
    t.cloud_W = PointCloudFromDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC);
  }
  return t;
}

const Tabletop& GetTabletop() {
  static const Tabletop t = MakeTabletop(false);
  return t;
}

const Tabletop& GetReaching() {
  static const Tabletop t = MakeTabletop(true);
  return t;
}

// A recorded cloud, loaded once; nullptr when the shared data is missing.
const PointCloud* GetRecorded(const std::string& path) {
  static std::map<std::string, std::optional<PointCloud>> clouds;
  auto it = clouds.find(path);
  if (it == clouds.end())
    it = clouds.emplace(path, std::filesystem::exists(path) ? std::optional<PointCloud>(LoadPcd(path)) : std::nullopt).first;
  return it->second ? &*it->second : nullptr;
}

std::string MosdPath(int scene) { return fmt::format("{}/mosd/learn{}.pcd", SharedDataDir(), scene); }


// ---- the counters: the same for every pipeline ----

void AddAccuracy(benchmark::State& state, const PointCloud& cloud, const SegmentationResult& r,
                 const SegmentationGroundTruth* truth) {
  state.counters["clusters"] = double(r.objects.size());
  state.counters["table_points"] = r.table_inliers;
  if (!truth) return;
  const SegmentationMetrics m = ScoreSegmentation(cloud, r, *truth);
  state.counters["objects_matched"] = m.objects_matched;
  state.counters["objects_visible"] = m.objects_total;
  state.counters["mean_iou"] = m.mean_iou;
  state.counters["covered"] = m.object_points_covered;
  state.counters["table_precision"] = m.table_precision;
  state.counters["table_recall"] = m.table_recall;
  double recall = 0;
  int n = 0;
  for (const ObjectScore& o : m.per_object)
    if (o.visible && std::isfinite(o.recall)) recall += o.recall, ++n;
  state.counters["object_recall"] = n ? recall / n : 0;
  state.counters["arm_points_left"] = m.arm_points_left;
  state.counters["robot_clusters"] = m.robot_clusters;
}

void AddStepCounters(benchmark::State& state, const StepTimes& sum, int frames) {
  const double n = std::max(1, frames);
  state.counters["to_cloud_ms"] = sum.to_cloud_ms / n;
  state.counters["crop_ms"] = sum.crop_ms / n;
  state.counters["plane_ms"] = sum.plane_ms / n;
  state.counters["table_ms"] = sum.table_ms / n;
  state.counters["self_ms"] = sum.self_filter_ms / n;
  state.counters["cluster_ms"] = sum.cluster_ms / n;
  state.counters["boxes_ms"] = sum.boxes_ms / n;
}

void Accumulate(StepTimes* sum, const StepTimes& t) {
  sum->to_cloud_ms += t.to_cloud_ms;
  sum->crop_ms += t.crop_ms;
  sum->plane_ms += t.plane_ms;
  sum->table_ms += t.table_ms;
  sum->self_filter_ms += t.self_filter_ms;
  sum->cluster_ms += t.cluster_ms;
  sum->boxes_ms += t.boxes_ms;
}

// Runs `segment` (returning a SegmentationResult) per iteration, then the step and accuracy counters.
template <typename F>
void RunShipped(benchmark::State& state, const PointCloud& scored_cloud, const SegmentationGroundTruth* truth,
                F&& segment) {
  SegmentationResult r;
  StepTimes sum;
  int frames = 0;
  for (auto _ : state) {
    r = segment();
    benchmark::DoNotOptimize(r.obstacles.data());
    Accumulate(&sum, r.times);
    ++frames;
  }
  AddStepCounters(state, sum, frames);
  AddAccuracy(state, scored_cloud, r, truth);
  state.counters["robot_points"] = r.num_robot;
}

// Runs a baseline (PclVoxelPipeline or PclOrganizedPipeline, input set) per iteration, then its counters.
template <typename Pipeline>
void RunBaseline(benchmark::State& state, const Pipeline& pipeline, const PointCloud& scored_cloud,
                 const SegmentationGroundTruth* truth) {
  PclBaselineResult r;
  for (auto _ : state) {
    r = pipeline.Run();
    benchmark::DoNotOptimize(r.segmentation.obstacles.data());
  }
  if (!r.segmentation.ok()) state.SkipWithError(r.segmentation.message.c_str());
  state.counters["crop_ms"] = r.crop_ms;
  state.counters["voxel_ms"] = r.voxel_ms;
  state.counters["normals_ms"] = r.normals_ms;
  state.counters["plane_ms"] = r.plane_ms;
  state.counters["extract_ms"] = r.extract_ms;
  state.counters["cluster_ms"] = r.cluster_ms;
  state.counters["boxes_ms"] = r.boxes_ms;
  AddAccuracy(state, scored_cloud, r.segmentation, truth);
}

// The three baselines on one frame: `cloud` in the parameters' frame (voxel pipeline), `cloud_C` in the
// camera frame with the camera at X_WC (organized pipelines).
enum class Baseline { kVoxel, kMultiPlane, kSacSample };

void RunBaselineOn(benchmark::State& state, Baseline which, const SegmentationParams& params, const PointCloud& cloud,
                   const PointCloud& cloud_C, const Pose& X_WC, const PointCloud& scored_cloud,
                   const SegmentationGroundTruth* truth) {
  if (which == Baseline::kVoxel) {
    PclVoxelPipeline pipeline(PclVoxelParams::MatchedTo(params));
    pipeline.SetInput(cloud);
    RunBaseline(state, pipeline, scored_cloud, truth);
    return;
  }
  PclOrganizedPipeline pipeline(PclOrganizedParams::MatchedTo(
      params, which == Baseline::kMultiPlane ? OrganizedPlaneMethod::kMultiPlane : OrganizedPlaneMethod::kSacRandomSample));
  pipeline.SetInput(cloud_C, X_WC);
  RunBaseline(state, pipeline, scored_cloud, truth);
}

// Registers BM_PclVoxel_<frame>, BM_PclMultiPlane_<frame> and BM_PclSacSample_<frame>, each calling
// run(state, baseline); true, for a static initializer (in file order, like BENCHMARK).
bool RegisterBaselines(const std::string& frame, void (*run)(benchmark::State&, Baseline)) {
  for (const auto& [name, which] : {std::pair{"PclVoxel", Baseline::kVoxel}, std::pair{"PclMultiPlane", Baseline::kMultiPlane},
                                    std::pair{"PclSacSample", Baseline::kSacSample}})
    benchmark::RegisterBenchmark(fmt::format("BM_{}_{}", name, frame).c_str(),
                                 [run, which = which](benchmark::State& state) { run(state, which); })
        ->Unit(benchmark::kMillisecond);
  return true;
}

// ---- synthetic tabletop ----

// The world-frame defaults with Baxter's arms in the self-filter (configs/robots/baxter.yaml names them).
SegmentationParams BaxterParams() {
  SegmentationParams p;
  p.self_filter.arms = {{"base", "left_hand"}, {"base", "right_hand"}};
  return p;
}

void BM_Shipped_Tabletop(benchmark::State& state) {
  const Tabletop& t = GetTabletop();
  Segmenter segmenter(BaxterParams());  // world-frame defaults, Baxter's arms
  RunShipped(state, t.cloud_W, &t.frame.truth,
             [&] { return segmenter.SegmentDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC, &t.model, &t.q); });
}
BENCHMARK(BM_Shipped_Tabletop)->Unit(benchmark::kMillisecond);

// The same tabletop with both arms over the table: the self-filter removes ~10^4 points.
void BM_Shipped_TabletopArmsOverTable(benchmark::State& state) {
  const Tabletop& t = GetReaching();
  Segmenter segmenter(BaxterParams());
  RunShipped(state, t.cloud_W, &t.frame.truth,
             [&] { return segmenter.SegmentDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC, &t.model, &t.q); });
}
BENCHMARK(BM_Shipped_TabletopArmsOverTable)->Unit(benchmark::kMillisecond);

void RunBaselineTabletop(benchmark::State& state, Baseline which) {
  const Tabletop& t = GetTabletop();
  static const PointCloud cloud_C = PointCloudFromDepth(t.frame.depth, t.camera.intrinsics, Pose::Identity());
  RunBaselineOn(state, which, SegmentationParams{}, t.cloud_W, cloud_C, t.camera.X_WC, t.cloud_W, &t.frame.truth);
}
[[maybe_unused]] const bool kTabletopBaselines = RegisterBaselines("Tabletop", RunBaselineTabletop);

// A frame rendered by the simulator (default scene), its truth labelled by the nearest true surface
// (the table slab, the objects, the TRUE robot's shapes), as vsrrt/pipeline/perception_simulation
// does (the benchmark links sim and perception only, so the few lines are repeated here).
struct SimulatedFrame {
  RobotModel nominal;
  VectorX q;
  CameraIntrinsics intrinsics;
  Pose X_WC;
  ImageF depth;
  PointCloud cloud_W;
  SegmentationGroundTruth truth;
};

SimulatedFrame MakeSimulatedFrame(bool arm_over_table) {
  const Scene scene = LoadScene(DefaultScenePath());
  Simulator sim(scene);
  if (arm_over_table) {
    const KinematicChain chain(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
    const VectorX q0 = sim.JointPositions();
    const IkResult ik = SolveIk(chain, scene.goal_X_WC, chain.FromModelPositions(q0));
    if (!ik.ok()) throw Error("perception_bench: the default scene's goal is out of reach of the nominal IK");
    VectorX q = q0;
    for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = ik.q[i];
    sim.SetJointPositions(q);
  }
  SimulatedFrame f{sim.nominal_robot(), sim.JointPositions(), sim.Intrinsics(SimCamera::kDepth),
                   sim.ReportedCameraPose(SimCamera::kDepth), sim.RenderDepth(SimCamera::kDepth), {}, {}};
  f.cloud_W = PointCloudFromDepth(f.depth, f.intrinsics, sim.TrueCameraPose(SimCamera::kDepth));
  SyntheticScene truth;
  const ObjectTruth table = sim.Table();
  truth.AddTable(table.X_WO.translation(), table.size, scene.table.leg_height);
  for (const ObjectTruth& o : sim.Objects()) {
    if (o.shape == ObjectShape::kCylinder)
      truth.AddCylinder(o.name, o.size.x(), o.size.z(), o.X_WO);
    else
      truth.AddBox(o.name, o.size, o.X_WO);
  }
  truth.AddRobot(sim.true_robot(), f.q);
  f.truth = GroundTruthForCloud(truth, f.cloud_W);
  return f;
}

const SimulatedFrame& GetSimulatedFrame(bool arm_over_table) {
  static const SimulatedFrame neutral = MakeSimulatedFrame(false);
  static const SimulatedFrame over = MakeSimulatedFrame(true);
  return arm_over_table ? over : neutral;
}


void RunShippedSimulated(benchmark::State& state, bool arm_over_table) {
  const SimulatedFrame& f = GetSimulatedFrame(arm_over_table);
  Segmenter segmenter(BaxterParams());
  RunShipped(state, f.cloud_W, &f.truth, [&] { return segmenter.SegmentDepth(f.depth, f.intrinsics, f.X_WC, &f.nominal, &f.q); });
}

void BM_Shipped_SimulatedFrame(benchmark::State& state) { RunShippedSimulated(state, false); }
BENCHMARK(BM_Shipped_SimulatedFrame)->Unit(benchmark::kMillisecond);

void BM_Shipped_SimulatedFrameArmOverTable(benchmark::State& state) { RunShippedSimulated(state, true); }
BENCHMARK(BM_Shipped_SimulatedFrameArmOverTable)->Unit(benchmark::kMillisecond);

// The baselines have no self-filter: the neutral frame (arms out of view) only. They segment the view
// with the reported camera pose, as ours does; scoring uses the true one.
void RunBaselineSimulated(benchmark::State& state, Baseline which) {
  const SimulatedFrame& f = GetSimulatedFrame(false);
  static const PointCloud cloud_W = PointCloudFromDepth(f.depth, f.intrinsics, f.X_WC);
  static const PointCloud cloud_C = PointCloudFromDepth(f.depth, f.intrinsics, Pose::Identity());
  RunBaselineOn(state, which, SegmentationParams{}, cloud_W, cloud_C, f.X_WC, f.cloud_W, &f.truth);
}
[[maybe_unused]] const bool kSimulatedBaselines = RegisterBaselines("SimulatedFrame", RunBaselineSimulated);

// ---- recorded clouds (camera preset): the five mOSD scenes (labelled) and the mug (no labels) ----

// The recorded cloud of a benchmark (the mOSD scene of its argument, or the mug) and its truth.
struct Recorded {
  const PointCloud* cloud = nullptr;
  std::optional<SegmentationGroundTruth> truth;
};
Recorded GetRecordedFor(benchmark::State& state, bool mosd) {
  const std::string path = mosd ? MosdPath(int(state.range(0))) : kMugPath;
  Recorded r{GetRecorded(path), std::nullopt};
  if (!r.cloud) {
    state.SkipWithError(("missing " + path).c_str());
    return r;
  }
  if (r.cloud->has_labels()) r.truth = GroundTruthFromMosdLabels(r.cloud->labels);
  return r;
}

void RunShippedRecorded(benchmark::State& state, bool mosd) {
  const Recorded rec = GetRecordedFor(state, mosd);
  if (!rec.cloud) return;
  Segmenter segmenter(SegmentationParams::CameraFramePreset());
  RunShipped(state, *rec.cloud, rec.truth ? &*rec.truth : nullptr, [&] { return segmenter.Segment(*rec.cloud); });
}

void RunBaselineRecorded(benchmark::State& state, bool mosd, Baseline which) {
  const Recorded rec = GetRecordedFor(state, mosd);
  if (!rec.cloud) return;
  RunBaselineOn(state, which, SegmentationParams::CameraFramePreset(), *rec.cloud, *rec.cloud, Pose::Identity(),
                *rec.cloud, rec.truth ? &*rec.truth : nullptr);
}

void BM_Shipped_Mosd(benchmark::State& state) { RunShippedRecorded(state, true); }
void BM_PclVoxel_Mosd(benchmark::State& state) { RunBaselineRecorded(state, true, Baseline::kVoxel); }
void BM_PclMultiPlane_Mosd(benchmark::State& state) { RunBaselineRecorded(state, true, Baseline::kMultiPlane); }
void BM_PclSacSample_Mosd(benchmark::State& state) { RunBaselineRecorded(state, true, Baseline::kSacSample); }
void MosdScenes(benchmark::internal::Benchmark* b) {
  for (int scene : kMosdScenes) b->Arg(scene);
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_Shipped_Mosd)->Apply(MosdScenes);
BENCHMARK(BM_PclVoxel_Mosd)->Apply(MosdScenes);
BENCHMARK(BM_PclMultiPlane_Mosd)->Apply(MosdScenes);
BENCHMARK(BM_PclSacSample_Mosd)->Apply(MosdScenes);

void BM_Shipped_Mug(benchmark::State& state) { RunShippedRecorded(state, false); }
BENCHMARK(BM_Shipped_Mug)->Unit(benchmark::kMillisecond);
[[maybe_unused]] const bool kMugBaselines =
    RegisterBaselines("Mug", [](benchmark::State& state, Baseline which) { RunBaselineRecorded(state, false, which); });

}  // namespace
}  // namespace vsrrt

BENCHMARK_MAIN();
