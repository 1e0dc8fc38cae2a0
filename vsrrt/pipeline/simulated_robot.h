#pragma once
// The MuJoCo simulation as the mission's robot (RobotInterface): commands go to the simulator's joint
// servos, waiting is stepping the physics, the cameras are rendered, and the ground truth is the
// simulator's own (the TRUE robot's camera pose, the collision monitor). The calibration takes the
// servo's reference with the TRUE robot placed at the goal, then puts it back.
//
// The fault matrix's robot faults (FaultParams, faults.h) live here, where the true robot is simulated:
// the wrist intrinsics the robot reports, a wrist camera that freezes, and actuators that lag, are
// biased or stick once the software first commands the arm. (Scene faults change what the Simulator is
// built from: ApplySceneFaults.) The software above sees only what a faulty robot would give it.

#include "vsrrt/pipeline/faults.h"
#include "vsrrt/pipeline/robot_interface.h"
#include "vsrrt/sim/simulator.h"

namespace vsrrt {

/// A Simulator behind the RobotInterface. `sim` must outlive it; its state is changed.
class SimulatedRobot : public RobotInterface {
 public:
  /// The task from sim.scene(): robot.arm_chain_base .. arm_chain_tip, goal_X_WC; `faults`' robot
  /// faults (none by default; its scene faults are not applied here).
  /// @throws vsrrt::Error on invalid faults, a stuck joint the robot does not have, or a wrist occluder
  /// fault on a scene without its occluder (ApplySceneFaults adds it).
  explicit SimulatedRobot(Simulator& sim, const FaultParams& faults = {});

  Simulator& sim() { return sim_; }  ///< The simulator it drives.

  const RobotModel& nominal_robot() const override;
  const ArmTask& task() const override;
  double time() override;
  VectorX JointPositions() override;
  VectorX CommandedJointPositions() override;
  /// Commands the simulator's joint servos; the first call turns the actuator faults on.
  void CommandJointPositions(const VectorX& q) override;
  double TrackingError() override;
  /// 1 / rate_hz rounded to whole physics steps (at least one).
  double CommandPeriod(double rate_hz) override;
  /// Steps the physics by the period of the last CommandPeriod call.
  void WaitCommandPeriod(double period) override;
  bool SettleAt(const VectorX& q, double max_time, double* elapsed = nullptr) override;
  /// The pedestal camera's frame; with faults.depth_frames_dropped = n, the first n are lost (every
  /// depth pixel NaN).
  PedestalFrame CapturePedestalFrame() override;
  /// `period` rounded to whole physics steps (at least one).
  WristStream StartWristImages(double period) override;
  /// Renders the wrist camera, after stepping the physics by one image period (not for the first);
  /// with faults.wrist_image_frozen_after = n, image n of the stream and all after it are the same
  /// picture (q, pose and time still advance); with faults.wrist_occluder, the scene's occluder is put
  /// where it is at this image's time since the stream's start (OccluderPoseAt) before the render.
  std::optional<WristImage> NextWristImage() override;
  /// The intrinsics the robot reports: the true ones with faults.wrist_intrinsics_error.
  CameraIntrinsics WristIntrinsics() override;
  ImageU8 Overview() override;
  /// SolveGoalInBothModels, TakeReferenceAtGoal with the TRUE robot, then back to the joints it had
  /// (teleported, 10 physics steps); the reference carries the reported intrinsics (WristIntrinsics).
  void TakeServoReference(const ServoSimulationParams& params, ServoSimulationResult* servo,
                          GoalSolutions* goal) override;
  std::optional<Pose> TrueCameraPose() override;
  void ResetContacts() override;
  std::optional<ContactTally> Contacts() override;

 private:
  Simulator& sim_;
  ArmTask task_;
  int command_steps_ = 1;  // physics steps per command period
  int image_steps_ = 1;    // physics steps per wrist image
  bool image_taken_ = false;
  FaultParams faults_;
  bool actuator_faults_on_ = false;
  int images_ = 0;        // images of the current stream so far
  ImageU8 frozen_image_;  // the frozen camera's picture, once it froze
  double stream_start_ = 0;  // robot time of the stream's first image
  int pedestal_frames_ = 0;  // pedestal frames delivered so far (lost ones included)
};

}  // namespace vsrrt
