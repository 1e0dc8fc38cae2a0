#pragma once
// The MuJoCo simulation of a tabletop scene: the TRUE robot (nominal model + kinematic error) with
// position-servoed joints, a table, textured objects, a pedestal RGB-D camera and the wrist RGB
// camera, rendered headless (EGL surfaceless or OSMesa), plus ground truth and a collision monitor.
// World frame = the robot's root link frame. No MuJoCo or GL type appears in this header.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/robot/robot_model.h"
#include "vsrrt/sim/collision_monitor.h"
#include "vsrrt/sim/scene.h"
#include "vsrrt/sim/sim_options.h"

namespace vsrrt {

/// Actuator faults (the fault matrix, docs/RELIABILITY.md); none by default. The software's command
/// (CommandedJointPositions) is unchanged; what the actuators are driven to is not.
struct ActuatorFaults {
  double bias = 0;          ///< Added to every joint's position target [rad] ([m] for a slide joint).
  double lag_s = 0;         ///< First-order lag of the targets, time constant [s]; 0: none.
  std::string stuck_joint;  ///< This joint's actuator holds the target it had when the faults were set.
};

/// The simulated cameras.
enum class SimCamera {
  kDepth,  ///< The pedestal RGB-D camera ("depth").
  kWrist,  ///< The wrist RGB camera on scene.wrist_camera.link ("wrist").
};

/// "depth" or "wrist".
std::string to_string(SimCamera camera);

/// Parses "depth" (or "pedestal") and "wrist". @throws vsrrt::Error naming the value otherwise.
SimCamera ParseSimCamera(const std::string& name);

/// An RGB image and the metric depth [m] of the same render (NaN where nothing is within range).
struct RgbdImage {
  ImageU8 rgb;
  ImageF depth;
};

/// Ground truth of a static box-like thing: a scene object or the table's top slab.
struct ObjectTruth {
  std::string name;
  ObjectShape shape = ObjectShape::kBox;
  Vector3 size = Vector3::Zero();  ///< As SceneObject::size: box full extents; cylinder (d, d, h) [m].
  Pose X_WO = Pose::Identity();    ///< Pose of its centre in world (from MuJoCo).
  Vector3 box_min_W = Vector3::Zero();  ///< Axis-aligned bounding box in world [m] (exact for boxes and cylinders).
  Vector3 box_max_W = Vector3::Zero();
};

/// The first surface hit by a ray.
struct RayHit {
  double distance = 0;  ///< Along the (unit) ray [m].
  std::string geom;     ///< MuJoCo geom name (see mjcf_builder.h for the naming scheme).
};

/// Outcome of SettleAt.
struct SettleResult {
  bool settled = false;  ///< Every joint within the tolerances of SimOptions before max_time.
  double elapsed = 0;    ///< Simulated time spent [s].
  double max_error = 0;  ///< max |q - q_cmd| at the end [rad].
};

/// A simulated world built from a Scene. Not thread-safe; rendering uses a process-wide GL context
/// created on the first render, so physics-only use needs no OpenGL.
/// Physics: gravity on, objects and table static, joints servoed by MuJoCo position actuators with the
/// bias forces (gravity, Coriolis) cancelled every step (see SimOptions); robot geometries collide with
/// the table, objects and floor but never with each other.
class Simulator {
 public:
  /// Loads the nominal robot from scene.robot (LoadRobotModel: URDF, meshes, added links), builds the true robot with
  /// ApplyKinematicError, the MJCF world, generates the textures and puts the robot at
  /// scene.robot.initial_q (commanded there too).
  /// @throws vsrrt::Error on a bad scene (unknown joint or link, limits, sizes) or a MuJoCo compile error.
  explicit Simulator(const Scene& scene, const SimOptions& options = {});
  /// Frees the MuJoCo model and data and this simulator's GL resources (not the process-wide context).
  ~Simulator();
  /// Movable, not copyable.
  Simulator(Simulator&&) noexcept;
  /// Movable, not copyable.
  Simulator& operator=(Simulator&&) noexcept;

  const Scene& scene() const;
  const SimOptions& options() const;
  /// The model the controllers know.
  const RobotModel& nominal_robot() const;
  /// The model MuJoCo simulates (nominal + kinematic error).
  const RobotModel& true_robot() const;
  /// The generated MJCF (for inspection and tools).
  const std::string& mjcf() const;

  // ---- physics -------------------------------------------------------------------------------
  /// Number of movable joints (the size of q); joints in RobotModel::movable_joints() order.
  int num_joints() const;
  /// Movable joint names in q order.
  const std::vector<std::string>& joint_names() const;
  /// Advances the physics by n steps of options().timestep; records robot contacts in the monitor.
  void Step(int n = 1);
  /// Simulation time [s].
  double time() const;
  /// Physics time step [s].
  double timestep() const;

