#include "vsrrt/sim/simulator.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/expect_error.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/kinematic_error.h"
#include "vsrrt/sim/gl_context.h"

namespace vsrrt {
namespace {

// Optical-frame look-at: z towards the target, x right, y down (world z up).
Pose LookAt(const Vector3& eye, const Vector3& target) {
  const Vector3 z = (target - eye).normalized();
  const Vector3 x = z.cross(Vector3::UnitZ()).normalized();
  Pose X = Pose::Identity();
  X.linear() << x, z.cross(x), z;
  X.translation() = eye;
  return X;
}

// The ready pose: both arms raised away from the table, the right arm mirroring the left.
std::map<std::string, double> ReadyPose() {
  std::map<std::string, double> q;
  const std::map<std::string, double> left = {{"s0", 0.3}, {"s1", -0.6}, {"e0", 0.0}, {"e1", 1.2},
                                              {"w0", 0.0}, {"w1", 0.9},  {"w2", 0.0}};
  for (const auto& [j, v] : left) {
    q["left_" + j] = v;
    q["right_" + j] = (j == "s0" || j == "e0" || j == "w0" || j == "w2") ? -v : v;
  }
  return q;
}

// The tests' world: table centred at (0.75, 0, -0.21) (top at -0.19), a box and a can on it, the
// pedestal camera across the table looking at its centre.
Scene TestScene() {
  Scene s = DefaultSceneStructs();
  s.name = "sim_test";
  s.robot.initial_q = ReadyPose();
  s.table.X_WT = MakePose({0.75, 0, -0.21});
  s.table.size = {0.8, 1.4, 0.04};
  s.table.texture_seed = 1000;
  SceneObject box;
  box.name = "target_box";
  box.shape = ObjectShape::kBox;
  box.size = {0.12, 0.16, 0.08};
  box.X_WO = MakePose({0.65, 0.2, -0.19 + 0.04}, {0, 0, -0.26});
  box.texture_seed = 2;
  SceneObject can;
  can.name = "can";
  can.shape = ObjectShape::kCylinder;
  can.size = {0.08, 0.08, 0.16};
  can.X_WO = MakePose({0.6, -0.25, -0.19 + 0.08});
  can.texture_seed = 3;
  s.objects = {box, can};
  s.target = "target_box";
  s.depth_camera.X_WC = LookAt({1.6, 0.0, 0.45}, {0.75, 0.0, -0.19});
  return s;
}

// Left arm joints [rad] putting the NOMINAL wrist camera at X_WC (IK on the nominal chain).
VectorX ArmFor(const Simulator& sim, const Pose& X_WC) {
  const KinematicChain chain(sim.nominal_robot(), "base", "left_hand_camera");
  VectorX seed = chain.FromModelPositions(sim.JointPositions());
  const IkResult ik = SolveIk(chain, X_WC, seed);
  EXPECT_TRUE(ik.ok()) << to_string(ik.status);
  VectorX q = sim.JointPositions();
  for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = ik.q[i];
  return q;
}

// Position of a joint in q.
int Index(const Simulator& sim, const std::string& joint) {
  const auto it = std::find(sim.joint_names().begin(), sim.joint_names().end(), joint);
  EXPECT_NE(it, sim.joint_names().end()) << joint;
  return int(it - sim.joint_names().begin());
}

// Compares a depth image with mj_ray through the same pixels, skipping depth edges.
void ExpectDepthMatchesRays(Simulator& sim, SimCamera camera, int stride, int min_compared) {
  const ImageF depth = sim.RenderDepth(camera, false);
  const CameraIntrinsics& k = sim.Intrinsics(camera);
  ASSERT_EQ(depth.width, k.width);
  ASSERT_EQ(depth.height, k.height);
  const Pose X_WC = sim.TrueCameraPose(camera);
  const double z_far = sim.ClippingPlanes(camera).second;
  int compared = 0, hits = 0, worse = 0;
  double max_error = 0;
  for (int v = 2; v < k.height - 2; v += stride) {
    for (int u = 2; u < k.width - 2; u += stride) {
      // Skip pixels next to a depth discontinuity or a hole: which surface they show is a matter of sampling.
      bool edge = false;
      for (int dv = -2; dv <= 2 && !edge; ++dv) {
        for (int du = -2; du <= 2 && !edge; ++du) {
          const float a = depth.at(u, v), b = depth.at(u + du, v + dv);
          edge = std::isnan(a) != std::isnan(b) || std::abs(a - b) > 0.02f;
        }
      }
      if (edge) continue;
      const Eigen::Vector2d xy = k.PixelToNormalized(Eigen::Vector2d(u, v));
      const Vector3 ray_C(xy.x(), xy.y(), 1.0);
      const std::optional<RayHit> hit = sim.CastRay(X_WC.translation(), X_WC.rotation() * ray_C);
      const double z_ray = hit ? hit->distance / ray_C.norm() : std::nan("");
      const bool ray_sees = hit && z_ray <= z_far;
      ++compared;
      if (!ray_sees) {
        EXPECT_TRUE(std::isnan(depth.at(u, v))) << "pixel " << u << "," << v << " depth " << depth.at(u, v);
        continue;
      }
      ++hits;
      const double error = std::abs(depth.at(u, v) - z_ray);
      max_error = std::max(max_error, error);
      if (error > 1e-3) {
        ++worse;
        ADD_FAILURE() << to_string(camera) << " pixel " << u << "," << v << ": depth " << depth.at(u, v) << " m, ray "
                      << z_ray << " m on " << hit->geom;
        if (worse > 10) return;
      }
    }
  }
  EXPECT_GE(compared, min_compared);
  EXPECT_GE(hits, min_compared / 2);
  ::testing::Test::RecordProperty("max_depth_error_m_" + to_string(camera), std::to_string(max_error));
}

class SimulatorTest : public ::testing::Test {
 protected:
  SimulatorTest() : scene_(TestScene()) {}
  Scene scene_;
};

TEST_F(SimulatorTest, BuildsTheWorld) {
  Simulator sim(scene_);
  EXPECT_EQ(sim.num_joints(), sim.nominal_robot().num_movable());
  EXPECT_EQ(sim.joint_names(), sim.nominal_robot().movable_joint_names());
  EXPECT_DOUBLE_EQ(sim.timestep(), 0.002);
  const VectorX q = sim.JointPositions();
  const VectorX q_ready = sim.nominal_robot().PositionsFromMap(ReadyPose());
  EXPECT_LT((q - q_ready).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NE(sim.mjcf().find("<camera name=\"wrist\""), std::string::npos);
  // The ready pose touches nothing.
  EXPECT_TRUE(sim.CurrentRobotContacts().empty());
}

TEST_F(SimulatorTest, GroundTruthOfObjectsAndTable) {
  Simulator sim(scene_);
  const std::vector<ObjectTruth> objects = sim.Objects();
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "target_box");
  EXPECT_LT(PositionError(objects[0].X_WO, scene_.objects[0].X_WO), 1e-12);
  EXPECT_NEAR(objects[0].box_min_W.z(), -0.19, 1e-12);
  EXPECT_NEAR(objects[0].box_max_W.z(), -0.11, 1e-12);
  // A box turned by 0.26 rad about z: its x extent is 0.12 cos + 0.16 sin.
  EXPECT_NEAR(objects[0].box_max_W.x() - objects[0].box_min_W.x(), 0.12 * std::cos(0.26) + 0.16 * std::sin(0.26), 1e-12);
  EXPECT_NEAR(objects[1].box_max_W.x() - objects[1].box_min_W.x(), 0.08, 1e-12);
  EXPECT_NEAR(objects[1].box_max_W.z(), -0.03, 1e-12);
  const ObjectTruth table = sim.Table();
  EXPECT_NEAR(table.box_max_W.z(), -0.19, 1e-12);
  EXPECT_NEAR(table.box_max_W.y() - table.box_min_W.y(), 1.4, 1e-12);
}

TEST_F(SimulatorTest, TracksCommandsToUnderOneMilliradian) {
  Simulator sim(scene_);
  // At rest in the initial pose the servo holds it (gravity is compensated exactly).
  sim.Step(500);
  EXPECT_LT(sim.TrackingError(), 1e-3);
  EXPECT_LT(sim.TrackingError(), 1e-6);

  // A new configuration, then a step change on several joints.
  std::map<std::string, double> q = ReadyPose();
  q["left_s0"] = 0.6;
  q["left_s1"] = -0.9;
  q["left_e1"] = 1.4;
  q["left_w1"] = 0.4;
  q["right_w1"] = 0.5;
  const SettleResult first = sim.SettleAt(sim.nominal_robot().PositionsFromMap(q), 3.0);
  EXPECT_TRUE(first.settled);
  EXPECT_LT(first.max_error, 1e-3);
  VectorX step = sim.JointPositions();
  for (int i = 0; i < step.size(); i += 3) step[i] += 0.1;
  sim.CommandJointPositions(step);
  sim.Step(int(1.0 / sim.timestep()));
  EXPECT_LT(sim.TrackingError(), 1e-3);
  EXPECT_LT((sim.JointPositions() - step).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_TRUE(sim.collision_monitor().clean()) << sim.collision_monitor().Summary();
  // Commanding by name changes only the named joints.
  sim.CommandJointPositions(std::map<std::string, double>{{"left_w2", 0.25}});
  VectorX expected = step;
  expected[Index(sim, "left_w2")] = 0.25;
  EXPECT_EQ(sim.CommandedJointPositions(), expected);
}

// Actuator faults: the software's command stays what it said; the arm does not follow it as told.
TEST_F(SimulatorTest, ActuatorFaultsBiasLagAndStickTheArm) {
  Simulator sim(scene_);
  sim.Step(200);
  const VectorX q0 = sim.JointPositions();
  const int e1 = Index(sim, "left_e1"), w1 = Index(sim, "left_w1");
  EXPECT_THROW_WITH(sim.SetActuatorFaults({0, 0, "left_knee"}), "stuck joint 'left_knee'");
  EXPECT_THROW_WITH(sim.SetActuatorFaults({0, -1, ""}), "lag -1 s");

  // Bias: every joint settles 0.01 rad off its command; the command is reported unchanged.
  sim.SetActuatorFaults({0.01, 0, ""});
  sim.Step(int(1.0 / sim.timestep()));
  EXPECT_EQ(sim.CommandedJointPositions(), q0);
  EXPECT_NEAR(sim.JointPositions()[e1] - q0[e1], 0.01, 1e-3);

  // Stuck: left_w1 holds its target while the others follow a step of 0.2 rad.
  sim.SetActuatorFaults({0, 0, "left_w1"});
  VectorX q1 = q0;
  q1[e1] += 0.2;
  q1[w1] += 0.2;
  sim.CommandJointPositions(q1);
  sim.Step(int(1.0 / sim.timestep()));
  EXPECT_NEAR(sim.JointPositions()[e1], q1[e1], 1e-3);
  EXPECT_NEAR(sim.JointPositions()[w1], q0[w1] + 0.01, 2e-3);  // where the biased target left it

  // Lag: 0.5 s time constant: after 0.1 s the joint has covered less than a fifth of a new step
  // (1 - exp(-0.2) = 18 % of the target's path, the arm behind it); unlagged it would be most of the way.
  sim.SetActuatorFaults({0, 0.5, ""});
  VectorX q2 = q1;
  q2[e1] += 0.2;
  const double before = sim.JointPositions()[e1];
  sim.CommandJointPositions(q2);
  sim.Step(int(0.1 / sim.timestep()));
  EXPECT_LT(sim.JointPositions()[e1] - before, 0.2 * 0.19);
  sim.Step(int(4.0 / sim.timestep()));
  EXPECT_NEAR(sim.JointPositions()[e1], q2[e1], 2e-3);
}

TEST_F(SimulatorTest, RejectsBadCommands) {
  Simulator sim(scene_);
  EXPECT_THROW(sim.CommandJointPositions(VectorX::Zero(3)), Error);
  try {
    sim.CommandJointPositions(std::map<std::string, double>{{"left_e1", 3.1}});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'left_e1' = 3.1 rad is outside"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sim.CommandJointPositions(std::map<std::string, double>{{"left_knee", 0.0}}), Error);
  EXPECT_THROW(sim.ReportedCameraPose(SimCamera::kWrist), Error);
  EXPECT_THROW(ParseSimCamera("thermal"), Error);
  EXPECT_EQ(ParseSimCamera("pedestal"), SimCamera::kDepth);
  Scene bad = scene_;
  bad.wrist_camera.link = "left_elbow_camera";
  EXPECT_THROW(Simulator{bad}, Error);
  bad = scene_;
  bad.robot.initial_q["left_e1"] = -1.0;
  EXPECT_THROW(Simulator{bad}, Error);
}

TEST_F(SimulatorTest, TrueHandFollowsTheTrueModel) {
  Scene scene = scene_;
  scene.robot.kinematic_error = DefaultKinematicError();
  scene.robot.kinematic_error.enabled = true;
  Simulator sim(scene);
  const RobotModel& nominal = sim.nominal_robot();
  const KinematicChain nominal_chain(nominal, "base", "left_hand_camera");
  const KinematicChain true_chain(ApplyKinematicError(nominal, scene.robot.kinematic_error), "base", "left_hand_camera");
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    VectorX q = sim.JointPositions();
    const VectorX q_arm = nominal_chain.RandomPosition(rng);
    for (int i = 0; i < q_arm.size(); ++i) q[nominal_chain.movable_indices()[i]] = q_arm[i];
    sim.SetJointPositions(q);
    const Pose X_mujoco = sim.TrueCameraPose(SimCamera::kWrist);
    const Pose X_true = true_chain.ForwardKinematics(q_arm);
    const Pose X_nominal = nominal_chain.ForwardKinematics(q_arm);
    EXPECT_LT(PositionError(X_mujoco, X_true), 1e-6);
    EXPECT_LT(OrientationError(X_mujoco, X_true), 1e-6);
    EXPECT_LT(PositionError(sim.TrueEndEffectorPose(), X_true), 1e-6);
    // The error model moves the hand by centimetres (not zero, not metres).
    EXPECT_GT(PositionError(X_mujoco, X_nominal), 1e-3);
    EXPECT_LT(PositionError(X_mujoco, X_nominal), 0.1);
  }
}

TEST_F(SimulatorTest, WithoutErrorTheCameraIsWhereTheNominalModelSays) {
  Scene scene = scene_;
  scene.robot.kinematic_error.enabled = false;
  Simulator sim(scene);
  const KinematicChain chain(sim.nominal_robot(), "base", "left_hand_camera");
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 5; ++trial) {
    VectorX q = sim.JointPositions();
    const VectorX q_arm = chain.RandomPosition(rng);
    for (int i = 0; i < q_arm.size(); ++i) q[chain.movable_indices()[i]] = q_arm[i];
    sim.SetJointPositions(q);
    const Pose X = sim.TrueCameraPose(SimCamera::kWrist);
    EXPECT_LT(PositionError(X, chain.ForwardKinematics(q_arm)), 1e-6);
    EXPECT_LT(OrientationError(X, chain.ForwardKinematics(q_arm)), 1e-6);
  }
  // The pedestal camera sits where the scene puts it; perception gets it with the calibration error.
  EXPECT_LT(PositionError(sim.TrueCameraPose(SimCamera::kDepth), scene.depth_camera.X_WC), 1e-9);
  EXPECT_LT(OrientationError(sim.TrueCameraPose(SimCamera::kDepth), scene.depth_camera.X_WC), 1e-9);
}

TEST_F(SimulatorTest, ReportedPedestalPoseCarriesTheCalibrationError) {
  Scene scene = scene_;
  scene.depth_camera.calibration_error = MakePose({0.01, -0.005, 0.002}, {0.01, 0.0, -0.02});
  Simulator sim(scene);
  const Pose expected = scene.depth_camera.X_WC * scene.depth_camera.calibration_error;
  EXPECT_LT(PositionError(sim.ReportedCameraPose(SimCamera::kDepth), expected), 1e-9);
  EXPECT_LT(OrientationError(sim.ReportedCameraPose(SimCamera::kDepth), expected), 1e-9);
}

TEST_F(SimulatorTest, PedestalDepthMatchesRayCasts) {
  Simulator sim(scene_);
  ExpectDepthMatchesRays(sim, SimCamera::kDepth, 8, 3000);
}

TEST_F(SimulatorTest, WristDepthMatchesRayCasts) {
  Simulator sim(scene_);
  sim.SetJointPositions(ArmFor(sim, TopDownView(scene_.objects[0], 0.3, 0.2)));
  ExpectDepthMatchesRays(sim, SimCamera::kWrist, 8, 2500);
}

TEST_F(SimulatorTest, DistortedWristDepthMatchesRayCasts) {
  Scene scene = scene_;
  scene.wrist_camera.intrinsics.k1 = -0.2;
  scene.wrist_camera.intrinsics.k2 = 0.05;
  Simulator sim(scene);
  sim.SetJointPositions(ArmFor(sim, TopDownView(scene.objects[0], 0.3, 0.2)));
  ExpectDepthMatchesRays(sim, SimCamera::kWrist, 8, 2500);
}

TEST_F(SimulatorTest, WristImageOfATexturedObjectIsRichInFeatures) {
  Simulator sim(scene_);
  sim.SetJointPositions(ArmFor(sim, TopDownView(scene_.objects[0], 0.3, 0.0)));
  const ImageU8 rgb = sim.RenderRgb(SimCamera::kWrist);
  ASSERT_EQ(rgb.width, 640);
  ASSERT_EQ(rgb.height, 400);
  ASSERT_EQ(rgb.channels, 3);
  // Keypoints on the object only: mask the pixels whose ray hits the target box.
  const CameraIntrinsics& k = sim.Intrinsics(SimCamera::kWrist);
  const Pose X_WC = sim.TrueCameraPose(SimCamera::kWrist);
  cv::Mat mask(rgb.height, rgb.width, CV_8U, cv::Scalar(0));
  int object_pixels = 0;
  for (int v = 0; v < rgb.height; v += 4) {
    for (int u = 0; u < rgb.width; u += 4) {
      const Eigen::Vector2d xy = k.PixelToNormalized(Eigen::Vector2d(u, v));
      const auto hit = sim.CastRay(X_WC.translation(), X_WC.rotation() * Vector3(xy.x(), xy.y(), 1));
      if (hit && hit->geom == "object:target_box") {
        cv::rectangle(mask, cv::Rect(u - 2, v - 2, 4, 4), cv::Scalar(255), cv::FILLED);
        ++object_pixels;
      }
    }
  }
  EXPECT_GT(object_pixels, 1000);  // the box fills a good part of the view (x 16 pixels each)
  cv::Mat image(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data.data())), grey;
  cv::cvtColor(image, grey, cv::COLOR_RGB2GRAY);
  cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), 4);
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(2000)->detect(grey, keypoints, mask);
  EXPECT_GE(keypoints.size(), 200u);
  RecordProperty("orb_features_on_object", int(keypoints.size()));
}

