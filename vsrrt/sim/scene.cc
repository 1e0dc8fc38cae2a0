#include "vsrrt/sim/scene.h"

#include <cmath>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {
namespace {

double ReadPositive(const YAML::Node& node, const std::string& key, const std::string& context, double fallback) {
  const double value = ReadFieldOr<double>(node, key, context, fallback);
  if (!std::isfinite(value) || value <= 0) Throw("{}: field '{}' must be a positive number, got {}", context, key, value);
  return value;
}

Vector3 ReadPositive3(const YAML::Node& node, const std::string& key, const std::string& context) {
  const Vector3 v = ReadVector3(node, key, context);
  if ((v.array() <= 0).any()) Throw("{}: field '{}' must have positive entries, got {}", context, key, ToString(v));
  return v;
}

// Optical frame (z forward, x right, y down) at `eye` looking at `target`, with world z up in the image.
Pose LookAt(const Vector3& eye, const Vector3& target, const std::string& context) {
  if ((target - eye).norm() < 1e-9) Throw("{}: 'position' and 'look_at' coincide at {}", context, ToString(eye));
  const Vector3 z = (target - eye).normalized();
  Vector3 x = z.cross(Vector3::UnitZ());
  if (x.norm() < 1e-6) x = Vector3::UnitY().cross(z);  // looking straight down or up
  x.normalize();
  const Vector3 y = z.cross(x);
  Pose X = Pose::Identity();
  X.linear().col(0) = x;
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = eye;
  return X;
}

Pose ReadPose(const YAML::Node& node, const std::string& context) {
  CheckFields(node, {"position", "rpy_deg"}, context);
  const Vector3 p = ReadVector3(node, "position", context);
  const Vector3 rpy = node["rpy_deg"] ? Vector3(ReadVector3(node, "rpy_deg", context) * kDegToRad) : Vector3::Zero();
  return MakePose(p, rpy);
}

void ReadTable(const YAML::Node& node, const std::string& context, TableSpec* table) {
  if (!node) return;
  CheckFields(node, {"center", "size", "yaw_deg", "leg_height", "texture_seed"}, context);
  if (node["size"]) table->size = ReadPositive3(node, "size", context);
  const Vector3 center = node["center"] ? ReadVector3(node, "center", context) : Vector3(table->X_WT.translation());
  const double yaw = ReadFieldOr<double>(node, "yaw_deg", context, 0.0) * kDegToRad;
  table->X_WT = MakePose(center, {0, 0, yaw});
  table->leg_height = ReadPositive(node, "leg_height", context, table->leg_height);
  table->texture_seed = ReadFieldOr<std::uint32_t>(node, "texture_seed", context, table->texture_seed);
}

SceneObject ReadObject(const YAML::Node& node, const std::string& context, const TableSpec& table) {
  CheckFields(node, {"name", "shape", "size", "diameter", "height", "position", "yaw_deg", "texture_seed"}, context);
  SceneObject object;
  object.name = ReadField<std::string>(node, "name", context);
  const std::string shape = ReadFieldOr<std::string>(node, "shape", context, "box");
  if (shape == "box") {
    object.shape = ObjectShape::kBox;
    object.size = ReadPositive3(node, "size", context);
  } else if (shape == "cylinder") {
    object.shape = ObjectShape::kCylinder;
    const double d = ReadPositive(node, "diameter", context, 0.08);
    object.size = {d, d, ReadPositive(node, "height", context, 0.12)};
  } else {
    Throw("{}: field 'shape' = '{}' is not one of: box, cylinder", context, shape);
  }
  // position: [x, y] stands the object on the table; [x, y, z] places its centre.
  const YAML::Node pos = node["position"];
  if (!pos || !pos.IsSequence() || (pos.size() != 2 && pos.size() != 3))
    Throw("{}: field 'position' must be [x, y] (on the table) or [x, y, z] (centre), got '{}'", context,
          pos ? YAML::Dump(pos) : std::string("nothing"));
  Vector3 p;
  for (size_t i = 0; i < pos.size(); ++i) {
    try {
      p[i] = pos[i].as<double>();
    } catch (const YAML::Exception&) {
      Throw("{}: field 'position' must hold numbers, got '{}'", context, YAML::Dump(pos));
    }
    if (!std::isfinite(p[i])) Throw("{}: field 'position' has a non-finite value", context);
  }
  if (pos.size() == 2) p.z() = table.top_z() + object.size.z() / 2;
  object.X_WO = MakePose(p, {0, 0, ReadFieldOr<double>(node, "yaw_deg", context, 0.0) * kDegToRad});
  object.texture_seed = ReadFieldOr<std::uint32_t>(node, "texture_seed", context, 0);
  return object;
}

void ReadDepthCamera(const YAML::Node& node, const std::string& context, DepthCameraSpec* camera) {
  if (!node) return;
  CheckFields(node,
              {"width", "height", "hfov_deg", "position", "look_at", "rpy_deg", "z_near", "z_far", "noise",
               "calibration_error"},
              context);
  const int width = ReadFieldOr<int>(node, "width", context, camera->intrinsics.width);
  const int height = ReadFieldOr<int>(node, "height", context, camera->intrinsics.height);
  if (width < 16 || height < 16 || width > 4096 || height > 4096)
    Throw("{}: image size {}x{} is outside 16..4096", context, width, height);
  const double hfov = ReadFieldOr<double>(node, "hfov_deg", context, camera->intrinsics.horizontal_fov() / kDegToRad);
  if (!(hfov > 1 && hfov < 170)) Throw("{}: field 'hfov_deg' = {} is outside (1, 170)", context, hfov);
  camera->intrinsics = CameraIntrinsics::FromHorizontalFov(width, height, hfov * kDegToRad);
  if (node["position"]) {
    const Vector3 eye = ReadVector3(node, "position", context);
    if (node["look_at"])
      camera->X_WC = LookAt(eye, ReadVector3(node, "look_at", context), context);
    else if (node["rpy_deg"])
      camera->X_WC = MakePose(eye, ReadVector3(node, "rpy_deg", context) * kDegToRad);
    else
      Throw("{}: give 'look_at' or 'rpy_deg' with 'position'", context);
  }
  camera->z_near = ReadPositive(node, "z_near", context, camera->z_near);
  camera->z_far = ReadPositive(node, "z_far", context, camera->z_far);
  if (camera->z_far <= camera->z_near) Throw("{}: z_far {} must exceed z_near {}", context, camera->z_far, camera->z_near);
  if (const YAML::Node n = node["noise"]) {
    const std::string c = context + ".noise";
    CheckFields(n, {"enabled", "sigma_base_mm", "sigma_quadratic_mm", "dropout", "seed"}, c);
    camera->noise.enabled = ReadFieldOr<bool>(n, "enabled", c, true);
    camera->noise.sigma_base = ReadFieldOr<double>(n, "sigma_base_mm", c, camera->noise.sigma_base * 1e3) * 1e-3;
    camera->noise.sigma_quadratic =
        ReadFieldOr<double>(n, "sigma_quadratic_mm", c, camera->noise.sigma_quadratic * 1e3) * 1e-3;
    camera->noise.dropout = ReadFieldOr<double>(n, "dropout", c, camera->noise.dropout);
    camera->noise.seed = ReadFieldOr<std::uint64_t>(n, "seed", c, camera->noise.seed);
    if (!(camera->noise.dropout >= 0 && camera->noise.dropout < 1))
      Throw("{}: field 'dropout' = {} is outside [0, 1)", c, camera->noise.dropout);
    if (!(camera->noise.sigma_base >= 0) || !(camera->noise.sigma_quadratic >= 0))
      Throw("{}: noise sigmas must be >= 0", c);
  }
  if (const YAML::Node e = node["calibration_error"]) {
    const std::string c = context + ".calibration_error";
    CheckFields(e, {"translation_mm", "rotation_deg"}, c);
    const Vector3 t = e["translation_mm"] ? Vector3(ReadVector3(e, "translation_mm", c) * 1e-3) : Vector3::Zero();
    const Vector3 r = e["rotation_deg"] ? Vector3(ReadVector3(e, "rotation_deg", c) * kDegToRad) : Vector3::Zero();
    camera->calibration_error = MakePose(t, r);
  }
}

}  // namespace

