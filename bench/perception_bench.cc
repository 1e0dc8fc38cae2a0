// Perception speed: this stage as shipped vs. the straightforward PCL pipeline (crop, VoxelGrid 5 mm,
// SACSegmentation, EuclideanClusterExtraction with a k-d tree), on the same 640x480 organized frames
// in the same run:
//   - "mug": PCL's table_scene_mug_stereo_textured.pcd (real stereo, camera frame),
//   - "tabletop": a synthetic depth frame of the default scene (scenes/tabletop.yaml: table, five
//     objects, Baxter at its neutral pose, pedestal camera, Kinect-like noise), segmented from the
//     depth image with the self-filter; "TabletopArmsOverTable": the same with both arms over the table.
//   - "SimulatedFrame": the simulator's own render of the default scene (MuJoCo, pedestal camera of
//     scenes/tabletop.yaml), arms neutral, and "SimulatedFrameArmOverTable" with the left arm at the
//     nominal IK of the goal (in view, over the table), scored against the simulator's truth.
// Accuracy of both on the tabletop frame is reported as counters (objects matched at IoU >= 0.5,
// mean IoU, object points covered), so "faster" is checked at "same accuracy".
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

const PointCloud* GetMug() {
  static const std::optional<PointCloud> mug =
      std::filesystem::exists(kMugPath) ? std::optional<PointCloud>(LoadPcd(kMugPath)) : std::nullopt;
  return mug ? &*mug : nullptr;
}

PclBaselineParams BaselineFor(const SegmentationParams& p) {
  PclBaselineParams b;
  b.crop = p.crop;
  b.plane = p.plane;
  b.tolerance = p.cluster.tolerance;
  b.box = p.box;
  return b;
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

// Accuracy on the tabletop frame's ground truth of fitted boxes (IoU, visible objects only: at least
// 50 points in view) and of published boxes (coverage of the true object points).
void AddAccuracyCounters(benchmark::State& state, const std::vector<ObjectCluster>& objects,
                         const std::vector<OrientedBox>& published) {
  const Tabletop& t = GetTabletop();
  std::vector<int> visible(t.frame.truth.objects.size(), 0);
  std::vector<int> object_points;
  for (std::size_t i = 0; i < t.cloud_W.size(); ++i) {
    const int k = t.frame.truth.point_truth[i];
    if (k >= 0 && IsFinitePoint(t.cloud_W.points[i])) {
      object_points.push_back(int(i));
      ++visible[k];
    }
  }
  int total = 0, matched = 0;
  double sum_iou = 0;
  for (std::size_t k = 0; k < t.frame.truth.objects.size(); ++k) {
    if (visible[k] < 50) continue;
    double best = 0;
    for (const auto& o : objects) best = std::max(best, ObjectIoU(t.frame.truth.objects[k], o.oriented));
    ++total;
    matched += best >= 0.5;
    sum_iou += best;
  }
  state.counters["objects_matched"] = matched;
  state.counters["objects_visible"] = total;
  state.counters["mean_iou"] = total > 0 ? sum_iou / total : 0;
  state.counters["covered"] = FractionInsideBoxes(t.cloud_W.points, object_points, published);
}

void BM_Shipped_Tabletop(benchmark::State& state) {
  const Tabletop& t = GetTabletop();
  Segmenter segmenter;  // world-frame defaults
  SegmentationResult r;
  StepTimes sum;
  int frames = 0;
  for (auto _ : state) {
    r = segmenter.SegmentDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC, &t.model, &t.q);
    benchmark::DoNotOptimize(r.obstacles.data());
    Accumulate(&sum, r.times);
    ++frames;
  }
  AddStepCounters(state, sum, frames);
  std::vector<OrientedBox> boxes;
  for (const auto& o : r.obstacles) boxes.push_back({o.X_FB, o.size});
  AddAccuracyCounters(state, r.objects, boxes);
  state.counters["clusters"] = double(r.objects.size());
}
BENCHMARK(BM_Shipped_Tabletop)->Unit(benchmark::kMillisecond);

