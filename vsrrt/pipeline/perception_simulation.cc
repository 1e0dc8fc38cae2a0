#include "vsrrt/pipeline/perception_simulation.h"

#include <chrono>
#include <cmath>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt {
namespace {

using Clock = std::chrono::steady_clock;

// A box that bounds a primitive (vsrrt::Shape conventions: box full extents; cylinder (radius,
// length) along z; sphere (radius)).
OrientedBox BoundingBox(const SyntheticShape& s) {
  switch (s.type) {
    case ShapeType::kBox: return {s.X_WS, s.size};
    case ShapeType::kCylinder: return {s.X_WS, Vector3(2 * s.size.x(), 2 * s.size.x(), s.size.y())};
    case ShapeType::kSphere: return {s.X_WS, Vector3::Constant(2 * s.size.x())};
    case ShapeType::kMesh: break;  // synthetic shapes are primitives
  }
  return {s.X_WS, Vector3::Zero()};
}

OrientedBox ToBox(const Obstacle& o) { return {o.X_FB, o.size}; }

// The render's colours on the cloud (for segmentation.png), when the sizes agree.
void AttachRgb(const ImageU8& rgb, PointCloud* cloud) {
  if (rgb.channels != 3 || std::size_t(rgb.width) * rgb.height != cloud->size()) return;
  cloud->rgb.resize(cloud->size());
  for (std::size_t i = 0; i < cloud->size(); ++i)
    for (int c = 0; c < 3; ++c) cloud->rgb[i][c] = rgb.data[3 * i + c];
}

// True when a point of a `spacing` grid inside `shape` lies inside `box`.
bool ShapeReachesIntoBox(const SyntheticShape& shape, const OrientedBox& box, double spacing) {
  const OrientedBox bound = BoundingBox(shape);
  if (IntersectionVolume(bound, box) <= 0) return false;
  Eigen::Vector3i n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, int(std::ceil(bound.size[a] / spacing)));
  for (int i = 0; i <= n.x(); ++i)
    for (int j = 0; j <= n.y(); ++j)
      for (int k = 0; k <= n.z(); ++k) {
        const Vector3 p_B = (Vector3(double(i) / n.x(), double(j) / n.y(), double(k) / n.z()) - Vector3::Constant(0.5))
                                .cwiseProduct(bound.size);
        const Vector3 p_W = bound.X_FB * p_B;
        if (box.Contains(p_W) && SignedDistance(shape, p_W) <= 1e-9) return true;
      }
  return false;
}

}  // namespace

void PerceptionSimulationOptions::Validate() const {
  if (!(truth_margin > 0)) Throw("perception simulation: truth_margin = {} m must be > 0", truth_margin);
  if (!(robot_sample_spacing > 0))
    Throw("perception simulation: robot_sample_spacing = {} m must be > 0", robot_sample_spacing);
  if (!(score.iou_threshold > 0 && score.iou_threshold <= 1))
    Throw("perception simulation: score.iou_threshold = {} must be in (0, 1]", score.iou_threshold);
  if (score.min_visible_points < 1)
    Throw("perception simulation: score.min_visible_points = {} must be >= 1", score.min_visible_points);
}

nlohmann::json PerceptionSimulationOptions::ToJson() const {
  return {{"iou_threshold", score.iou_threshold},
          {"min_visible_points", score.min_visible_points},
          {"truth_margin", truth_margin},
          {"robot_sample_spacing", robot_sample_spacing}};
}

SyntheticScene SimulationTruthScene(const Simulator& sim) {
  SyntheticScene truth;
  truth.floor_z = sim.scene().floor_z;
  // The table: AddTable's slab turned to the simulator's pose (legs are kOther truth either way).
  const ObjectTruth table = sim.Table();
  truth.AddTable(table.X_WO.translation(), table.size, sim.scene().table.leg_height);
  truth.shapes.front().X_WS = table.X_WO;
  truth.table_normal = table.X_WO.linear().col(2);
  truth.table_top_point = table.X_WO * Vector3(0, 0, table.size.z() / 2);
  for (const ObjectTruth& o : sim.Objects()) {
    if (o.shape == ObjectShape::kCylinder)
      truth.AddCylinder(o.name, o.size.x(), o.size.z(), o.X_WO);
    else
      truth.AddBox(o.name, o.size, o.X_WO);
  }
  // The robot MuJoCo renders: the true model's collision shapes at the encoder positions.
  truth.AddRobot(sim.true_robot(), sim.JointPositions());
  return truth;
}

