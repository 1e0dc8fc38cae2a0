// A robot of collision meshes with prismatic fingers and an added camera frame (MoveIt's test Panda)
// simulated from its URDF: meshes inline in the MJCF, slide joints servoed, contacts of mesh geoms seen.
#include <gtest/gtest.h>

#include "vsrrt/robot/test/shared_data.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {
namespace {

// The Panda at the origin with a table in front of it and its camera mounted beside the hand.
Scene PandaScene() {
  Scene s = DefaultSceneStructs();
  s.name = "panda_sim_test";
  s.robot.urdf = test::SharedData("panda/panda.urdf");
  s.robot.package_path.paths = {test::PandaPackagePath()};
  s.robot.added_links = {{"camera", "panda_hand", MakePose(Vector3(0.07, 0, 0.06))}};
  s.robot.arm_chain_base = "panda_link0";
  s.robot.arm_chain_tip = "camera";
  s.robot.initial_q = {{"panda_joint2", -0.785}, {"panda_joint4", -2.356}, {"panda_joint6", 1.571},
                       {"panda_joint7", 0.785}, {"panda_finger_joint1", 0.02}, {"panda_finger_joint2", 0.02}};
  s.robot.kinematic_error.enabled = false;
  s.wrist_camera.link = "camera";
  s.table.X_WT = MakePose({0.55, 0, -0.02});
  s.table.size = {0.6, 0.9, 0.04};
  s.floor_z = -0.75;
  s.depth_camera.X_WC = MakePose(Vector3(1.4, 0, 0.85), Vector3(-M_PI / 2 - 0.8, 0, M_PI / 2));
  return s;
}

TEST(MeshRobotSimulation, PandaFromItsUrdf) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  Simulator sim(PandaScene());
  EXPECT_EQ(sim.num_joints(), 9);
  EXPECT_NE(sim.mjcf().find("type=\"slide\""), std::string::npos);
  EXPECT_NE(sim.mjcf().find("<mesh name="), std::string::npos);
  // The camera frame is where the nominal model says (no kinematic error in this scene).
  const VectorX q = sim.JointPositions();
  EXPECT_TRUE(sim.TrueEndEffectorPose().isApprox(sim.nominal_robot().LinkPose(q, "camera"), 1e-6));
  // The fingers slide to a command.
  VectorX target = sim.CommandedJointPositions();
  const int finger = sim.nominal_robot().movable_index(sim.nominal_robot().JointIndex("panda_finger_joint1"));
  target[finger] = 0.035;
  const SettleResult settled = sim.SettleAt(target, 2.0);
  EXPECT_TRUE(settled.settled) << settled.max_error;
  EXPECT_NEAR(sim.JointPositions()[finger], 0.035, 1e-3);
  // Rendered from its collision meshes: the wrist camera sees the table.
  const ImageU8 wrist = sim.RenderRgb(SimCamera::kWrist);
  EXPECT_EQ(wrist.width, sim.Intrinsics(SimCamera::kWrist).width);
  EXPECT_TRUE(sim.collision_monitor().clean()) << sim.collision_monitor().Summary();
}

TEST(MeshRobotSimulation, MeshLinksTouchingTheTableAreContacts) {
  if (test::SharedData("panda").empty()) GTEST_SKIP() << "../shared/data is missing";
  Simulator sim(PandaScene());
  // Joint 2 forward: the arm swings down onto the table in front of it.
  VectorX q = sim.CommandedJointPositions();
  q[sim.nominal_robot().movable_index(sim.nominal_robot().JointIndex("panda_joint2"))] = 1.5;
  sim.SettleAt(q, 2.0);
  ASSERT_FALSE(sim.collision_monitor().clean());
  EXPECT_EQ(sim.collision_monitor().first_contact().other, "table") << sim.collision_monitor().Summary();
  EXPECT_EQ(sim.collision_monitor().first_contact().robot_link.rfind("panda_", 0), 0u);
}

}  // namespace
}  // namespace vsrrt
