#include "vsrrt/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/kinematic_error.h"
#include "vsrrt/sim/depth_noise.h"
#include "vsrrt/sim/gl_context.h"
#include "vsrrt/sim/mjcf_builder.h"
#include "vsrrt/sim/texture.h"
#include "vsrrt/sim/virtual_camera.h"

namespace vsrrt {
namespace {

using namespace mjcf_names;

// MuJoCo reports fatal errors through a callback that must not return: turn them into exceptions.
void MujocoError(const char* message) { throw Error(fmt::format("MuJoCo: {}", message)); }
void MujocoWarning(const char* message) { spdlog::debug("MuJoCo warning: {}", message); }

// The simulator draws the robot from its collision geometry; a description whose visual meshes are missing
// or DAE (MuJoCo loads neither) is told so, once per process.
void NoteVisualMeshes(const RobotModel& model) {
  static std::once_flag once;
  int count = 0;
  std::string example;
  for (const Link& link : model.links())
    for (const Shape& v : link.visual) {
      if (v.type != ShapeType::kMesh) continue;
      const bool missing = v.mesh_file.empty();
      const bool dae = v.mesh_uri.size() >= 4 && (v.mesh_uri.substr(v.mesh_uri.size() - 4) == ".dae" ||
                                                  v.mesh_uri.substr(v.mesh_uri.size() - 4) == ".DAE");
      if (!missing && !dae) continue;
      if (example.empty()) example = fmt::format("'{}' ({}{})", link.name, v.mesh_uri, missing ? ", missing" : "");
      ++count;
    }
  if (count == 0) return;
  std::call_once(once, [&] {
    spdlog::warn("vsrrt sim: robot '{}': {} visual meshes are missing or DAE (MuJoCo loads STL), e.g. link {}; the "
                 "simulator renders the links' collision geometry",
                 model.name(), count, example);
  });
}

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &MujocoError;
    mju_user_warning = &MujocoWarning;
  });
}

// Optical frame (x right, y down, z forward) <-> MuJoCo camera frame (x right, y up, looking along -z).
const Eigen::Matrix3d kOpticalToMujoco = Eigen::Vector3d(1, -1, -1).asDiagonal();

// Largest render any camera plan may ask for before the offscreen buffer is sized.
constexpr int kMaxRenderSide = 8192;

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

Pose PoseFromMujoco(const mjtNum* pos, const mjtNum* xmat) {
  Pose X = Pose::Identity();
  X.translation() = Vector3(pos[0], pos[1], pos[2]);
  Eigen::Matrix3d R;
  R << xmat[0], xmat[1], xmat[2], xmat[3], xmat[4], xmat[5], xmat[6], xmat[7], xmat[8];
  X.linear() = R;
  return X;
}

// Exact world AABB of a box (full extents) or a z-axis cylinder (d, d, h).
void WorldBox(ObjectShape shape, const Vector3& size, const Pose& X_WO, Vector3* lo, Vector3* hi) {
  const Eigen::Matrix3d& R = X_WO.rotation();
  Vector3 half;
  if (shape == ObjectShape::kBox) {
    half = R.cwiseAbs() * (size / 2);
  } else {
    const Vector3 a = R.col(2);
    const double r = size.x() / 2, h = size.z() / 2;
    for (int i = 0; i < 3; ++i) half[i] = std::abs(a[i]) * h + r * std::sqrt(std::max(0.0, 1 - a[i] * a[i]));
  }
  *lo = X_WO.translation() - half;
  *hi = X_WO.translation() + half;
}

}  // namespace

std::string to_string(SimCamera camera) { return camera == SimCamera::kDepth ? kDepthCamera : kWristCamera; }

SimCamera ParseSimCamera(const std::string& name) {
  if (name == "depth" || name == "pedestal") return SimCamera::kDepth;
  if (name == "wrist") return SimCamera::kWrist;
  Throw("camera '{}' is not one of depth (pedestal), wrist", name);
}

struct Simulator::Impl {
  Scene scene;
  SimOptions options;
  RobotModel nominal, truth;
  MjcfModel mjcf;
  mjModel* m = nullptr;
  mjData* d = nullptr;

