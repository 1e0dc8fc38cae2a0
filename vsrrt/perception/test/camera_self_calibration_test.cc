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

// The tabletop with Baxter reaching over it, seen by the (noisy) pedestal camera at its TRUE pose.
struct RobotView {
  const RobotModel& model = test::Baxter();
  VectorX q = test::ReachingOverTable(model);
  SyntheticCamera camera = SyntheticCamera::DefaultPedestal();
  SyntheticFrame frame;
  explicit RobotView(bool with_robot = true) {
    camera.sigma_base = 0.0005;
    camera.sigma_quadratic = 0.0015;
    camera.dropout = 0.01;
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
}

}  // namespace
}  // namespace vsrrt