void ReadWristCameraSpec(const YAML::Node& node, const std::string& context, WristCameraSpec* camera) {
  if (!node) return;
  CheckFields(node, {"link", "width", "height", "fx", "fy", "cx", "cy", "distortion", "z_near", "z_far"}, context);
  camera->link = ReadFieldOr<std::string>(node, "link", context, camera->link);
  CameraIntrinsics& k = camera->intrinsics;
  k.width = ReadFieldOr<int>(node, "width", context, k.width);
  k.height = ReadFieldOr<int>(node, "height", context, k.height);
  if (k.width < 16 || k.height < 16 || k.width > 4096 || k.height > 4096)
    Throw("{}: image size {}x{} is outside 16..4096", context, k.width, k.height);
  k.fx = ReadPositive(node, "fx", context, k.fx);
  k.fy = ReadPositive(node, "fy", context, k.fy);
  k.cx = ReadFieldOr<double>(node, "cx", context, k.width / 2.0);
  k.cy = ReadFieldOr<double>(node, "cy", context, k.height / 2.0);
  if (const YAML::Node d = node["distortion"]) {
    if (!d.IsSequence() || d.size() > 5)
      Throw("{}: field 'distortion' must be [k1, k2, p1, p2, k3] (up to 5 numbers), got '{}'", context, YAML::Dump(d));
    double c[5] = {0, 0, 0, 0, 0};
    for (size_t i = 0; i < d.size(); ++i) c[i] = d[i].as<double>();
    k.k1 = c[0], k.k2 = c[1], k.p1 = c[2], k.p2 = c[3], k.k3 = c[4];
  }
  camera->z_near = ReadPositive(node, "z_near", context, camera->z_near);
  camera->z_far = ReadPositive(node, "z_far", context, camera->z_far);
}

