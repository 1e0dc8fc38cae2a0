#pragma once
// Hand-made depth frames with known answers: a ray-cast pinhole camera over boxes, cylinders and
// spheres (the table, its legs, objects, the robot's collision shapes), with per-pixel ground truth.
// For tests and benchmarks until (and besides) simulated frames.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/segmentation_metrics.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// A primitive in the world with the ground-truth code of its pixels (an object index, or one of
/// SegmentationGroundTruth::kOther / kTable / kRobot). Conventions of vsrrt::Shape: box full extents;
/// cylinder (radius, length) along its z; sphere (radius).
struct SyntheticShape {
  ShapeType type = ShapeType::kBox;
  Vector3 size = Vector3::Zero();
  Pose X_WS = Pose::Identity();
  int truth = SegmentationGroundTruth::kOther;
};

/// A scene of primitives and its true objects.
struct SyntheticScene {
  std::vector<SyntheticShape> shapes;
  std::vector<GroundTruthObject> objects;   ///< objects[k] is drawn by the shapes with truth == k.
  Vector3 table_normal = Vector3::UnitZ();
  Vector3 table_top_point = Vector3::Zero();  ///< Centre of the table top [m].
  std::optional<double> floor_z;               ///< An infinite floor at this height (truth kOther).

  /// A table top slab (centre of the slab, full size) on four legs of `leg_height`.
  void AddTable(const Vector3& slab_centre, const Vector3& slab_size, double leg_height);
  /// A box object of full extents `size` centred at X_WO; returns its object index.
  int AddBox(const std::string& name, const Vector3& size, const Pose& X_WO);
  /// An upright cylinder object centred at X_WO (axis = its z); returns its object index.
  int AddCylinder(const std::string& name, double diameter, double height, const Pose& X_WO);
  /// Every collision shape of `model` at joint positions `q` (truth kRobot).
  /// @throws vsrrt::Error when q.size() differs from the model's movable joints.
  void AddRobot(const RobotModel& model, const VectorX& q);

  /// scenes/tabletop.yaml's table and five objects (cereal box, target box, can, tall can, book),
  /// floor at -0.93 m; no robot.
  static SyntheticScene DefaultTabletop();
};

/// A pinhole depth camera with Kinect-like noise sigma(z) = sigma_base + sigma_quadratic z^2 [m].
struct SyntheticCamera {
  CameraIntrinsics intrinsics = CameraIntrinsics::FromHorizontalFov(640, 480, 58.0 * M_PI / 180.0);
  Pose X_WC = Pose::Identity();   ///< Optical frame (x right, y down, z forward) in world.
  double z_far = 4.0;             ///< Nothing beyond this [m] (NaN).
  double sigma_base = 0, sigma_quadratic = 0;  ///< [m], [1/m]
  double dropout = 0;             ///< Fraction of pixels set to NaN.
  std::uint64_t seed = 0;
  /// An oblique pedestal view of the default tabletop: at (1.85, 0, 0.55) looking at (0.75, 0.05, -0.19),
  /// lower than scenes/tabletop.yaml's camera (1.75, 0, 0.95), so objects hide each other more (the can).
  static SyntheticCamera DefaultPedestal();
};

/// A rendered frame: metric depth [m] (NaN = nothing) and the ground truth of its pixels.
struct SyntheticFrame {
  ImageF depth;
  SegmentationGroundTruth truth;  ///< objects, point_truth per pixel, table normal and top point.
};

/// Ray-casts the scene.
SyntheticFrame RenderSynthetic(const SyntheticScene& scene, const SyntheticCamera& camera);

/// Ground truth for any world-frame cloud of the scene (e.g. a simulator's depth image): each finite
/// point takes the truth code of the shape whose surface is nearest (signed distance), when within
/// `margin` [m] of it (else kOther); table points whose nearest slab face is not its top are kOther
/// (edges). Objects, table normal and top point are copied from the scene. Build the scene from the
/// simulator's truth (AddTable, AddBox, AddCylinder, AddRobot with the TRUE robot) to score it.
SegmentationGroundTruth GroundTruthForCloud(const SyntheticScene& scene, const PointCloud& cloud_W,
                                            double margin = 0.005);

/// Signed distance [m] from p_W to the surface of a shape (negative inside).
double SignedDistance(const SyntheticShape& shape, const Vector3& p_W);

/// Pose of an optical frame at `eye` looking at `target` (x right, y down, with `up` up in the image).
Pose LookAtPose(const Vector3& eye, const Vector3& target, const Vector3& up = Vector3::UnitZ());

}  // namespace vsrrt
