// vsrrt segment: perception on its own. `--cloud FILE.pcd` segments a recorded cloud; the
// `--scene/--seed` variant (render the pedestal camera in simulation, segment, score) comes with the
// simulator glue.
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/segmentation_drawing.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/segmenter.h"

namespace vsrrt::app {
namespace {

struct SegmentOptions {
  std::string cloud;
  std::string config;
  std::string out;
};

// Writes a segmentation's outputs into `out` (created): obstacles.json, segmentation.json (with the
// parameters), segmentation.png and, when `metrics` is given, metrics.json. Shared by both variants.
void WriteSegmentationOutputs(const std::string& out, const std::string& source, const std::string& frame,
                              const PointCloud& cloud, const SegmentationResult& result,
                              const SegmentationParams& params, const std::optional<DrawingCamera>& camera,
                              const SegmentationMetrics* metrics) {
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
    nlohmann::json m = metrics->ToJson();
    m["source"] = source;
    WriteJson(out + "/metrics.json", m);
  }
}

int RunSegmentCloud(const SegmentOptions& options) {
  // Read everything first: bad input writes nothing.
  const SegmentationParams params = options.config.empty() ? SegmentationParams::CameraFramePreset()
                                                           : LoadSegmentationParams(options.config);
  const PointCloud cloud = LoadPcd(options.cloud);
  Segmenter segmenter(params);
  const SegmentationResult result = segmenter.Segment(cloud);

  // mOSD-style labels are ground truth: table 1-9, objects >= 20.
  std::optional<SegmentationMetrics> metrics;
  if (cloud.has_labels()) metrics = ScoreSegmentation(cloud, result, GroundTruthFromMosdLabels(cloud.labels));
  WriteSegmentationOutputs(options.out, options.cloud, params.preset == "camera" ? "camera" : "cloud", cloud, result,
                           params, std::nullopt, metrics ? &*metrics : nullptr);

  fmt::print("{}: {} ({} points, {} finite), table {} inliers, {} objects, {:.1f} ms -> {}\n", options.cloud,
             to_string(result.status), result.num_points, result.num_finite, result.table_inliers,
             result.objects.size(), result.times.total_ms, options.out);
  if (metrics)
    fmt::print("  vs. labels: table precision {:.4f} recall {:.4f}, object points covered {:.4f}\n",
               metrics->table_precision, metrics->table_recall, metrics->object_points_covered);
  if (!result.ok()) {
    fmt::print(stderr, "vsrrt segment: {}: {}\n", to_string(result.status), result.message);
    return kExitFailure;
  }
  return kExitOk;
}

const int kRegistered = RegisterCommand({
    "segment",
    "Turn a view of the table into obstacles (RANSAC table plane, self-filter, clusters, boxes)",
    30,
    [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<SegmentOptions>();
      sub.add_option("--cloud", options->cloud, "A PCD file (organized or not, NaNs allowed, with or without colour)")
          ->check(CLI::ExistingFile);
      sub.add_option("--config", options->config,
                     "Segmentation parameters (YAML, see vsrrt/perception/segmentation_params.h and "
                     "vsrrt/perception/config/); default with --cloud: the camera-frame preset");
      sub.add_option("--out", options->out, "Output folder")->required();
      sub.footer(
          "Writes obstacles.json (replace-all box obstacles: the table, then one per object),\n"
          "segmentation.json (status, plane, boxes, per-step times, parameters), segmentation.png\n"
          "(points coloured by cluster, boxes drawn) and, when the PCD has a 'label' field (mOSD\n"
          "ground truth), metrics.json. Exit 1 when no table plane was found (outputs say why).");
      return [options] {
        if (options->cloud.empty()) Throw("give --cloud FILE.pcd (the --scene/--seed variant needs the simulator glue)");
        return RunSegmentCloud(*options);
      };
    },
});

}  // namespace
}  // namespace vsrrt::app