int CountObstaclesOnRobot(const std::vector<Obstacle>& obstacles, const SyntheticScene& truth, double spacing) {
  if (!(spacing > 0)) Throw("CountObstaclesOnRobot: spacing = {} m must be > 0", spacing);
  int count = 0;
  for (const Obstacle& o : obstacles) {
    const OrientedBox box = ToBox(o);
    for (const SyntheticShape& s : truth.shapes)
      if (s.truth == SegmentationGroundTruth::kRobot && ShapeReachesIntoBox(s, box, spacing)) {
        ++count;
        break;
      }
  }
  return count;
}

std::optional<VectorX> ArmOverTablePositions(const Simulator& sim) {
  const Scene& scene = sim.scene();
  return SolveGoal(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip, scene.goal_X_WC,
                   sim.JointPositions());
}

nlohmann::json PerceptionSimulationResult::CalibrationJson() const {
  if (!calibration) return nullptr;
  nlohmann::json j = calibration->ToJson();
  const auto error = [&](const Pose& X, const char* mm, const char* deg) {
    j[mm] = scored ? nlohmann::json(1e3 * PositionError(X, X_WC_true)) : nlohmann::json(nullptr);
    j[deg] = scored ? nlohmann::json(OrientationError(X, X_WC_true) * 180.0 / M_PI) : nlohmann::json(nullptr);
  };
  error(X_WC_reported, "error_before_mm", "error_before_deg");
  error(X_WC_used, "error_after_mm", "error_after_deg");
  return j;
}

nlohmann::json PerceptionSimulationResult::MetricsJson() const {
  nlohmann::json m = metrics.ToJson();
  if (!scored)
    for (auto& [key, value] : m.items()) value = nullptr;
  m["obstacles_on_robot"] = scored ? nlohmann::json(obstacles_on_robot) : nlohmann::json(nullptr);
  m["arm_points_reached"] = scored ? nlohmann::json(arm_points_reached) : nlohmann::json(nullptr);
  m["objects_detected"] = segmentation.objects.size();
  m["time_ms"]["render"] = render_ms;
  m["camera_pose_reported"] = ToJson(X_WC_reported);
  m["camera_pose_true"] = scored ? ToJson(X_WC_true) : nlohmann::json(nullptr);
  m["scoring"] = options.ToJson();
  return m;
}

PedestalFrame CapturePedestalFrame(Simulator& sim) {
  PedestalFrame f;
  const auto t0 = Clock::now();
  RgbdImage image = sim.RenderRgbd(SimCamera::kDepth);
  f.capture_ms = MsSince(t0);
  f.rgb = std::move(image.rgb);
  f.depth = std::move(image.depth);
  f.intrinsics = sim.Intrinsics(SimCamera::kDepth);
  f.X_WC_reported = sim.ReportedCameraPose(SimCamera::kDepth);
  f.q = sim.JointPositions();
  f.truth = PedestalTruth{sim.TrueCameraPose(SimCamera::kDepth), SimulationTruthScene(sim)};
  return f;
}