  // Per movable joint (q order).
  std::vector<std::string> joint_names;
  std::vector<int> qpos_adr, dof_adr, actuator;
  VectorX lower, upper, q_cmd;
  VectorX target;  // what the actuators are driven to: q_cmd with the faults
  ActuatorFaults faults;
  int stuck = -1;  // index of the stuck joint, -1: none
  double stuck_target = 0;

  // Per geom: robot or not, and what it is called in contact reports.
  std::vector<char> geom_is_robot;
  std::vector<std::string> geom_owner;
  std::vector<int> object_geom;  // per scene object
  int table_geom = -1;
  int camera_id[2] = {-1, -1};
  int tip_body = -1;
  int occluder_mocap = -1;  // the occluder's mocap index, -1: the scene has none

  CollisionMonitor monitor;
  bool fresh = true;  // d's kinematics, cameras and contacts match qpos
  int bad_qacc_warnings = 0;

  // Rendering (created on first use).
  std::optional<VirtualCamera> virtual_camera[2];
  int offscreen_width = 0, offscreen_height = 0;
  GlContext* gl = nullptr;
  bool render_ready = false;
  mjvScene scn;
  mjvOption opt;
  mjrContext con;
  std::vector<unsigned char> rgb_raw;
  std::vector<float> depth_raw;
  std::uint64_t noise_frame = 0;

  ~Impl() {
    if (render_ready) {
      try {
        gl->MakeCurrent();
        mjr_freeContext(&con);
      } catch (const std::exception& e) {
        spdlog::debug("vsrrt sim: could not free the render context: {}", e.what());
      }
      mjv_freeScene(&scn);
    }
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  const CameraIntrinsics& Intrinsics(SimCamera c) const {
    return c == SimCamera::kDepth ? scene.depth_camera.intrinsics : scene.wrist_camera.intrinsics;
  }
  std::pair<double, double> Clipping(SimCamera c) const {
    return c == SimCamera::kDepth ? std::make_pair(scene.depth_camera.z_near, scene.depth_camera.z_far)
                                  : std::make_pair(scene.wrist_camera.z_near, scene.wrist_camera.z_far);
  }

  void Load() {
    // Compile the MJCF from an in-memory file system.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* kFile = "vsrrt_world.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), kFile, int(mjcf.xml.size())) != 0) Throw("MuJoCo: cannot allocate the in-memory MJCF");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kFile)], mjcf.xml.data(), mjcf.xml.size());
    char error[1024] = "";
    m = mj_loadXML(kFile, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (!m) Throw("MuJoCo could not compile the generated world of scene '{}': {}", scene.name, error);
    d = mj_makeData(m);

    // Generated textures into the compiled model (uploaded to GL by mjr_makeContext).
    for (const MjcfTexture& t : mjcf.textures) {
      const int id = mj_name2id(m, mjOBJ_TEXTURE, t.name.c_str());
      const ImageU8 img = t.cube ? GenerateCubeTexture(t.seed, t.width, t.style) : GenerateTexture(t.seed, t.width, t.height, t.style);
      if (id < 0 || m->tex_width[id] != img.width || m->tex_height[id] != img.height) {
        Throw("MuJoCo texture '{}' does not have the generated size {}x{}", t.name, img.width, img.height);
      }
      std::memcpy(m->tex_rgb + m->tex_adr[id], img.data.data(), img.data.size());
    }

    // Joints and servos in q order.
    for (int j : nominal.movable_joints()) {
      const Joint& joint = nominal.joints()[j];
      const int jid = mj_name2id(m, mjOBJ_JOINT, joint.name.c_str());
      const int aid = mj_name2id(m, mjOBJ_ACTUATOR, (kServoPrefix + joint.name).c_str());
      if (jid < 0 || aid < 0) Throw("joint '{}' of the nominal model is missing from the simulated (true) model", joint.name);
      joint_names.push_back(joint.name);
      qpos_adr.push_back(m->jnt_qposadr[jid]);
      dof_adr.push_back(m->jnt_dofadr[jid]);
      actuator.push_back(aid);
    }
    const int n = int(joint_names.size());
    lower.resize(n);
    upper.resize(n);
    for (int i = 0; i < n; ++i) {
      const Joint& joint = nominal.joints()[nominal.movable_joints()[i]];
      lower[i] = joint.lower;
      upper[i] = joint.upper;
    }
    q_cmd = VectorX::Zero(n);

    // Who owns each geom.
    geom_is_robot.assign(m->ngeom, 0);
    geom_owner.assign(m->ngeom, "");
    for (int g = 0; g < m->ngeom; ++g) {
      const char* raw = mj_id2name(m, mjOBJ_GEOM, g);
      const std::string name = raw ? raw : "";
      if (StartsWith(name, kRobotGeomPrefix)) {
        geom_is_robot[g] = 1;
        geom_owner[g] = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
      } else if (StartsWith(name, kObjectGeomPrefix)) {
        geom_owner[g] = name.substr(std::strlen(kObjectGeomPrefix));
      } else if (StartsWith(name, kTableLegPrefix)) {
        geom_owner[g] = "table_leg";
      } else {
        geom_owner[g] = name;
      }
    }
    for (const SceneObject& o : scene.objects) {
      object_geom.push_back(mj_name2id(m, mjOBJ_GEOM, (kObjectGeomPrefix + o.name).c_str()));
    }
    table_geom = mj_name2id(m, mjOBJ_GEOM, kTableGeom);
    camera_id[0] = mj_name2id(m, mjOBJ_CAMERA, kDepthCamera);
    camera_id[1] = mj_name2id(m, mjOBJ_CAMERA, kWristCamera);
    if (scene.occluder.enabled) occluder_mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, kOccluder)];
    tip_body = mj_name2id(m, mjOBJ_BODY, scene.robot.arm_chain_tip.c_str());
    if (tip_body < 0) Throw("arm chain tip link '{}' is not a link of the robot", scene.robot.arm_chain_tip);
  }

