#include "vsrrt/pipeline/faults.h"

#include <cmath>

#include <gtest/gtest.h>

#include "vsrrt/common/test/expect_error.h"

namespace vsrrt {
namespace {

TEST(FaultParamsTest, NoneByDefaultAndReadFromYaml) {
  const FaultParams none = FaultParams::FromYaml(YAML::Load("{}"), "f.yaml: faults");
  EXPECT_EQ(none.ToJson(), FaultParams{}.ToJson());
  const FaultParams f = FaultParams::FromYaml(
      YAML::Load("{pedestal_camera_pose_error: [0.01, 0, 0, 0, 0, 2], depth_noise_scale: 3, stuck_joint: j2,"
                 " wrist_image_frozen_after: 5, unreachable_goal: true}"),
      "f.yaml: faults");
  EXPECT_DOUBLE_EQ(f.pedestal_camera_pose_error[0], 0.01);
  EXPECT_DOUBLE_EQ(f.pedestal_camera_pose_error[5], 2);
  EXPECT_DOUBLE_EQ(f.depth_noise_scale, 3);
  EXPECT_EQ(f.stuck_joint, "j2");
  EXPECT_EQ(f.wrist_image_frozen_after, 5);
  EXPECT_TRUE(f.unreachable_goal);
  EXPECT_EQ(FaultParams::FromYaml(YAML::Load(f.ToJson().dump()), "again").ToJson(), f.ToJson());
}

TEST(FaultParamsTest, BadFieldsAreNamed) {
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{depth_nosie_scale: 3}"), "f.yaml: faults"),
                    "unknown field 'depth_nosie_scale'");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{pedestal_camera_pose_error: [0.01, 0]}"), "f.yaml: faults"),
                    "'pedestal_camera_pose_error' has 2 numbers, expected 6");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{depth_dropout: 1.5}"), "f.yaml: faults"),
                    "faults.depth_dropout = 1.5 must be in [0, 1)");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{actuator_lag_s: [1]}"), "f.yaml: faults"),
                    "f.yaml: faults: field 'actuator_lag_s' has an invalid value");
}

TEST(FaultParamsTest, SceneFaultsChangeTheSceneOnly) {
  Scene scene;
  scene.goal_X_WC = MakePose({0.5, 0.1, 0.2});
  FaultParams f;
  f.pedestal_camera_pose_error = {0.02, 0, 0, 0, 0, 90};
  f.depth_noise_scale = 10;
  f.unreachable_goal = true;
  const double sigma = scene.depth_camera.noise.sigma_base;
  ApplySceneFaults(f, &scene);
  EXPECT_TRUE(scene.depth_camera.noise.enabled);
  EXPECT_DOUBLE_EQ(scene.depth_camera.noise.sigma_base, 10 * sigma);
  EXPECT_NEAR(scene.depth_camera.calibration_error.translation().x(), 0.02, 1e-15);
  EXPECT_NEAR(scene.depth_camera.calibration_error.linear()(1, 0), 1.0, 1e-12);  // 90 deg about z
  EXPECT_NEAR(scene.goal_X_WC.translation().z(), 2.2, 1e-12);
  const CameraIntrinsics truth;
  f.wrist_intrinsics_error = 0.05;
  EXPECT_DOUBLE_EQ(BelievedWristIntrinsics(f, truth).fx, 1.05 * truth.fx);
  EXPECT_DOUBLE_EQ(BelievedWristIntrinsics(f, truth).cx, truth.cx);
}

TEST(FaultParamsTest, StepVelocityRatio) {
  // 0.01 rad in 0.1 s at 0.5 rad/s is 0.2 of the limit; 0.1 rad is twice it; a joint without a limit counts not.
  EXPECT_DOUBLE_EQ(StepVelocityRatio(Eigen::Vector3d(0.01, -0.1, 5), Eigen::Vector3d(0.5, 0.5, 0), 0.1), 2.0);
  EXPECT_DOUBLE_EQ(StepVelocityRatio(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0.5, 0.5, 0.5), 0.1), 0.2);
}

}  // namespace
}  // namespace vsrrt
