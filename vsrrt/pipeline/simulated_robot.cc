#include "vsrrt/pipeline/simulated_robot.h"

#include <algorithm>
#include <cmath>

#include "vsrrt/common/error.h"
#include "vsrrt/sim/mjcf_builder.h"

#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/servo_simulation.h"

namespace vsrrt {

SimulatedRobot::SimulatedRobot(Simulator& sim, const FaultParams& faults) : sim_(sim), faults_(faults) {
  faults_.Validate();
  const std::vector<std::string> joints = sim.nominal_robot().movable_joint_names();
  if (!faults_.stuck_joint.empty() && std::find(joints.begin(), joints.end(), faults_.stuck_joint) == joints.end())
    Throw("faults.stuck_joint: '{}' is not a movable joint of the robot", faults_.stuck_joint);
  const Scene& scene = sim.scene();
  if (faults_.wrist_occluder.enabled() && !scene.occluder.enabled)
    Throw("faults.wrist_occluder: the scene has no occluder (the scene faults were not applied: ApplySceneFaults)");
  task_ = ArmTask{scene.robot.arm_chain_base, scene.robot.arm_chain_tip, scene.goal_X_WC};
}

const RobotModel& SimulatedRobot::nominal_robot() const { return sim_.nominal_robot(); }
const ArmTask& SimulatedRobot::task() const { return task_; }
double SimulatedRobot::time() { return sim_.time(); }
VectorX SimulatedRobot::JointPositions() { return sim_.JointPositions(); }
VectorX SimulatedRobot::CommandedJointPositions() { return sim_.CommandedJointPositions(); }
void SimulatedRobot::CommandJointPositions(const VectorX& q) {
  if (!actuator_faults_on_) {
    sim_.SetActuatorFaults(faults_.actuator());
    actuator_faults_on_ = true;
  }
  sim_.CommandJointPositions(q);
}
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

PedestalFrame SimulatedRobot::CapturePedestalFrame() {
  PedestalFrame frame = vsrrt::CapturePedestalFrame(sim_);
  if (pedestal_frames_++ < faults_.depth_frames_dropped) {
    std::fill(frame.depth.data.begin(), frame.depth.data.end(), NAN);
    for (Eigen::Vector3f& p : frame.cloud_C.points) p.setConstant(NAN);
  }
  return frame;
}

WristStream SimulatedRobot::StartWristImages(double period) {
  image_steps_ = std::max(1, int(std::lround(period / sim_.timestep())));
  image_taken_ = false;
  images_ = 0;
  stream_start_ = sim_.time();
  frozen_image_ = ImageU8();
  return {image_steps_ * sim_.timestep(), image_steps_};
}

std::optional<WristImage> SimulatedRobot::NextWristImage() {
  if (image_taken_) sim_.Step(image_steps_);
  image_taken_ = true;
  if (faults_.wrist_occluder.enabled()) {
    const std::optional<Pose> X_WO = OccluderPoseAt(faults_.wrist_occluder, task_.goal_X_WC,
                                                    sim_.Intrinsics(SimCamera::kWrist), sim_.time() - stream_start_);
    if (X_WO) sim_.SetOccluderPose(*X_WO);
    else sim_.SetOccluderPose(Pose(Eigen::Translation3d(OccluderParkedPosition(sim_.scene()))));
  }
  WristImage w;
  const int frozen_after = faults_.wrist_image_frozen_after;
  if (frozen_after >= 0 && images_ >= frozen_after) {
    if (frozen_image_.empty()) frozen_image_ = sim_.RenderRgb(SimCamera::kWrist);
    w.image = frozen_image_;
  } else {
    w.image = sim_.RenderRgb(SimCamera::kWrist);
  }
  ++images_;
  w.q = sim_.JointPositions();
  w.X_true = sim_.TrueEndEffectorPose();
  w.time = sim_.time();
  return w;
}

CameraIntrinsics SimulatedRobot::WristIntrinsics() {
  return BelievedWristIntrinsics(faults_, sim_.Intrinsics(SimCamera::kWrist));
}
ImageU8 SimulatedRobot::Overview() { return sim_.RenderOverview(); }

void SimulatedRobot::TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                                        GoalSolutions* goal) {
  const VectorX q_start = sim_.JointPositions();
  *goal = SolveGoalInBothModels(sim_);
  TakeReferenceAtGoal(sim_, goal->q_true, params, servo);
  servo->reference.intrinsics = WristIntrinsics();
  sim_.SetJointPositions(q_start);
  sim_.Step(10);
}

std::optional<Pose> SimulatedRobot::TrueCameraPose() { return sim_.TrueEndEffectorPose(); }
void SimulatedRobot::ResetContacts() { sim_.ResetCollisionMonitor(); }

std::optional<ContactTally> SimulatedRobot::Contacts() {
  return ContactTally{sim_.collision_monitor().num_contacts(), sim_.collision_monitor().Summary()};
}

}  // namespace vsrrt
