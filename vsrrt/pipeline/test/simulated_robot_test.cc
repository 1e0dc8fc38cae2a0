#include "vsrrt/pipeline/simulated_robot.h"

#include <gtest/gtest.h>

#include "vsrrt/common/test/expect_error.h"

namespace vsrrt {
namespace {

const Scene& DefaultScene() {
  static const Scene scene = LoadScene(DefaultScenePath());
  return scene;
}

int Index(const RobotModel& model, const std::string& joint) {
  const std::vector<std::string> names = model.movable_joint_names();
  return int(std::find(names.begin(), names.end(), joint) - names.begin());
}

// The start joints with the left wrist turned by `dq` [rad]: a different wrist camera view.
VectorX WristTurned(SimulatedRobot& robot, double dq) {
  VectorX q = robot.JointPositions();
  q[Index(robot.nominal_robot(), "left_w2")] += dq;
  return q;
}

TEST(SimulatedRobotTest, WithoutFaultsTheRobotIsTheSimulator) {
  Simulator sim(DefaultScene());
  SimulatedRobot robot(sim);
  EXPECT_EQ(robot.WristIntrinsics().fx, sim.Intrinsics(SimCamera::kWrist).fx);
  robot.StartWristImages(1.0 / 30);
  const ImageU8 first = robot.NextWristImage()->image;
  robot.CommandJointPositions(WristTurned(robot, 0.2));
  ASSERT_TRUE(robot.SettleAt(robot.CommandedJointPositions(), 3.0));
  EXPECT_NE(robot.NextWristImage()->image.data, first.data) << "the wrist turned: the view must change";
}

TEST(SimulatedRobotTest, TheFrozenWristCameraDeliversTheSamePictureFromItsImageOn) {
  Simulator sim(DefaultScene());
  FaultParams faults;
  faults.wrist_image_frozen_after = 1;
  SimulatedRobot robot(sim, faults);
  robot.StartWristImages(1.0 / 30);
  const std::optional<WristImage> image0 = robot.NextWristImage();
  const std::optional<WristImage> image1 = robot.NextWristImage();  // frozen from here on
  robot.CommandJointPositions(WristTurned(robot, 0.2));
  ASSERT_TRUE(robot.SettleAt(robot.CommandedJointPositions(), 3.0));
  const std::optional<WristImage> image2 = robot.NextWristImage();
  EXPECT_EQ(image2->image.data, image1->image.data);
  EXPECT_GT(image2->time, image1->time) << "time and joints still advance";
  EXPECT_GT((image2->q - image1->q).norm(), 0.1);
  // A new stream starts unfrozen.
  robot.StartWristImages(1.0 / 30);
  EXPECT_NE(robot.NextWristImage()->image.data, image1->image.data);
  EXPECT_EQ(image0->image.data, image1->image.data) << "the arm held still between the first two";
}

TEST(SimulatedRobotTest, ReportedWristIntrinsicsAreOffByTheFault) {
  Simulator sim(DefaultScene());
  FaultParams faults;
  faults.wrist_intrinsics_error = 0.05;
  SimulatedRobot robot(sim, faults);
  const CameraIntrinsics truth = sim.Intrinsics(SimCamera::kWrist);
  EXPECT_DOUBLE_EQ(robot.WristIntrinsics().fx, 1.05 * truth.fx);
  EXPECT_DOUBLE_EQ(robot.WristIntrinsics().fy, 1.05 * truth.fy);
  EXPECT_DOUBLE_EQ(robot.WristIntrinsics().cx, truth.cx);
}

TEST(SimulatedRobotTest, ActuatorFaultsStartAtTheFirstCommand) {
  Simulator sim(DefaultScene());
  FaultParams faults;
  faults.actuator_bias_deg = 1.0;
  SimulatedRobot robot(sim, faults);
  const int e1 = Index(robot.nominal_robot(), "left_e1");
  // Before any command the arm rests where it was (calibration and perception see an unbiased arm).
  const VectorX q0 = robot.JointPositions();
  sim.Step(500);
  EXPECT_NEAR(robot.JointPositions()[e1], q0[e1], 1e-3);
  // From the first command on, every joint is driven 1 deg off it; the command is reported as given.
  robot.CommandJointPositions(q0);
  sim.Step(int(1.5 / sim.timestep()));
  EXPECT_EQ(robot.CommandedJointPositions(), q0);
  EXPECT_NEAR(robot.JointPositions()[e1] - q0[e1], M_PI / 180, 2e-3);
}

TEST(SimulatedRobotTest, AStuckJointTheRobotDoesNotHaveIsRefused) {
  Simulator sim(DefaultScene());
  FaultParams faults;
  faults.stuck_joint = "left_knee";
  EXPECT_THROW_WITH((void)SimulatedRobot(sim, faults), "faults.stuck_joint: 'left_knee' is not a movable joint");
}

}  // namespace
}  // namespace vsrrt