namespace {

void ReadRobot(const YAML::Node& node, const std::string& context, RobotSpec* robot) {
  if (!node) return;
  CheckFields(node, {"urdf", "initial_q", "kinematic_error", "arm_chain_base", "arm_chain_tip"}, context);
  robot->urdf = ReadFieldOr<std::string>(node, "urdf", context, robot->urdf);
  robot->arm_chain_base = ReadFieldOr<std::string>(node, "arm_chain_base", context, robot->arm_chain_base);
  robot->arm_chain_tip = ReadFieldOr<std::string>(node, "arm_chain_tip", context, robot->arm_chain_tip);
  if (const YAML::Node q = node["initial_q"]) {
    if (!q.IsMap()) Throw("{}: field 'initial_q' must map joint names to angles [rad]", context);
    for (const auto& kv : q) {
      const std::string joint = kv.first.as<std::string>();
      const double value = ReadField<double>(q, joint, context + ".initial_q");
      if (!std::isfinite(value)) Throw("{}.initial_q: joint '{}' has a non-finite value", context, joint);
      robot->initial_q[joint] = value;
    }
  }
  if (const YAML::Node e = node["kinematic_error"])
    robot->kinematic_error = ParseKinematicError(e, context + ".kinematic_error");
}

}  // namespace

Scene DefaultSceneStructs() {
  Scene scene;
  scene.robot.kinematic_error = DefaultKinematicError();
  scene.wrist_camera.intrinsics.width = 640;
  scene.wrist_camera.intrinsics.height = 400;
  scene.wrist_camera.intrinsics.fx = scene.wrist_camera.intrinsics.fy = 404;
  scene.wrist_camera.intrinsics.cx = 320;
  scene.wrist_camera.intrinsics.cy = 200;
  return scene;
}

