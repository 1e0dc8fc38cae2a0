#include "vsrrt/perception/camera_self_calibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/perception/segmenter.h"
#include "vsrrt/perception/synthetic_scene.h"
#include "vsrrt/perception/test/test_robot.h"

namespace vsrrt {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Kinect-like depth noise and dropout on a synthetic camera.
void AddKinectLikeNoise(SyntheticCamera* camera) {
  camera->sigma_base = 0.0005;
  camera->sigma_quadratic = 0.0015;
  camera->dropout = 0.01;
}

// The tabletop with Baxter reaching over it, seen by the (noisy) pedestal camera at its TRUE pose.
struct RobotView {
  const RobotModel& model = test::Baxter();
  VectorX q = test::ReachingOverTable(model);
  SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  SyntheticFrame frame;
  explicit RobotView(bool with_robot = true) {
    AddKinectLikeNoise(&camera);
    SyntheticScene scene = SyntheticScene::DefaultTabletop();
    if (with_robot) scene.AddRobot(model, q);
    frame = RenderSynthetic(scene, camera);
  }
};

// The believed pose X_WC_true * X_error, as the simulator's calibration_error (and issue 11's fault).
Pose Believed(const Pose& X_WC_true, const Vector3& t_mm, const Vector3& r_deg) {
  return X_WC_true * MakePose(1e-3 * t_mm, kDegToRad * r_deg);
}

TEST(CameraSelfCalibration, RecoversPoseErrorsUpTo3cmAnd3degFromTheRobotsOwnPoints) {
  const RobotView view;
  const Pose& X_true = view.camera.X_WC;
  const std::vector<std::pair<Vector3, Vector3>> errors = {
      {{0, 0, 0}, {0, 0, 0}},    {{5, 0, 0}, {0, 0, 0}},   {{30, 0, 0}, {0, 0, 0}},   {{0, -30, 0}, {0, 0, 0}}, {{0, 0, 30}, {0, 0, 0}},
      {{0, 0, 0}, {0, -3, 0}},   {{0, 0, 0}, {0, 0, 3}},   {{20, -20, 10}, {2, -2, 1}}, {{-17, 17, -17}, {-1.7, 1.7, -1.7}}};
  for (const auto& [t, rot] : errors) {
    const Pose X_believed = Believed(X_true, t, rot);
    // As the mission does: the table and the floor found with the believed pose are left out.
    Segmenter segmenter;
    const SegmentationResult believed = segmenter.SegmentDepth(view.frame.depth, view.camera.intrinsics, X_believed);
    const std::vector<std::uint8_t> usable = RegistrationMask(segmenter.cloud(), believed, 0.02);
    const CameraCalibrationResult r = CalibrateCameraFromRobot(view.frame.depth, view.camera.intrinsics, X_believed,
                                                               view.model, view.q, {}, &usable);
    const std::string what = fmt::format("error [{}, {}, {}] mm, [{}, {}, {}] deg", t.x(), t.y(), t.z(), rot.x(), rot.y(), rot.z());
    EXPECT_TRUE(r.ok()) << what << ": " << r.message;
    EXPECT_LT(1e3 * PositionError(r.X_WC, X_true), 3.0) << what;
    EXPECT_LT(OrientationError(r.X_WC, X_true) / kDegToRad, 0.3) << what;
    EXPECT_GT(r.correspondences, 1000) << what;
    // The correction is what it takes from the believed pose to the true one.
    EXPECT_LT(1e3 * PositionError(r.correction * X_believed, r.X_WC), 1e-6);
  }
  // No error: no correction (within the accuracy).
  const CameraCalibrationResult none =
      CalibrateCameraFromRobot(view.frame.depth, view.camera.intrinsics, X_true, view.model, view.q);
  ASSERT_TRUE(none.ok()) << none.message;
  EXPECT_LT(1e3 * none.correction.translation().norm(), 3.0);
  EXPECT_EQ(none.ToJson()["status"], "ok");
}

// 3 deg about the camera's x axis (the view tilted, points moved ~8 cm up or down the image). It was
// refused until 2026-12-24: the runaway limit measured the correction's translation, which for a turn about
// the camera's centre expressed about the world's origin is ~10 cm; the limit is now on how far the camera
// itself moves. A limit tighter than the error still refuses it, keeping the believed pose.
TEST(CameraSelfCalibration, RecoversThreeDegreesAboutTheCameraXAxis) {
  const RobotView view;
  const Pose X_believed = Believed(view.camera.X_WC, Vector3::Zero(), Vector3(3, 0, 0));
  Segmenter segmenter;
  const SegmentationResult believed = segmenter.SegmentDepth(view.frame.depth, view.camera.intrinsics, X_believed);
  const std::vector<std::uint8_t> usable = RegistrationMask(segmenter.cloud(), believed, 0.02);
  const CameraCalibrationResult r =
      CalibrateCameraFromRobot(view.frame.depth, view.camera.intrinsics, X_believed, view.model, view.q, {}, &usable);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(1e3 * PositionError(r.X_WC, view.camera.X_WC), 3.0);
  EXPECT_LT(OrientationError(r.X_WC, view.camera.X_WC) / kDegToRad, 0.3);
  EXPECT_GT(r.correction.translation().norm(), 0.05) << "the correction about the world's origin is large";
  CameraSelfCalibrationParams tight;
  tight.max_rotation_deg = 1;
  const CameraCalibrationResult refused =
      CalibrateCameraFromRobot(view.frame.depth, view.camera.intrinsics, X_believed, view.model, view.q, tight, &usable);
  EXPECT_EQ(refused.status, CameraCalibrationStatus::kRejected);
  EXPECT_TRUE(refused.X_WC.isApprox(X_believed));
  EXPECT_NE(refused.message.find("turned"), std::string::npos) << refused.message;
}

// The mission's view (scenes/tabletop.yaml's pedestal camera, Baxter at its untucked start pose): the arms
// are out of view, the torso's lower part and the column are seen from the side above the floor. Without
// noise, as the mission renders depth by default; with it, Kinect-like as in the tests above.
struct StartPoseView {
  const RobotModel& model = test::Baxter();
  VectorX q = test::JointPositions(model, {{"left_s1", -0.55}, {"left_e1", 0.75}, {"left_w1", 1.26},
                                           {"right_s1", -0.55}, {"right_e1", 0.75}, {"right_w1", 1.26}});
  SyntheticCamera camera;
  SyntheticFrame frame;
  explicit StartPoseView(bool noisy = false, bool with_robot = true) {
    camera.X_WC = LookAtPose(Vector3(1.75, 0.0, 0.95), Vector3(0.80, 0.0, -0.19));
    if (noisy) {
      AddKinectLikeNoise(&camera);
      camera.seed = 2;
    }
    SyntheticScene scene = SyntheticScene::DefaultTabletop();
    if (with_robot) scene.AddRobot(model, q);
    frame = RenderSynthetic(scene, camera);
  }
  // The fixed links and the floor, as configs/robots/baxter.yaml sets them.
  static CameraSelfCalibrationParams FixedLinksAndFloor() {
    CameraSelfCalibrationParams p;
    p.links = {"torso", "pedestal"};
    p.floor = true;
    p.median_factor = 0;
    p.cloud_stride = 2;
    p.correspondence_distances = {0.15, 0.08, 0.04, 0.02};
    return p;
  }
  CameraCalibrationResult Calibrate(const Pose& X_believed, const CameraSelfCalibrationParams& p) const {
    Segmenter segmenter;
    const SegmentationResult believed = segmenter.SegmentDepth(frame.depth, camera.intrinsics, X_believed);
    const std::vector<std::uint8_t> usable = RegistrationMask(segmenter.cloud(), believed, 0.02, p.floor);
    return CalibrateCameraFromRobot(frame.depth, camera.intrinsics, X_believed, model, q, p, &usable);
  }
};

// Issue 15 (b) in the mission's view: the arms out of it, the fixed links (no kinematic error) and the
// floor under the pedestal's foot fix all six degrees of freedom, within 3 mm / 0.3 deg of the truth.
TEST(CameraSelfCalibration, RecoversTheMissionsErrorsFromTheFixedLinksAndTheFloor) {
  const StartPoseView view;
  const Pose& X_true = view.camera.X_WC;
  const std::vector<std::pair<Vector3, Vector3>> errors = {
      {{20, -20, 10}, {2, -2, 1}}, {{30, 0, 0}, {0, 0, 0}},  {{0, 30, 0}, {0, 0, 0}}, {{0, 0, -30}, {0, 0, 0}},
      {{0, 0, 0}, {3, 0, 0}},      {{0, 0, 0}, {0, -3, 0}}, {{0, 0, 0}, {0, 0, 3}}, {{-17, 17, -17}, {-1.7, 1.7, -1.7}}};
  for (const auto& [t, rot] : errors) {
    const CameraCalibrationResult r = view.Calibrate(Believed(X_true, t, rot), StartPoseView::FixedLinksAndFloor());
    const std::string what = fmt::format("error [{}, {}, {}] mm, [{}, {}, {}] deg", t.x(), t.y(), t.z(), rot.x(), rot.y(), rot.z());
    ASSERT_TRUE(r.ok()) << what << ": " << r.message;
    EXPECT_LT(1e3 * PositionError(r.X_WC, X_true), 3.0) << what;
    EXPECT_LT(OrientationError(r.X_WC, X_true) / kDegToRad, 0.3) << what;
    EXPECT_GT(r.link_correspondences, 300) << what;
    EXPECT_NEAR(r.floor_z, -0.93, 1e-9) << "the pedestal foot's bottom";
  }
}

// With Kinect-like noise (6 mm at 2 m) the turn about the column's axis is the weak direction: only the
// torso's faces, 0.19-0.36 m wide, resist it (the column and the floor are symmetric about it). Measured on
// noise seeds 1-3: 3.6-5.6 mm (the camera sliding sideways while turning 0.11-0.18 deg about the column), so
// the 3 mm is not met with noise; the turn stays within 0.3 deg, the position within 8 mm.
TEST(CameraSelfCalibration, WithDepthNoiseTheTurnAboutTheColumnIsTheWeakDirection) {
  const StartPoseView view(true);
  const Pose& X_true = view.camera.X_WC;
  const CameraCalibrationResult r = view.Calibrate(Believed(X_true, {20, -20, 10}, {2, -2, 1}), StartPoseView::FixedLinksAndFloor());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(1e3 * PositionError(r.X_WC, X_true), 8.0);
  EXPECT_LT(OrientationError(r.X_WC, X_true) / kDegToRad, 0.3);
}

// Without the floor the same links cannot fix the height (every normal of a column and of a torso seen
// from the side is horizontal); with the floor but no link in view, x, y and yaw are free: refused.
TEST(CameraSelfCalibration, TheFloorFixesTheHeightAndIsNotEnoughAlone) {
  const StartPoseView view;
  const Pose& X_true = view.camera.X_WC;
  const Vector3 up_C = X_true.linear().transpose() * Vector3(0, 0, 0.03);  // 3 cm up in the world
  const Pose X_believed = X_true * MakePose(up_C);
  CameraSelfCalibrationParams links_only = StartPoseView::FixedLinksAndFloor();
  links_only.floor = false;
  const CameraCalibrationResult no_floor = view.Calibrate(X_believed, links_only);
  EXPECT_EQ(no_floor.status, CameraCalibrationStatus::kRejected) << "the height is not observable";
  EXPECT_LT(no_floor.conditioning, 1e-6);
  EXPECT_NE(no_floor.message.find("do not fix the pose"), std::string::npos) << no_floor.message;
  const CameraCalibrationResult with_floor = view.Calibrate(X_believed, StartPoseView::FixedLinksAndFloor());
  ASSERT_TRUE(with_floor.ok()) << with_floor.message;
  EXPECT_GT(with_floor.conditioning, 1e-5);
  EXPECT_LT(1e3 * PositionError(with_floor.X_WC, X_true), 3.0);

  // The robot not rendered: the floor is seen, the links are not.
  const StartPoseView no_robot(false, false);
  const CameraCalibrationResult refused =
      no_robot.Calibrate(Believed(X_true, {20, -20, 10}, {2, -2, 1}), StartPoseView::FixedLinksAndFloor());
  EXPECT_NE(refused.status, CameraCalibrationStatus::kOk);
  EXPECT_TRUE(refused.X_WC.isApprox(Believed(X_true, {20, -20, 10}, {2, -2, 1})));
  EXPECT_EQ(refused.link_correspondences, 0);
  EXPECT_GT(refused.floor_points, 1000);
  EXPECT_GT(refused.cloud_points, 1000) << "the floor's points";
  EXPECT_EQ(refused.status, CameraCalibrationStatus::kTooFewPoints) << refused.message;
  EXPECT_NE(refused.message.find("more near the floor"), std::string::npos) << refused.message;
}

TEST(CameraSelfCalibration, RefusesWithoutTheRobotInViewAndNamesBadInput) {
  const RobotView empty(false);
  // Nothing seen (every pixel without a return): too few points, the believed pose kept.
  ImageF nothing(empty.camera.intrinsics.width, empty.camera.intrinsics.height, 1);
  for (float& z : nothing.data) z = std::nanf("");
  const CameraCalibrationResult r =
      CalibrateCameraFromRobot(nothing, empty.camera.intrinsics, empty.camera.X_WC, empty.model, empty.q);
  EXPECT_EQ(r.status, CameraCalibrationStatus::kTooFewPoints);
  EXPECT_TRUE(r.X_WC.isApprox(empty.camera.X_WC));
  EXPECT_TRUE(r.correction.isApprox(Pose::Identity()));
  CameraSelfCalibrationParams p;
  p.links = {"no_such_link"};
  try {
    CalibrateCameraFromRobot(empty.frame.depth, empty.camera.intrinsics, empty.camera.X_WC, empty.model, empty.q, p);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CameraSelfCalibrationParams::FromYaml(YAML::Load("{cloud_stride: 0}"), "cfg.yaml"), Error);
  EXPECT_THROW(CameraSelfCalibrationParams::FromYaml(YAML::Load("{strides: 2}"), "cfg.yaml"), Error);
  EXPECT_THROW(CameraSelfCalibrationParams::FromYaml(YAML::Load("{median_factor: -1}"), "cfg.yaml"), Error);
  EXPECT_THROW(CameraSelfCalibrationParams::FromYaml(YAML::Load("{floor_spacing: 0}"), "cfg.yaml"), Error);
  const CameraSelfCalibrationParams read =
      CameraSelfCalibrationParams::FromYaml(YAML::Load("{floor: true, floor_spacing: 0.03, median_factor: 0}"), "cfg.yaml");
  EXPECT_TRUE(read.floor);
  EXPECT_DOUBLE_EQ(read.floor_spacing, 0.03);
  EXPECT_EQ(read.median_factor, 0);
  EXPECT_EQ(CameraSelfCalibrationParams::FromYaml(YAML::Load(read.ToJson().dump()), "again").ToJson(), read.ToJson());
}

}  // namespace
}  // namespace vsrrt
