// vsrrt segment: perception on its own. `--cloud FILE.pcd` segments a recorded cloud; the
// `--scene/--seed` variant renders the pedestal camera in simulation, segments the view (nominal
// self-filter, reported camera pose) and scores it against the simulator's ground truth.
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/segmentation_drawing.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt::app {
namespace {

struct SegmentOptions {
  std::string cloud;
  std::string config;
  std::string perception_method;  ///< --perception-method: overrides the config's `method`.
  SceneOptions scene;           ///< --scene, --seed and --out (shared by both variants).
  bool arm_over_table = false;  ///< Simulation: the left arm at the nominal IK of the goal, in view.
};

// Writes a segmentation's outputs into `out` (created): obstacles.json, segmentation.json (with the
// parameters), segmentation.png and, when `metrics` is given, metrics.json. Shared by both variants.
void WriteSegmentationOutputs(const std::string& out, const std::string& source, const std::string& frame,
                              const PointCloud& cloud, const SegmentationResult& result,
                              const SegmentationParams& params, const std::optional<DrawingCamera>& camera,
                              const nlohmann::json* metrics) {
  MakeDirectories(out);
  nlohmann::json obstacles = ObstaclesToJson(result.obstacles, frame);
  obstacles["status"] = to_string(result.status);
  obstacles["source"] = source;
  WriteJson(out + "/obstacles.json", obstacles);
  nlohmann::json record = result.ToJson();
  record["source"] = source;
  record["frame"] = frame;
  record["cloud"] = {{"width", cloud.width},      {"height", cloud.height},       {"points", cloud.size()},
                     {"organized", cloud.organized()}, {"has_rgb", cloud.has_rgb()}, {"has_labels", cloud.has_labels()}};
  record["params"] = params.ToJson();
  WriteJson(out + "/segmentation.json", record);
  WritePng(out + "/segmentation.png", DrawSegmentation(cloud, result, camera));
  if (metrics) {
    nlohmann::json m = *metrics;
    m["source"] = source;
    WriteJson(out + "/metrics.json", m);
  }
}

// The parameters: the config file (or `preset`), then --perception-method.
SegmentationParams ResolveParams(const SegmentOptions& options, const SegmentationParams& preset) {
  SegmentationParams params = options.config.empty() ? preset : LoadSegmentationParams(options.config);
  if (!options.perception_method.empty())
    params.method =
        WithErrorContext("--perception-method", [&] { return ParseSegmentationMethod(options.perception_method); });
  return params;
}

int RunSegmentCloud(const SegmentOptions& options) {
  // Read everything first: bad input writes nothing.
  const SegmentationParams params = ResolveParams(options, SegmentationParams::CameraFramePreset());
  const PointCloud cloud = LoadPcd(options.cloud);
  Segmenter segmenter(params);
  const SegmentationResult result = segmenter.Segment(cloud);

  // mOSD-style labels are ground truth: table 1-9, objects >= 20.
  std::optional<SegmentationMetrics> metrics;
  if (cloud.has_labels()) metrics = ScoreSegmentation(cloud, result, GroundTruthFromMosdLabels(cloud.labels));
  const nlohmann::json metrics_json = metrics ? metrics->ToJson() : nlohmann::json();
  const std::string& out = options.scene.out;
  WriteSegmentationOutputs(out, options.cloud, params.preset == "camera" ? "camera" : "cloud", cloud, result, params,
                           std::nullopt, metrics ? &metrics_json : nullptr);

  fmt::print("{}: {} ({} points, {} finite), table {} inliers, {} objects, {:.1f} ms -> {}\n", options.cloud,
             to_string(result.status), result.num_points, result.num_finite, result.table_inliers,
             result.objects.size(), result.times.total_ms, out);
  if (metrics)
    fmt::print("  vs. labels: table precision {:.4f} recall {:.4f}, object points covered {:.4f}\n",
               metrics->table_precision, metrics->table_recall, metrics->object_points_covered);
  if (!result.ok()) {
    fmt::print(stderr, "vsrrt segment: {}: {}\n", to_string(result.status), result.message);
    return kExitFailure;
  }
  return kExitOk;
}

int RunSegmentSimulation(const SegmentOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written. Parameters: the
  // robot config's (its arms for the self-filter, its crop box), then --config over them, then
  // --perception-method.
  const RobotConfig robot = ResolveRobotConfig(options.scene);
  SegmentationParams params = SegmentationParams::FromYaml(
      MergeYaml(robot.mission["perception"], options.config.empty() ? YAML::Node() : LoadYamlFile(options.config)),
      options.config.empty() ? robot.file + ": mission.perception" : options.config);
  if (!options.perception_method.empty())
    params.method =
        WithErrorContext("--perception-method", [&] { return ParseSegmentationMethod(options.perception_method); });
  const Scene scene = ResolveScene(options.scene, robot);
  Simulator sim(scene);
  if (options.arm_over_table) {
    const std::optional<VectorX> q = ArmOverTablePositions(sim);
    if (!q)
      Throw("--arm-over-table: the nominal model's IK finds no solution for the goal {} of scene '{}' ({})",
            ToString(scene.goal_X_WC), scene.name, scene.source);
    sim.SetJointPositions(*q);
  }
  Segmenter segmenter(params);
  const PerceptionSimulationResult r = SegmentInSimulation(sim, segmenter);
  const SegmentationResult& result = r.segmentation;
  const SegmentationMetrics& m = r.metrics;

  const std::string source = scene.source.empty() ? scene.name : scene.source;
  nlohmann::json metrics = r.MetricsJson();
  metrics["scene"] = scene.name;
  metrics["seed"] = options.scene.seed ? nlohmann::json(*options.scene.seed) : nlohmann::json(nullptr);
  metrics["arm_pose"] = options.arm_over_table ? "over_table" : "initial";
  metrics["status"] = to_string(result.status);
  WriteSegmentationOutputs(options.scene.out, source, "world", r.cloud, result, params,
                           DrawingCamera{r.intrinsics, r.X_WC_reported}, &metrics);

  fmt::print("{} (arm {}): {}, table {} inliers, {} objects, {:.1f} ms -> {}\n", source,
             options.arm_over_table ? "over the table" : "in its initial pose", to_string(result.status), result.table_inliers,
             result.objects.size(), result.times.total_ms, options.scene.out);
  fmt::print(
      "  vs. truth: {}/{} objects matched ({} hidden), mean IoU {:.3f}, object points covered {:.4f},\n"
      "  arm points left {:.4f}, table normal {:.3f} deg, height {:.2f} mm, obstacles on the robot {}\n",
      m.objects_matched, m.objects_total, m.objects_hidden, m.mean_iou, m.object_points_covered, m.arm_points_left,
      m.table_normal_error_deg, m.table_height_error_mm, r.obstacles_on_robot);
  if (!result.ok()) {
    fmt::print(stderr, "vsrrt segment: {}: {}\n", to_string(result.status), result.message);
    return kExitFailure;
  }
  return kExitOk;
}

const int kSegmentRegistered = RegisterCommand({
    "segment",
    "Turn a view of the table into obstacles (RANSAC table plane, self-filter, clusters, boxes)",
    30,
    [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<SegmentOptions>();
      sub.add_option("--cloud", options->cloud, "A PCD file (organized or not, NaNs allowed, with or without colour)")
          ->check(CLI::ExistingFile);
      sub.add_option("--config", options->config,
                     "Segmentation parameters (YAML, see vsrrt/perception/segmentation_params.h and "
                     "vsrrt/perception/config/); default: the camera-frame preset with --cloud, the world "
                     "defaults in simulation");
      sub.add_option("--perception-method", options->perception_method,
                     "fast (default: this project's RANSAC and image-space clusters) or paper (PCL's "
                     "SACSegmentation plane and k-d tree EuclideanClusterExtraction, as the paper)");
      AddSceneOptions(sub, &options->scene, /*out_required=*/true);
      sub.add_flag("--arm-over-table", options->arm_over_table,
                   "Simulation: put the left arm at the nominal IK solution of the scene's goal (over the "
                   "table, in the pedestal camera's view) so the self-filter has work to do");
      sub.footer(
          "Two variants. --cloud FILE.pcd segments a recorded cloud. Without --cloud the scene\n"
          "(--scene, --seed) is simulated: the pedestal camera's depth image is segmented with the\n"
          "reported camera pose and the nominal model's self-filter, and scored against ground truth.\n"
          "Writes obstacles.json (replace-all box obstacles: the table, then one per object),\n"
          "segmentation.json (status, plane, boxes, per-step times, parameters), segmentation.png\n"
          "(points coloured by cluster, boxes drawn) and metrics.json (simulation, or a PCD with a\n"
          "'label' field = mOSD ground truth): objects_total / objects_hidden / objects_matched (3D IoU\n"
          ">= 0.5), mean_iou, object_points_covered, arm_points_left, table_normal_error_deg,\n"
          "table_height_error_mm, obstacles_on_robot, time_ms per step. Exit 1 when no table plane\n"
          "was found (outputs say why), 2 on bad input (nothing written).");
      return [options] {
        if (!options->cloud.empty()) {
          if (!options->scene.scene_file.empty() || options->scene.seed || options->arm_over_table)
            Throw("--cloud {} cannot be combined with --scene, --seed or --arm-over-table (those simulate a view)",
                  options->cloud);
          return RunSegmentCloud(*options);
        }
        return RunSegmentSimulation(*options);
      };
    },
});

}  // namespace
}  // namespace vsrrt::app