TEST_F(SimulatorTest, RendersAreDeterministic) {
  Simulator a(scene_), b(scene_);
  VectorX q = a.JointPositions();
  q[0] += 0.2;
  q[3] -= 0.1;
  for (Simulator* sim : {&a, &b}) {
    sim->CommandJointPositions(q);
    sim->Step(100);
  }
  EXPECT_EQ(a.JointPositions(), b.JointPositions());
  EXPECT_EQ(a.JointVelocities(), b.JointVelocities());
  const RgbdImage ra = a.RenderRgbd(SimCamera::kDepth), rb = b.RenderRgbd(SimCamera::kDepth);
  EXPECT_EQ(ra.rgb.data, rb.rgb.data);
  EXPECT_TRUE(std::equal(ra.depth.data.begin(), ra.depth.data.end(), rb.depth.data.begin(),
                         [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); }));
  EXPECT_EQ(a.RenderRgb(SimCamera::kWrist).data, b.RenderRgb(SimCamera::kWrist).data);
  // Rendering does not disturb the physics.
  a.Step(50);
  b.Step(50);
  EXPECT_EQ(a.JointPositions(), b.JointPositions());
}

TEST_F(SimulatorTest, NoisyDepthIsSeededAndDiffersFromTheExactOne) {
  Scene scene = scene_;
  scene.depth_camera.noise.enabled = true;
  scene.depth_camera.noise.dropout = 0.01;
  scene.depth_camera.noise.seed = 9;
  Simulator a(scene), b(scene);
  const ImageF exact = a.RenderDepth(SimCamera::kDepth, false);
  const ImageF na = a.RenderDepth(SimCamera::kDepth), nb = b.RenderDepth(SimCamera::kDepth);
  int differ = 0, dropped = 0, valid = 0;
  for (size_t i = 0; i < exact.data.size(); ++i) {
    if (std::isnan(exact.data[i])) continue;
    ++valid;
    if (std::isnan(na.data[i])) {
      ++dropped;
      continue;
    }
    differ += na.data[i] != exact.data[i];
    EXPECT_EQ(na.data[i], nb.data[i]);
    const double z = exact.data[i];
    const double sigma = scene.depth_camera.noise.sigma_base + scene.depth_camera.noise.sigma_quadratic * z * z;
    EXPECT_LT(std::abs(na.data[i] - exact.data[i]), 6 * sigma);
  }
  EXPECT_GT(differ, valid / 2);
  EXPECT_NEAR(double(dropped) / valid, 0.01, 0.005);
}