  // Servo gains from the joint-space inertia at the current configuration (see SimOptions).
  void SetServoGains() {
    const double w = options.servo_natural_frequency, zeta = options.servo_damping_ratio;
    if (!(w > 0) || !(zeta >= 0)) Throw("servo_natural_frequency {} must be > 0 and servo_damping_ratio {} >= 0", w, zeta);
    if (!(w * options.timestep < 0.5)) {
      Throw("servo_natural_frequency {} rad/s is too stiff for the time step {} s (need w * dt < 0.5)", w, options.timestep);
    }
    mj_forward(m, d);
    for (size_t i = 0; i < actuator.size(); ++i) {
      const double Mii = d->qM[m->dof_Madr[dof_adr[i]]];
      const double kp = Mii * w * w;
      m->actuator_gainprm[actuator[i] * mjNGAIN + 0] = kp;
      m->actuator_biasprm[actuator[i] * mjNBIAS + 1] = -kp;
      m->dof_damping[dof_adr[i]] = 2 * zeta * w * Mii;
    }
  }

  VectorX CheckedPositions(const VectorX& q, const char* what) const {
    if (q.size() != lower.size()) Throw("{}: q has {} values, the robot has {} movable joints", what, q.size(), lower.size());
    VectorX out = q;
    for (int i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i]) || q[i] < lower[i] - 1e-9 || q[i] > upper[i] + 1e-9) {
        Throw("{}: joint '{}' = {} rad is outside [{}, {}]", what, joint_names[i], q[i], lower[i], upper[i]);
      }
      out[i] = std::clamp(q[i], lower[i], upper[i]);
    }
    return out;
  }

  VectorX Merge(const VectorX& base, const std::map<std::string, double>& values) const {
    VectorX q = base;
    for (const auto& [name, value] : values) {
      auto it = std::find(joint_names.begin(), joint_names.end(), name);
      if (it == joint_names.end()) Throw("'{}' is not a movable joint of robot '{}'", name, nominal.name());
      q[it - joint_names.begin()] = value;
    }
    return q;
  }

  VectorX Positions() const {
    VectorX q(qpos_adr.size());
    for (size_t i = 0; i < qpos_adr.size(); ++i) q[i] = d->qpos[qpos_adr[i]];
    return q;
  }

  void Command(const VectorX& q) {
    q_cmd = q;
    target = q.array() + faults.bias;
    if (stuck >= 0) target[stuck] = stuck_target;
    if (faults.lag_s > 0) return;  // Step moves the actuators towards the target
    for (size_t i = 0; i < actuator.size(); ++i) d->ctrl[actuator[i]] = target[i];
  }

  // One physics step of the actuators' first-order lag towards the target.
  void Lag() {
    const double a = m->opt.timestep / (faults.lag_s + m->opt.timestep);
    for (size_t i = 0; i < actuator.size(); ++i) d->ctrl[actuator[i]] += a * (target[i] - d->ctrl[actuator[i]]);
  }

  void Teleport(const VectorX& q) {
    for (size_t i = 0; i < qpos_adr.size(); ++i) d->qpos[qpos_adr[i]] = q[i];
    mju_zero(d->qvel, m->nv);
    mju_zero(d->qacc_warmstart, m->nv);
    Command(q);
    mj_forward(m, d);
    fresh = true;
  }

  // Brings positions of bodies, cameras and the contact list up to date with qpos after stepping.
  void EnsureFresh() const {
    if (fresh) return;
    mj_kinematics(m, d);
    mj_comPos(m, d);
    mj_camlight(m, d);
    mj_collision(m, d);
    const_cast<Impl*>(this)->fresh = true;
  }

  std::vector<RobotContact> RobotContacts() const {
    std::vector<RobotContact> out;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool r1 = geom_is_robot[c.geom1], r2 = geom_is_robot[c.geom2];
      if (r1 == r2) continue;
      const int rg = r1 ? c.geom1 : c.geom2, og = r1 ? c.geom2 : c.geom1;
      RobotContact rc;
      rc.time = d->time;
      rc.robot_link = geom_owner[rg];
      rc.robot_geom = mj_id2name(m, mjOBJ_GEOM, rg);
      rc.other = geom_owner[og];
      rc.other_geom = mj_id2name(m, mjOBJ_GEOM, og);
      rc.penetration = std::max(0.0, -double(c.dist));
      rc.p_W = Vector3(c.pos[0], c.pos[1], c.pos[2]);
      out.push_back(std::move(rc));
    }
    return out;
  }

  void Step(int steps) {
    if (steps < 0) Throw("Step: number of steps {} must be >= 0", steps);
    for (int s = 0; s < steps; ++s) {
      if (faults.lag_s > 0) Lag();
      mj_step1(m, d);
      if (options.gravity_compensation) mju_copy(d->qfrc_applied, d->qfrc_bias, m->nv);
      monitor.RecordStep(d->time, RobotContacts());
      mj_step2(m, d);
      if (d->warning[mjWARN_BADQACC].number != bad_qacc_warnings) {
        bad_qacc_warnings = d->warning[mjWARN_BADQACC].number;
        Throw("MuJoCo physics became unstable at t = {} s (bad acceleration, the state was reset); reduce "
              "servo_natural_frequency or the time step", d->time);
      }
    }
    if (steps > 0) fresh = false;
  }

  // ---- rendering ----
  void EnsureRenderer() {
    if (render_ready) return;
    gl = &GlContext::Acquire(options.gl_backend);
    gl->MakeCurrent();
    mjv_defaultScene(&scn);
    mjv_makeScene(m, &scn, 4000);
    mjv_defaultOption(&opt);
    mjr_defaultContext(&con);
    try {
      mjr_makeContext(m, &con, mjFONTSCALE_100);
      mjr_setBuffer(mjFB_OFFSCREEN, &con);
    } catch (...) {
      mjv_freeScene(&scn);
      throw;
    }
    if (con.currentBuffer != mjFB_OFFSCREEN || con.offWidth < offscreen_width || con.offHeight < offscreen_height) {
      mjr_freeContext(&con);
      mjv_freeScene(&scn);
      Throw("MuJoCo could not create a {}x{} offscreen buffer with the {} OpenGL backend", offscreen_width,
            offscreen_height, to_string(gl->backend()));
    }
    render_ready = true;
  }

  // Renders the pinhole of a virtual camera into rgb/depth (rows top-down, render size).
  void RenderPinhole(SimCamera c, ImageU8* rgb, ImageF* depth) {
    EnsureRenderer();
    gl->MakeCurrent();
    EnsureFresh();
    const VirtualCamera& vc = *virtual_camera[int(c)];
    const PinholeRender& r = vc.render();
    const auto [z_near, z_far] = Clipping(c);

    mjvCamera cam;
    mjv_defaultCamera(&cam);
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = camera_id[int(c)];
    mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    // Sensor renders: no shadows, sky, reflections, fog or haze; the camera's own frustum.
    scn.flags[mjRND_SHADOW] = 0;
    scn.flags[mjRND_SKYBOX] = 0;
    scn.flags[mjRND_REFLECTION] = 0;
    scn.flags[mjRND_FOG] = 0;
    scn.flags[mjRND_HAZE] = 0;
    const Frustum f = vc.FrustumAt(z_near);
    for (mjvGLCamera& g : scn.camera) {
      g.frustum_near = float(z_near);
      g.frustum_far = float(z_far);
      g.frustum_center = float((f.left + f.right) / 2);
      g.frustum_bottom = float(f.bottom);
      g.frustum_top = float(f.top);
    }
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    const mjrRect viewport{0, 0, r.width, r.height};
    mjr_render(viewport, &scn, &con);
    const size_t pixels = size_t(r.width) * r.height;
    if (rgb) rgb_raw.resize(pixels * 3);
    if (depth) depth_raw.resize(pixels);
    mjr_readPixels(rgb ? rgb_raw.data() : nullptr, depth ? depth_raw.data() : nullptr, viewport, &con);

    // OpenGL rows run bottom-up.
    if (rgb) {
      *rgb = ImageU8(r.width, r.height, 3);
      const size_t row = size_t(r.width) * 3;
      for (int v = 0; v < r.height; ++v) {
        std::memcpy(rgb->data.data() + size_t(v) * row, rgb_raw.data() + size_t(r.height - 1 - v) * row, row);
      }
    }
    if (depth) {
      // Window depth d to metric z: z = n / (1 - d (1 - n / f)); d = 1 is the cleared background.
      *depth = ImageF(r.width, r.height, 1);
      const double n = z_near, k = 1 - z_near / z_far;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (int v = 0; v < r.height; ++v) {
        const float* src = depth_raw.data() + size_t(r.height - 1 - v) * r.width;
        float* dst = depth->data.data() + size_t(v) * r.width;
        for (int u = 0; u < r.width; ++u) {
          const double z = n / (1 - double(src[u]) * k);
          dst[u] = (src[u] >= 1.0f || !(z <= z_far)) ? nan : float(z);
        }
      }
    }
  }

  void RenderCamera(SimCamera c, ImageU8* rgb, ImageF* depth, bool with_noise) {
    ImageU8 raw_rgb;
    ImageF raw_depth;
    RenderPinhole(c, rgb ? &raw_rgb : nullptr, depth ? &raw_depth : nullptr);
    const VirtualCamera& vc = *virtual_camera[int(c)];
    if (rgb) *rgb = vc.needs_remap() ? vc.RemapColor(raw_rgb) : std::move(raw_rgb);
    if (depth) {
      *depth = vc.needs_remap() ? vc.RemapDepth(raw_depth) : std::move(raw_depth);
      if (c == SimCamera::kDepth && with_noise && scene.depth_camera.noise.enabled) {
        ApplyDepthNoise(scene.depth_camera.noise, noise_frame++, depth);
      }
    }
  }
};