  /// Commands all joints [rad] in NOMINAL joint coordinates (the encoder values the servo tracks).
  /// @throws vsrrt::Error naming the joint, value and limits when a value is outside the limits
  /// (beyond 1e-9 rad) or not finite, or on a size mismatch.
  void CommandJointPositions(const VectorX& q);
  /// Sets the actuator faults from now on (the stuck joint holds its current target).
  /// @throws vsrrt::Error naming an unknown stuck joint or a negative lag.
  void SetActuatorFaults(const ActuatorFaults& faults);
  /// Commands the named joints [rad]; the others keep their previous command.
  /// @throws vsrrt::Error naming an unknown joint or a value outside its limits.
  void CommandJointPositions(const std::map<std::string, double>& q);
  /// The current command [rad].
  VectorX CommandedJointPositions() const;
  /// What the encoders read [rad].
  VectorX JointPositions() const;
  /// What the encoders read, by joint name [rad].
  std::map<std::string, double> JointPositionMap() const;
  /// Joint velocities [rad/s].
  VectorX JointVelocities() const;
  /// max_i |q_i - q_cmd_i| [rad].
  double TrackingError() const;
  /// Commands q and steps until every joint is within the settle tolerances (position and velocity)
  /// of SimOptions, or `max_time` [s] of simulated time has passed.
  SettleResult SettleAt(const VectorX& q, double max_time = 3.0);
  /// Teleports the robot to q [rad] at rest and commands q (for calibration phases and tests).
  /// @throws vsrrt::Error as CommandJointPositions.
  void SetJointPositions(const VectorX& q);
  /// Teleports the named joints; the others stay where they are.
  void SetJointPositions(const std::map<std::string, double>& q);

  // ---- cameras -------------------------------------------------------------------------------
  /// Intrinsics of a camera (as in the scene).
  const CameraIntrinsics& Intrinsics(SimCamera camera) const;
  /// Clipping planes [m] of a camera: {z_near, z_far}.
  std::pair<double, double> ClippingPlanes(SimCamera camera) const;
  /// X_WC of the camera's OPTICAL frame (x right, y down, z forward) from MuJoCo's camera pose.
  Pose TrueCameraPose(SimCamera camera) const;
  /// The pose handed to perception: for the pedestal camera TrueCameraPose * scene calibration_error.
  /// @throws vsrrt::Error for the wrist camera (its pose comes from the robot's nominal kinematics).
  Pose ReportedCameraPose(SimCamera camera) const;

  /// RGB image (3 channels, rows top-down) of a camera. @throws vsrrt::Error when no OpenGL backend works.
  ImageU8 RenderRgb(SimCamera camera);
  /// Metric depth [m] along the optical axis (NaN where nothing is closer than z_far). The pedestal
  /// camera's noise model is applied when enabled in the scene and `with_noise`.
  ImageF RenderDepth(SimCamera camera, bool with_noise = true);
  /// RGB and depth from one render.
  RgbdImage RenderRgbd(SimCamera camera, bool with_noise = true);
  /// A picture of the whole scene from a free camera (shadows on), `width` x `height` [px].
  /// @throws vsrrt::Error when the size is not positive or exceeds the offscreen buffer.
  ImageU8 RenderOverview(int width = 1280, int height = 960);
  /// The OpenGL backend in use ("egl", "osmesa"; creates the context when none exists yet).
  std::string gl_backend();

  // ---- ground truth --------------------------------------------------------------------------
  /// Every scene object with its pose and world box.
  std::vector<ObjectTruth> Objects() const;
  /// The table's top slab.
  ObjectTruth Table() const;
  /// X_WL of a link of the TRUE robot (from MuJoCo). @throws vsrrt::Error naming an unknown link.
  Pose TrueLinkPose(const std::string& link) const;
  /// X_WE of scene.robot.arm_chain_tip of the TRUE robot (default: the left hand camera frame).
  Pose TrueEndEffectorPose() const;
  /// Robot-environment contacts in the current state (robot self-contacts never occur: see mjcf_builder.h).
  std::vector<RobotContact> CurrentRobotContacts() const;
  /// Contacts accumulated over every Step since construction or ResetCollisionMonitor.
  const CollisionMonitor& collision_monitor() const;
  /// Clears the collision monitor.
  void ResetCollisionMonitor();
  /// Moves scene.occluder (a rendered mocap body that collides with nothing) to X_WO, its centre in world.
  /// @throws vsrrt::Error when the scene has no occluder.
  void SetOccluderPose(const Pose& X_WO);
  /// First visible surface along the ray p_W + t * dir_W (t >= 0, dir need not be unit) with MuJoCo's
  /// mj_ray; bodies of `exclude_link` are skipped when given. nullopt when nothing is hit.
  std::optional<RayHit> CastRay(const Vector3& p_W, const Vector3& dir_W, const std::string& exclude_link = "") const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vsrrt