TEST_F(SimulatorTest, CollisionMonitorSeesTheArmHitTheTable) {
  Simulator sim(scene_);
  // The free ready pose: no contact while holding it.
  sim.Step(250);
  EXPECT_TRUE(sim.collision_monitor().clean()) << sim.collision_monitor().Summary();
  EXPECT_EQ(sim.collision_monitor().num_steps(), 250);

  // Above an empty part of the table (teleported there: the way there is not the point), then down
  // until the fingers (16 cm below the camera) are in the table top.
  SceneObject spot;
  spot.X_WO = MakePose({0.55, 0.0, -0.19});
  spot.size = Vector3::Zero();
  sim.SetJointPositions(ArmFor(sim, TopDownView(spot, 0.3, 0.0)));
  sim.ResetCollisionMonitor();
  sim.Step(100);
  EXPECT_TRUE(sim.collision_monitor().clean()) << sim.collision_monitor().Summary();
  sim.SettleAt(ArmFor(sim, TopDownView(spot, 0.12, 0.0)), 1.0);
  const CollisionMonitor& monitor = sim.collision_monitor();
  ASSERT_FALSE(monitor.clean());
  EXPECT_EQ(monitor.first_contact().other, "table") << monitor.Summary();
  EXPECT_EQ(monitor.first_contact().robot_link.rfind("l", 0), 0u) << monitor.Summary();  // a left-arm link
  EXPECT_GT(monitor.first_contact_time(), 0.2);
  EXPECT_GT(monitor.max_penetration(), 0.0);
  EXPECT_FALSE(sim.CurrentRobotContacts().empty());
  sim.ResetCollisionMonitor();
  EXPECT_TRUE(sim.collision_monitor().clean());
}