Simulator::Simulator(const Scene& scene, const SimOptions& options) : impl_(std::make_unique<Impl>()) {
  InstallMujocoHandlers();
  Impl& s = *impl_;
  s.scene = scene;
  s.options = options;
  if (!(options.timestep > 0 && options.timestep <= 0.01)) Throw("SimOptions timestep {} s must be in (0, 0.01]", options.timestep);
  s.nominal = LoadRobotModel(scene.robot.Source());
  NoteVisualMeshes(s.nominal);
  s.truth = ApplyKinematicError(s.nominal, scene.robot.kinematic_error);

  // Camera render plans decide the offscreen buffer size.
  s.virtual_camera[0].emplace(scene.depth_camera.intrinsics, kMaxRenderSide, kMaxRenderSide);
  s.virtual_camera[1].emplace(scene.wrist_camera.intrinsics, kMaxRenderSide, kMaxRenderSide);
  for (const SimCamera c : {SimCamera::kDepth, SimCamera::kWrist}) {
    const auto [z_near, z_far] = s.Clipping(c);
    if (!(z_near > 0 && z_far > z_near)) Throw("{} camera: clipping planes z_near {} z_far {} m must satisfy 0 < near < far", to_string(c), z_near, z_far);
  }
  s.offscreen_width = std::max({options.min_offscreen_width, s.virtual_camera[0]->render().width, s.virtual_camera[1]->render().width});
  s.offscreen_height = std::max({options.min_offscreen_height, s.virtual_camera[0]->render().height, s.virtual_camera[1]->render().height});

  s.mjcf = BuildMjcf(scene, s.truth, options, s.offscreen_width, s.offscreen_height);
  s.Load();

  // Initial configuration: at rest and commanded; servo gains from the inertia there.
  const VectorX q0 = s.CheckedPositions(s.Merge(VectorX::Zero(s.lower.size()).cwiseMax(s.lower).cwiseMin(s.upper), scene.robot.initial_q),
                                        "scene robot.initial_q");
  s.Teleport(q0);
  s.SetServoGains();
  s.Teleport(q0);
  spdlog::debug("vsrrt sim: scene '{}' with {} joints, {} geoms, {} bodies", scene.name, s.joint_names.size(), s.m->ngeom,
                s.m->nbody);
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const Scene& Simulator::scene() const { return impl_->scene; }
const SimOptions& Simulator::options() const { return impl_->options; }
const RobotModel& Simulator::nominal_robot() const { return impl_->nominal; }
const RobotModel& Simulator::true_robot() const { return impl_->truth; }
const std::string& Simulator::mjcf() const { return impl_->mjcf.xml; }

int Simulator::num_joints() const { return int(impl_->joint_names.size()); }
const std::vector<std::string>& Simulator::joint_names() const { return impl_->joint_names; }
void Simulator::Step(int n) { impl_->Step(n); }
double Simulator::time() const { return impl_->d->time; }
double Simulator::timestep() const { return impl_->m->opt.timestep; }

void Simulator::CommandJointPositions(const VectorX& q) { impl_->Command(impl_->CheckedPositions(q, "CommandJointPositions")); }

void Simulator::CommandJointPositions(const std::map<std::string, double>& q) {
  impl_->Command(impl_->CheckedPositions(impl_->Merge(impl_->q_cmd, q), "CommandJointPositions"));
}

void Simulator::SetActuatorFaults(const ActuatorFaults& faults) {
  if (!(faults.lag_s >= 0) || !std::isfinite(faults.lag_s) || !std::isfinite(faults.bias))
    Throw("actuator faults: lag {} s must be >= 0 and bias {} finite", faults.lag_s, faults.bias);
  int stuck = -1;
  if (!faults.stuck_joint.empty()) {
    const auto& names = impl_->joint_names;
    const auto it = std::find(names.begin(), names.end(), faults.stuck_joint);
    if (it == names.end()) Throw("actuator faults: stuck joint '{}' is not a joint of the robot", faults.stuck_joint);
    stuck = static_cast<int>(it - names.begin());
    impl_->stuck_target = impl_->target.size() ? impl_->target[stuck] : impl_->q_cmd[stuck];
  }
  impl_->faults = faults;
  impl_->stuck = stuck;
  impl_->Command(impl_->q_cmd);
}

VectorX Simulator::CommandedJointPositions() const { return impl_->q_cmd; }
VectorX Simulator::JointPositions() const { return impl_->Positions(); }

std::map<std::string, double> Simulator::JointPositionMap() const {
  std::map<std::string, double> out;
  const VectorX q = impl_->Positions();
  for (int i = 0; i < q.size(); ++i) out[impl_->joint_names[i]] = q[i];
  return out;
}

VectorX Simulator::JointVelocities() const {
  VectorX v(impl_->dof_adr.size());
  for (size_t i = 0; i < impl_->dof_adr.size(); ++i) v[i] = impl_->d->qvel[impl_->dof_adr[i]];
  return v;
}

double Simulator::TrackingError() const {
  return impl_->q_cmd.size() ? (impl_->Positions() - impl_->q_cmd).cwiseAbs().maxCoeff() : 0.0;
}

SettleResult Simulator::SettleAt(const VectorX& q, double max_time) {
  CommandJointPositions(q);
  const double start = time();
  SettleResult result;
  auto settled = [&] {
    return TrackingError() < impl_->options.settle_position_tolerance &&
           (JointVelocities().size() == 0 || JointVelocities().cwiseAbs().maxCoeff() < impl_->options.settle_velocity_tolerance);
  };
  while (!(result.settled = settled()) && time() - start < max_time) Step(1);
  result.elapsed = time() - start;
  result.max_error = TrackingError();
  return result;
}

void Simulator::SetJointPositions(const VectorX& q) { impl_->Teleport(impl_->CheckedPositions(q, "SetJointPositions")); }

void Simulator::SetJointPositions(const std::map<std::string, double>& q) {
  impl_->Teleport(impl_->CheckedPositions(impl_->Merge(impl_->Positions(), q), "SetJointPositions"));
}

const CameraIntrinsics& Simulator::Intrinsics(SimCamera camera) const { return impl_->Intrinsics(camera); }
std::pair<double, double> Simulator::ClippingPlanes(SimCamera camera) const { return impl_->Clipping(camera); }

Pose Simulator::TrueCameraPose(SimCamera camera) const {
  impl_->EnsureFresh();
  const int id = impl_->camera_id[int(camera)];
  Pose X = PoseFromMujoco(impl_->d->cam_xpos + 3 * id, impl_->d->cam_xmat + 9 * id);
  X.linear() = X.linear() * kOpticalToMujoco;
  return X;
}

Pose Simulator::ReportedCameraPose(SimCamera camera) const {
  if (camera != SimCamera::kDepth) {
    Throw("ReportedCameraPose: only the pedestal camera has a reported pose; the wrist camera's comes from the "
          "robot's nominal kinematics");
  }
  return TrueCameraPose(camera) * impl_->scene.depth_camera.calibration_error;
}

ImageU8 Simulator::RenderRgb(SimCamera camera) {
  ImageU8 rgb;
  impl_->RenderCamera(camera, &rgb, nullptr, false);
  return rgb;
}

ImageF Simulator::RenderDepth(SimCamera camera, bool with_noise) {
  ImageF depth;
  impl_->RenderCamera(camera, nullptr, &depth, with_noise);
  return depth;
}

RgbdImage Simulator::RenderRgbd(SimCamera camera, bool with_noise) {
  RgbdImage out;
  impl_->RenderCamera(camera, &out.rgb, &out.depth, with_noise);
  return out;
}

ImageU8 Simulator::RenderOverview(int width, int height) {
  Impl& s = *impl_;
  if (width <= 0 || height <= 0 || width > s.offscreen_width || height > s.offscreen_height) {
    Throw("overview size {}x{} px must be positive and at most the offscreen buffer {}x{}", width, height, s.offscreen_width,
          s.offscreen_height);
  }
  s.EnsureRenderer();
  s.gl->MakeCurrent();
  s.EnsureFresh();
  int k = std::max(1, s.options.overview_supersampling);
  while (k > 1 && (width * k > s.offscreen_width || height * k > s.offscreen_height)) --k;
  const int W = width * k, H = height * k;

  // A free camera in front of and to the left of the robot, looking at the table.
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  const Vector3 table = s.scene.table.X_WT.translation();
  cam.lookat[0] = 0.5 * table.x();
  cam.lookat[1] = 0.5 * table.y();
  cam.lookat[2] = 0.5 * (table.z() + s.scene.table.size.z() / 2);
  cam.distance = 2.6 + 0.5 * s.scene.table.size.y();
  cam.azimuth = 215;
  cam.elevation = -28;
  mjv_updateScene(s.m, s.d, &s.opt, nullptr, &cam, mjCAT_ALL, &s.scn);
  s.scn.flags[mjRND_SHADOW] = 1;
  s.scn.flags[mjRND_SKYBOX] = 1;
  mjr_setBuffer(mjFB_OFFSCREEN, &s.con);
  const mjrRect viewport{0, 0, W, H};
  mjr_render(viewport, &s.scn, &s.con);
  s.rgb_raw.resize(size_t(W) * H * 3);
  mjr_readPixels(s.rgb_raw.data(), nullptr, viewport, &s.con);

  // Flip rows and average k x k blocks.
  ImageU8 out(width, height, 3);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < k; ++dy) {
          const unsigned char* row = s.rgb_raw.data() + size_t(H - 1 - (v * k + dy)) * W * 3;
          for (int dx = 0; dx < k; ++dx) sum += row[(u * k + dx) * 3 + c];
        }
        out.at(u, v, c) = std::uint8_t((sum + k * k / 2) / (k * k));
      }
    }
  }
  return out;
}

