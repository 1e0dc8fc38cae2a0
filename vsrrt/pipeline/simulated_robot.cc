#include "vsrrt/pipeline/simulated_robot.h"

#include <cmath>

#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt {

SimulatedRobot::SimulatedRobot(Simulator& sim) : sim_(sim) {
  const Scene& scene = sim.scene();
  task_ = ArmTask{scene.robot.arm_chain_base, scene.robot.arm_chain_tip, scene.goal_X_WC};
}

const RobotModel& SimulatedRobot::nominal_robot() const { return sim_.nominal_robot(); }
const ArmTask& SimulatedRobot::task() const { return task_; }
double SimulatedRobot::time() { return sim_.time(); }
VectorX SimulatedRobot::JointPositions() { return sim_.JointPositions(); }
VectorX SimulatedRobot::CommandedJointPositions() { return sim_.CommandedJointPositions(); }
void SimulatedRobot::CommandJointPositions(const VectorX& q) { sim_.CommandJointPositions(q); }
double SimulatedRobot::TrackingError() { return sim_.TrackingError(); }

double SimulatedRobot::CommandPeriod(double rate_hz) {
  command_steps_ = std::max(1, int(std::lround(1.0 / (rate_hz * sim_.timestep()))));
  return command_steps_ * sim_.timestep();
}

void SimulatedRobot::WaitCommandPeriod(double /*period*/) { sim_.Step(command_steps_); }

bool SimulatedRobot::SettleAt(const VectorX& q, double max_time, double* elapsed) {
  const SettleResult r = sim_.SettleAt(q, max_time);
  if (elapsed) *elapsed = r.elapsed;
  return r.settled;
}

PedestalFrame SimulatedRobot::CapturePedestalFrame() { return vsrrt::CapturePedestalFrame(sim_); }

WristStream SimulatedRobot::StartWristImages(double period) {
  image_steps_ = std::max(1, int(std::lround(period / sim_.timestep())));
  image_taken_ = false;
  return {image_steps_ * sim_.timestep(), image_steps_};
}

std::optional<WristImage> SimulatedRobot::NextWristImage() {
  if (image_taken_) sim_.Step(image_steps_);
  image_taken_ = true;
  WristImage w;
  w.image = sim_.RenderRgb(SimCamera::kWrist);
  w.q = sim_.JointPositions();
  w.X_true = sim_.TrueEndEffectorPose();
  w.time = sim_.time();
  return w;
}

CameraIntrinsics SimulatedRobot::WristIntrinsics() { return sim_.Intrinsics(SimCamera::kWrist); }
ImageU8 SimulatedRobot::Overview() { return sim_.RenderOverview(); }

void SimulatedRobot::TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                                        GoalSolutions* goal) {
  const VectorX q_start = sim_.JointPositions();
  *goal = SolveGoalInBothModels(sim_);
  TakeReferenceAtGoal(sim_, goal->q_true, params, servo);
  sim_.SetJointPositions(q_start);
  sim_.Step(10);
}

std::optional<Pose> SimulatedRobot::TrueCameraPose() { return sim_.TrueEndEffectorPose(); }
void SimulatedRobot::ResetContacts() { sim_.ResetCollisionMonitor(); }

std::optional<ContactTally> SimulatedRobot::Contacts() {
  return ContactTally{sim_.collision_monitor().num_contacts(), sim_.collision_monitor().Summary()};
}

}  // namespace vsrrt