TEST_F(SimulatorTest, OverviewShowsTheScene) {
  Simulator sim(scene_);
  const ImageU8 img = sim.RenderOverview(320, 240);
  ASSERT_EQ(img.width, 320);
  ASSERT_EQ(img.height, 240);
  double mean = 0, mean2 = 0;
  for (std::uint8_t x : img.data) {
    mean += x;
    mean2 += double(x) * x;
  }
  mean /= img.data.size();
  EXPECT_GT(std::sqrt(mean2 / img.data.size() - mean * mean), 20);  // not a flat picture
  EXPECT_THROW(sim.RenderOverview(100000, 10), Error);
}

TEST_F(SimulatorTest, OsmesaFallbackRendersTheSameWorld) {
  // One GL backend per process: this runs on its own under ctest (one process per test).
  if (GlContext::current_backend() && *GlContext::current_backend() != GlBackend::kOsmesa) {
    GTEST_SKIP() << "this process already renders with EGL";
  }
  SimOptions options;
  options.gl_backend = "osmesa";
  Simulator sim(scene_, options);
  EXPECT_EQ(sim.gl_backend(), "osmesa");
  ExpectDepthMatchesRays(sim, SimCamera::kDepth, 16, 800);
}

TEST_F(SimulatorTest, UnknownRenderBackendIsAClearError) {
  SimOptions options;
  options.gl_backend = "directx";
  Simulator sim(scene_, options);
  sim.Step(5);  // physics needs no OpenGL
  try {
    sim.RenderRgb(SimCamera::kDepth);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'directx'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