std::string Simulator::gl_backend() {
  impl_->EnsureRenderer();
  return to_string(impl_->gl->backend());
}

std::vector<ObjectTruth> Simulator::Objects() const {
  const Impl& s = *impl_;
  s.EnsureFresh();
  std::vector<ObjectTruth> out;
  for (size_t i = 0; i < s.scene.objects.size(); ++i) {
    const SceneObject& o = s.scene.objects[i];
    const int g = s.object_geom[i];
    ObjectTruth t;
    t.name = o.name;
    t.shape = o.shape;
    t.size = o.size;
    t.X_WO = PoseFromMujoco(s.d->geom_xpos + 3 * g, s.d->geom_xmat + 9 * g);
    WorldBox(t.shape, t.size, t.X_WO, &t.box_min_W, &t.box_max_W);
    out.push_back(std::move(t));
  }
  return out;
}

ObjectTruth Simulator::Table() const {
  const Impl& s = *impl_;
  s.EnsureFresh();
  ObjectTruth t;
  t.name = "table";
  t.shape = ObjectShape::kBox;
  t.size = s.scene.table.size;
  t.X_WO = PoseFromMujoco(s.d->geom_xpos + 3 * s.table_geom, s.d->geom_xmat + 9 * s.table_geom);
  WorldBox(t.shape, t.size, t.X_WO, &t.box_min_W, &t.box_max_W);
  return t;
}