PerceptionSimulationResult SegmentPedestalFrame(PedestalFrame frame, Segmenter& segmenter, const RobotModel& model,
                                                const PerceptionSimulationOptions& options) {
  options.Validate();
  PerceptionSimulationResult r;
  r.options = options;
  r.image.rgb = std::move(frame.rgb);
  r.image.depth = std::move(frame.depth);
  r.render_ms = frame.capture_ms;
  r.intrinsics = frame.intrinsics;
  r.X_WC_reported = frame.X_WC_reported;
  r.X_WC_true = frame.truth ? frame.truth->X_WC : frame.X_WC_reported;
  r.q = std::move(frame.q);

  // Segment with what the robot knows: the reported pose (or its self-calibrated correction), the
  // nominal model, the encoders.
  const bool from_depth = !r.image.depth.empty();
  r.X_WC_used = r.X_WC_reported;
  if (segmenter.params().self_calibrate_camera && from_depth && IsValidPose(r.X_WC_reported)) {
    // A first segmentation with the believed pose finds the table and the floor, which are left out.
    const SegmentationResult believed = segmenter.SegmentDepth(r.image.depth, r.intrinsics, r.X_WC_reported);
    const std::vector<std::uint8_t> usable =
        RegistrationMask(segmenter.cloud(), believed, 2 * segmenter.params().plane.distance_threshold,
                         segmenter.params().camera_calibration.floor);
    r.calibration = CalibrateCameraFromRobot(r.image.depth, r.intrinsics, r.X_WC_reported, model, r.q,
                                             segmenter.params().camera_calibration, &usable);
    r.X_WC_used = r.calibration->X_WC;
  }
  const std::size_t pixels = from_depth ? r.image.depth.data.size() : frame.cloud_C.size();
  if (from_depth) {
    r.segmentation = segmenter.SegmentDepth(r.image.depth, r.intrinsics, r.X_WC_used, &model, &r.q);
    r.cloud = segmenter.cloud();
  } else if (IsValidPose(r.X_WC_reported)) {
    r.cloud = TransformCloud(frame.cloud_C, r.X_WC_reported);
    r.segmentation = segmenter.Segment(r.cloud, model, r.q);
  } else {
    r.segmentation = segmenter.SegmentDepth(ImageF(r.intrinsics.width, r.intrinsics.height, 1), r.intrinsics,
                                            r.X_WC_reported, &model, &r.q);
  }
  if (r.cloud.size() != pixels) {
    // SegmentDepth keeps no cloud for an invalid pose: an all-NaN cloud of the right size.
    r.cloud = PointCloud{};
    r.cloud.width = from_depth ? r.image.depth.width : frame.cloud_C.width;
    r.cloud.height = from_depth ? r.image.depth.height : frame.cloud_C.height;
    r.cloud.points.assign(pixels, Eigen::Vector3f::Constant(std::nanf("")));
  }
  if (from_depth || frame.cloud_C.rgb.empty())
    AttachRgb(r.image.rgb, &r.cloud);
  else
    r.cloud.rgb = frame.cloud_C.rgb;
  if (!frame.truth) {
    r.scored = false;
    return r;
  }

  // Ground truth of the same pixels, back-projected with the TRUE pose (a calibration error moves the
  // reported cloud, not the things seen); the boxes are scored against where the points really are.
  r.truth_scene = std::move(frame.truth->scene);
  r.cloud_true = from_depth ? PointCloudFromDepth(r.image.depth, r.intrinsics, r.X_WC_true)
                            : TransformCloud(frame.cloud_C, r.X_WC_true);
  r.truth = GroundTruthForCloud(r.truth_scene, r.cloud_true, options.truth_margin);
  r.metrics = ScoreSegmentation(r.cloud_true, r.segmentation, r.truth, options.score);
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    const PointLabel l = r.segmentation.labels[i];
    r.arm_points_reached += r.truth.point_truth[i] == SegmentationGroundTruth::kRobot && l != PointLabel::kInvalid &&
                            l != PointLabel::kCropped && l != PointLabel::kBelowTable;
  }
  r.obstacles_on_robot = CountObstaclesOnRobot(r.segmentation.obstacles, r.truth_scene, options.robot_sample_spacing);
  return r;
}

PerceptionSimulationResult SegmentInSimulation(Simulator& sim, Segmenter& segmenter,
                                               const PerceptionSimulationOptions& options) {
  options.Validate();
  return SegmentPedestalFrame(CapturePedestalFrame(sim), segmenter, sim.nominal_robot(), options);
}

}  // namespace vsrrt