// The same tabletop with both arms over the table: the self-filter removes ~10^4 points.
void BM_Shipped_TabletopArmsOverTable(benchmark::State& state) {
  const Tabletop& t = GetReaching();
  Segmenter segmenter;
  SegmentationResult r;
  StepTimes sum;
  int frames = 0;
  for (auto _ : state) {
    r = segmenter.SegmentDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC, &t.model, &t.q);
    benchmark::DoNotOptimize(r.obstacles.data());
    Accumulate(&sum, r.times);
    ++frames;
  }
  AddStepCounters(state, sum, frames);
  const SegmentationMetrics m = ScoreSegmentation(segmenter.cloud(), r, t.frame.truth);
  state.counters["objects_matched"] = m.objects_matched;
  state.counters["objects_visible"] = m.objects_total;
  state.counters["mean_iou"] = m.mean_iou;
  state.counters["covered"] = m.object_points_covered;
  state.counters["arm_points_left"] = m.arm_points_left;
  state.counters["robot_points"] = r.num_robot;
}
BENCHMARK(BM_Shipped_TabletopArmsOverTable)->Unit(benchmark::kMillisecond);

void BM_PclBaseline_Tabletop(benchmark::State& state) {
  const Tabletop& t = GetTabletop();
  PclBaselinePipeline baseline(BaselineFor(SegmentationParams{}));
  baseline.SetInput(t.cloud_W);
  PclBaselineResult r;
  for (auto _ : state) {
    r = baseline.Run();
    benchmark::DoNotOptimize(r.objects.data());
  }
  std::vector<OrientedBox> boxes{};
  for (const auto& o : r.objects) boxes.push_back(o.oriented_padded);
  AddAccuracyCounters(state, r.objects, boxes);
  state.counters["clusters"] = double(r.objects.size());
  state.counters["voxel_ms"] = r.voxel_ms;
  state.counters["plane_ms"] = r.plane_ms;
  state.counters["cluster_ms"] = r.cluster_ms;
}
BENCHMARK(BM_PclBaseline_Tabletop)->Unit(benchmark::kMillisecond);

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

void AddMetricCounters(benchmark::State& state, const SegmentationMetrics& m) {
  state.counters["objects_matched"] = m.objects_matched;
  state.counters["objects_visible"] = m.objects_total;
  state.counters["mean_iou"] = m.mean_iou;
  state.counters["covered"] = m.object_points_covered;
  state.counters["arm_points_left"] = m.arm_points_left;
}

void RunShippedSimulated(benchmark::State& state, bool arm_over_table) {
  const SimulatedFrame& f = GetSimulatedFrame(arm_over_table);
  Segmenter segmenter;
  SegmentationResult r;
  StepTimes sum;
  int frames = 0;
  for (auto _ : state) {
    r = segmenter.SegmentDepth(f.depth, f.intrinsics, f.X_WC, &f.nominal, &f.q);
    benchmark::DoNotOptimize(r.obstacles.data());
    Accumulate(&sum, r.times);
    ++frames;
  }
  AddStepCounters(state, sum, frames);
  AddMetricCounters(state, ScoreSegmentation(f.cloud_W, r, f.truth));
  state.counters["clusters"] = double(r.objects.size());
  state.counters["robot_points"] = r.num_robot;
}

void BM_Shipped_SimulatedFrame(benchmark::State& state) { RunShippedSimulated(state, false); }
BENCHMARK(BM_Shipped_SimulatedFrame)->Unit(benchmark::kMillisecond);

void BM_Shipped_SimulatedFrameArmOverTable(benchmark::State& state) { RunShippedSimulated(state, true); }
BENCHMARK(BM_Shipped_SimulatedFrameArmOverTable)->Unit(benchmark::kMillisecond);

