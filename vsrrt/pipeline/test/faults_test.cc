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

// Issue 15 (b)'s errors "up to 3 cm / 3 deg" over many seeds: one error per seed, of exactly the given
// lengths, in directions that differ from seed to seed and repeat for the same seed.
TEST(FaultParamsTest, TheDrawnPedestalPoseErrorHasTheGivenSizeAndDependsOnTheSeedOnly) {
  const FaultParams f = FaultParams::FromYaml(YAML::Load("{pedestal_camera_pose_error_random: [0.03, 3]}"), "f.yaml");
  EXPECT_DOUBLE_EQ(f.pedestal_camera_pose_error_random[0], 0.03);
  Vector3 mean_direction = Vector3::Zero();
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Scene scene;
    scene.seed = seed;
    ApplySceneFaults(f, &scene);
    const Pose& E = scene.depth_camera.calibration_error;
    EXPECT_NEAR(E.translation().norm(), 0.03, 1e-12) << seed;
    EXPECT_NEAR(Eigen::AngleAxisd(E.linear()).angle(), 3 * M_PI / 180, 1e-12) << seed;
    EXPECT_TRUE(E.isApprox(PedestalPoseErrorForSeed(0.03, 3, seed)));
    mean_direction += E.translation() / 0.03 / 200;
  }
  EXPECT_FALSE(PedestalPoseErrorForSeed(0.03, 3, 1).isApprox(PedestalPoseErrorForSeed(0.03, 3, 2)));
  EXPECT_LT(mean_direction.norm(), 0.2) << "directions spread over the sphere";
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{pedestal_camera_pose_error_random: [0.03]}"), "f.yaml"),
                    "'pedestal_camera_pose_error_random' has 1 numbers, expected 2");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{pedestal_camera_pose_error_random: [-1, 3]}"), "f.yaml"),
                    "must be >= 0");
}

TEST(FaultParamsTest, TheWristFaultsOfIssue15AndTheirSceneParts) {
  const FaultParams f = FaultParams::FromYaml(
      YAML::Load("{wrist_occluder: {start_s: 0.5, duration_s: 1.0, coverage: 0.5}, texture_less_target: true,"
                 " depth_frames_dropped: 2}"),
      "f.yaml: faults");
  EXPECT_TRUE(f.wrist_occluder.enabled());
  EXPECT_DOUBLE_EQ(f.wrist_occluder.coverage, 0.5);
  EXPECT_DOUBLE_EQ(f.wrist_occluder.distance_m, 0.1);
  EXPECT_EQ(f.depth_frames_dropped, 2);
  EXPECT_EQ(FaultParams::FromYaml(YAML::Load(f.ToJson().dump()), "again").ToJson(), f.ToJson());
  EXPECT_FALSE(FaultParams{}.wrist_occluder.enabled());
  EXPECT_FALSE(FaultParams::FromYaml(YAML::Load(FaultParams{}.ToJson().dump()), "none").wrist_occluder.enabled());
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{wrist_occluder: {start_s: 0, coverage: 2}}"), "f.yaml: faults"),
                    "faults.wrist_occluder.coverage = 2 must be in (0, 1]");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{wrist_occluder: {start_s: 0, duration_s: 0.1}}"), "f.yaml: faults"),
                    "faults.wrist_occluder.duration_s = 0.1 must be >= 2 x transit_s");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{wrist_occluder: {strat_s: 0}}"), "f.yaml: faults"),
                    "unknown field 'strat_s'");
  EXPECT_THROW_WITH(FaultParams::FromYaml(YAML::Load("{depth_frames_dropped: -1}"), "f.yaml: faults"),
                    "faults.depth_frames_dropped = -1 must be >= 0");

  // The scene: the target painted flat (only it), the occluder added; none of it without the faults.
  Scene scene;
  scene.objects.resize(2);
  scene.objects[0].name = "target";
  scene.objects[1].name = "other";
  scene.target = "target";
  Scene untouched = scene;
  ApplySceneFaults(FaultParams{}, &untouched);
  EXPECT_FALSE(untouched.occluder.enabled);
  EXPECT_FALSE(untouched.objects[0].flat_colour);
  ApplySceneFaults(f, &scene);
  EXPECT_TRUE(scene.objects[0].flat_colour);
  EXPECT_FALSE(scene.objects[1].flat_colour);
  EXPECT_TRUE(scene.occluder.enabled);
  scene.target = "gone";
  EXPECT_THROW_WITH(ApplySceneFaults(f, &scene), "faults.texture_less_target: the scene has no target object ('gone')");
}

TEST(FaultParamsTest, TheOccluderSlidesInAcrossTheGoalViewAndOut) {
  WristOccluderFault o;
  o.start_s = 1.0;
  o.duration_s = 1.0;
  o.transit_s = 0.2;
  o.distance_m = 0.1;
  CameraIntrinsics k;  // 640 x 400, centred
  k.width = 640, k.height = 400, k.fx = k.fy = 400, k.cx = 320, k.cy = 200;
  const Pose X_WG = MakePose({0.5, 0.1, 0.4}, Vector3(180, 0, 0) * (M_PI / 180));
  const Vector3 size = OccluderSize(o, k);
  EXPECT_NEAR(size.x(), 2.8 * 0.08, 1e-12);  // half view at 0.1 m: 0.08 m wide, 0.05 m high
  EXPECT_NEAR(size.y(), 3.2 * 0.05, 1e-12);
  EXPECT_FALSE(OccluderPoseAt(o, X_WG, k, 0.99)) << "parked before it starts";
  EXPECT_FALSE(OccluderPoseAt(o, X_WG, k, 2.01)) << "parked after it left";
  // In the goal camera's frame: on its optical axis at 0.1 m, its leading edge (x + size/2) moving.
  const auto edge_at = [&](double t) {
    const Pose X_GO = X_WG.inverse() * *OccluderPoseAt(o, X_WG, k, t);
    EXPECT_NEAR(X_GO.translation().z(), 0.1, 1e-12);
    EXPECT_NEAR(X_GO.translation().y(), 0.0, 1e-12);
    EXPECT_LT((X_GO.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    return X_GO.translation().x() + size.x() / 2;
  };
  EXPECT_NEAR(edge_at(1.0), -1.3 * 0.08, 1e-12);  // just outside the view's left side
  EXPECT_NEAR(edge_at(1.1), 0.0, 1e-12);          // half way in: half the view covered
  EXPECT_NEAR(edge_at(1.5), 1.3 * 0.08, 1e-12);   // past the right side: all of it covered
  EXPECT_LT(edge_at(1.5) - size.x(), -0.08) << "its trailing edge is past the left side then";
  EXPECT_NEAR(edge_at(1.9), 0.0, 1e-12);          // sliding out
  o.coverage = 0.5;
  EXPECT_NEAR(edge_at(1.5), 0.0, 1e-12);          // half the view at most
}

TEST(FaultParamsTest, StepVelocityRatio) {
  // 0.01 rad in 0.1 s at 0.5 rad/s is 0.2 of the limit; 0.1 rad is twice it; a joint without a limit counts not.
  EXPECT_DOUBLE_EQ(StepVelocityRatio(Eigen::Vector3d(0.01, -0.1, 5), Eigen::Vector3d(0.5, 0.5, 0), 0.1), 2.0);
  EXPECT_DOUBLE_EQ(StepVelocityRatio(Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0.5, 0.5, 0.5), 0.1), 0.2);
}

}  // namespace
}  // namespace vsrrt