Scene LoadScene(const std::string& path) { return LoadScene(path, DefaultSceneStructs()); }

// The try covers the whole function: a yaml-cpp exception the field checks let through is bad input too.
Scene LoadScene(const std::string& path, const Scene& base) try {
  const std::string resolved = ResolveDataPath(path);
  const YAML::Node root = LoadYamlFile(resolved);
  const std::string file = resolved;
  CheckFields(root, {"name", "floor_z", "robot", "table", "objects", "target", "goal", "depth_camera", "wrist_camera"},
              file);
  Scene scene = base;
  scene.objects.clear();
  scene.target.clear();
  scene.source = resolved;
  scene.name = ReadFieldOr<std::string>(root, "name", file, scene.name);
  scene.floor_z = ReadFieldOr<double>(root, "floor_z", file, scene.floor_z);
  ReadRobot(root["robot"], file + ": robot", &scene.robot);
  ReadTable(root["table"], file + ": table", &scene.table);
  if (const YAML::Node objects = root["objects"]) {
    if (!objects.IsSequence()) Throw("{}: field 'objects' must be a list", file);
    std::set<std::string> names;
    for (size_t i = 0; i < objects.size(); ++i) {
      SceneObject object = ReadObject(objects[i], fmt::format("{}: objects[{}]", file, i), scene.table);
      if (!names.insert(object.name).second) Throw("{}: objects[{}]: name '{}' is used twice", file, i, object.name);
      scene.objects.push_back(object);
    }
  }
  scene.target = ReadFieldOr<std::string>(root, "target", file, scene.objects.empty() ? "" : scene.objects[0].name);
  const SceneObject* target = nullptr;
  for (const auto& o : scene.objects)
    if (o.name == scene.target) target = &o;
  if (!scene.target.empty() && !target) Throw("{}: field 'target' = '{}' names no object", file, scene.target);

  // goal: an explicit camera pose, or a view straight down onto the target from a standoff.
  if (const YAML::Node goal = root["goal"]) {
    const std::string c = file + ": goal";
    if (goal["look_at_target"]) {
      CheckFields(goal, {"look_at_target"}, c);
      const YAML::Node look = goal["look_at_target"];
      CheckFields(look, {"standoff", "yaw_deg"}, c + ".look_at_target");
      if (!target) Throw("{}: 'look_at_target' needs a 'target' object", c);
      const double standoff = ReadPositive(look, "standoff", c + ".look_at_target", 0.3);
      const double yaw = ReadFieldOr<double>(look, "yaw_deg", c + ".look_at_target", 0.0) * kDegToRad;
      scene.goal_X_WC = TopDownView(*target, standoff, yaw);
    } else {
      scene.goal_X_WC = ReadPose(goal, c);
    }
  } else if (target) {
    scene.goal_X_WC = TopDownView(*target, 0.3, 0.0);
  }
  ReadDepthCamera(root["depth_camera"], file + ": depth_camera", &scene.depth_camera);
  ReadWristCameraSpec(root["wrist_camera"], file + ": wrist_camera", &scene.wrist_camera);
  return scene;
} catch (const YAML::Exception& e) {
  ThrowYamlError(path, e);
}

Pose TopDownView(const SceneObject& target, double standoff, double yaw) {
  // Camera z points down (-z world); at yaw 0 image x is world +y and image y (down) world +x, so the
  // hand's x axis points away from the robot: the pose an arm beside the table reaches over all of it.
  const Vector3 top = target.X_WO.translation() + Vector3(0, 0, target.size.z() / 2);
  Pose X = Pose::Identity();
  X.linear() = AxisAngle(Vector3::UnitZ(), yaw) * RotationFromRpy({M_PI, 0, M_PI / 2});
  X.translation() = top + Vector3(0, 0, standoff);
  return X;
}

std::string DefaultScenePath() { return DataDir() + "/scenes/tabletop.yaml"; }

}  // namespace vsrrt