// The baseline has no self-filter: the neutral frame (arms out of view) only.
void BM_PclBaseline_SimulatedFrame(benchmark::State& state) {
  const SimulatedFrame& f = GetSimulatedFrame(false);
  PclBaselinePipeline baseline(BaselineFor(SegmentationParams{}));
  baseline.SetInput(PointCloudFromDepth(f.depth, f.intrinsics, f.X_WC));
  PclBaselineResult r;
  for (auto _ : state) {
    r = baseline.Run();
    benchmark::DoNotOptimize(r.objects.data());
  }
  // IoU of its fitted boxes against the true objects visible in the frame (>= 50 points).
  std::vector<int> visible(f.truth.objects.size(), 0);
  std::vector<int> object_points;
  for (std::size_t i = 0; i < f.cloud_W.size(); ++i)
    if (const int k = f.truth.point_truth[i]; k >= 0 && IsFinitePoint(f.cloud_W.points[i])) {
      ++visible[k];
      object_points.push_back(int(i));
    }
  int total = 0, matched = 0;
  double sum_iou = 0;
  for (std::size_t k = 0; k < f.truth.objects.size(); ++k) {
    if (visible[k] < 50) continue;
    double best = 0;
    for (const auto& o : r.objects) best = std::max(best, ObjectIoU(f.truth.objects[k], o.oriented));
    ++total;
    matched += best >= 0.5;
    sum_iou += best;
  }
  std::vector<OrientedBox> boxes;
  for (const auto& o : r.objects) boxes.push_back(o.oriented_padded);
  state.counters["objects_matched"] = matched;
  state.counters["objects_visible"] = total;
  state.counters["mean_iou"] = total > 0 ? sum_iou / total : 0;
  state.counters["covered"] = FractionInsideBoxes(f.cloud_W.points, object_points, boxes);
  state.counters["clusters"] = double(r.objects.size());
  state.counters["voxel_ms"] = r.voxel_ms;
  state.counters["plane_ms"] = r.plane_ms;
  state.counters["cluster_ms"] = r.cluster_ms;
}
BENCHMARK(BM_PclBaseline_SimulatedFrame)->Unit(benchmark::kMillisecond);

void BM_Shipped_Mug(benchmark::State& state) {
  const PointCloud* mug = GetMug();
  if (!mug) {
    state.SkipWithError(("missing " + kMugPath).c_str());
    return;
  }
  Segmenter segmenter(SegmentationParams::CameraFramePreset());
  SegmentationResult r;
  StepTimes sum;
  int frames = 0;
  for (auto _ : state) {
    r = segmenter.Segment(*mug);
    benchmark::DoNotOptimize(r.obstacles.data());
    Accumulate(&sum, r.times);
    ++frames;
  }
  AddStepCounters(state, sum, frames);
  state.counters["clusters"] = double(r.objects.size());
  state.counters["table_points"] = r.table_inliers;
}
BENCHMARK(BM_Shipped_Mug)->Unit(benchmark::kMillisecond);

void BM_PclBaseline_Mug(benchmark::State& state) {
  const PointCloud* mug = GetMug();
  if (!mug) {
    state.SkipWithError(("missing " + kMugPath).c_str());
    return;
  }
  PclBaselinePipeline baseline(BaselineFor(SegmentationParams::CameraFramePreset()));
  baseline.SetInput(*mug);
  PclBaselineResult r;
  for (auto _ : state) {
    r = baseline.Run();
    benchmark::DoNotOptimize(r.objects.data());
  }
  state.counters["clusters"] = double(r.objects.size());
  state.counters["voxel_ms"] = r.voxel_ms;
  state.counters["plane_ms"] = r.plane_ms;
  state.counters["cluster_ms"] = r.cluster_ms;
}
BENCHMARK(BM_PclBaseline_Mug)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vsrrt

BENCHMARK_MAIN();