Pose Simulator::TrueLinkPose(const std::string& link) const {
  const Impl& s = *impl_;
  const int body = mj_name2id(s.m, mjOBJ_BODY, link.c_str());
  if (body < 0 || !s.truth.FindLink(link)) Throw("TrueLinkPose: '{}' is not a link of robot '{}'", link, s.truth.name());
  s.EnsureFresh();
  return PoseFromMujoco(s.d->xpos + 3 * body, s.d->xmat + 9 * body);
}

Pose Simulator::TrueEndEffectorPose() const {
  const Impl& s = *impl_;
  s.EnsureFresh();
  return PoseFromMujoco(s.d->xpos + 3 * s.tip_body, s.d->xmat + 9 * s.tip_body);
}

std::vector<RobotContact> Simulator::CurrentRobotContacts() const {
  impl_->EnsureFresh();
  return impl_->RobotContacts();
}

const CollisionMonitor& Simulator::collision_monitor() const { return impl_->monitor; }
void Simulator::ResetCollisionMonitor() { impl_->monitor.Reset(); }

void Simulator::SetOccluderPose(const Pose& X_WO) {
  Impl& s = *impl_;
  if (s.occluder_mocap < 0) Throw("SetOccluderPose: the scene has no occluder (scene.occluder.enabled is false)");
  const Vector3 p = X_WO.translation();
  const Eigen::Quaterniond q(X_WO.rotation());
  double* pos = s.d->mocap_pos + 3 * s.occluder_mocap;
  double* quat = s.d->mocap_quat + 4 * s.occluder_mocap;
  for (int i = 0; i < 3; ++i) pos[i] = p[i];
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  s.fresh = false;  // the next render or query runs the kinematics, which place mocap bodies
}

std::optional<RayHit> Simulator::CastRay(const Vector3& p_W, const Vector3& dir_W, const std::string& exclude_link) const {
  const Impl& s = *impl_;
  if (!(dir_W.norm() > 0) || !p_W.allFinite()) Throw("CastRay: ray from {} along {} is invalid", ToString(p_W), ToString(dir_W));
  int exclude = -1;
  if (!exclude_link.empty()) {
    exclude = mj_name2id(s.m, mjOBJ_BODY, exclude_link.c_str());
    if (exclude < 0) Throw("CastRay: '{}' is not a link of the robot", exclude_link);
  }
  s.EnsureFresh();
  const Vector3 u = dir_W.normalized();
  int geom = -1;
  const mjtNum t = mj_ray(s.m, s.d, p_W.data(), u.data(), nullptr, 1, exclude, &geom);
  if (t < 0 || geom < 0) return std::nullopt;
  const char* name = mj_id2name(s.m, mjOBJ_GEOM, geom);
  return RayHit{t, name ? name : ""};
}

}  // namespace vsrrt
