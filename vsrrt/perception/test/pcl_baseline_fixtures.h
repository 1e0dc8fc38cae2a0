#pragma once
// Shared by the PCL baseline tests: the recorded mOSD scenes and the synthetic tabletop, with their truth.

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/perception/synthetic_scene.h"

namespace vsrrt::test {

/// ../shared/data/mosd/learn<N>.pcd, or "" when the shared data folder is not on this machine.
inline std::string MosdPath(int scene) {
  const std::string path = fmt::format("{}/mosd/learn{}.pcd", VSRRT_SHARED_DATA_DIR, scene);
  return std::filesystem::exists(path) ? path : "";
}

/// The five labelled mOSD scenes of the shared data.
inline const int kMosdScenes[] = {0, 17, 25, 33, 40};

/// The default synthetic tabletop through the pedestal camera, with Kinect-like noise.
struct NoisyTabletop {
  SyntheticCamera camera;
  SyntheticFrame frame;
  PointCloud cloud_W;  ///< Back-projected with the camera pose.
  PointCloud cloud_C;  ///< The same pixels in the camera frame.
};

inline NoisyTabletop MakeNoisyTabletop() {
  NoisyTabletop t;
  t.camera = SyntheticCamera::DefaultPedestal();
  t.camera.sigma_base = 0.0005;
  t.camera.sigma_quadratic = 0.0015;
  t.camera.seed = 7;
  t.frame = RenderSynthetic(SyntheticScene::DefaultTabletop(), t.camera);
  t.cloud_W = PointCloudFromDepth(t.frame.depth, t.camera.intrinsics, t.camera.X_WC);
  t.cloud_C = PointCloudFromDepth(t.frame.depth, t.camera.intrinsics, Pose::Identity());
  return t;
}

/// The mean and the least per-object recall (fraction of a true object's points in its best cluster).
inline std::pair<double, double> ObjectRecall(const SegmentationMetrics& m) {
  double sum = 0, least = 1;
  int n = 0;
  for (const ObjectScore& o : m.per_object)
    if (o.visible && std::isfinite(o.recall)) sum += o.recall, least = std::min(least, o.recall), ++n;
  return {n == 0 ? 0.0 : sum / n, least};
}

/// One line of scores, for the test log.
inline std::string Describe(const SegmentationMetrics& m) {
  const auto [mean_recall, least_recall] = ObjectRecall(m);
  return fmt::format("table precision {:.4f} recall {:.4f}, covered {:.4f} (object boxes {:.4f}), objects {}/{} "
                     "matched, mean IoU {:.3f}, object recall mean {:.3f} least {:.3f}",
                     m.table_precision, m.table_recall, m.object_points_covered, m.object_points_in_object_boxes,
                     m.objects_matched, m.objects_total, m.mean_iou, mean_recall, least_recall);
}

}  // namespace vsrrt::test
