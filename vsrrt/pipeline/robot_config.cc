#include "vsrrt/pipeline/robot_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/kinematic_chain.h"
#include "vsrrt/robot/srdf.h"

namespace vsrrt {
namespace fs = std::filesystem;

namespace {

// A path of the config: package:// URIs as they are, others against the config's folder.
// A string field that names something (a file, a link, a group): empty is bad input.
std::string ReadName(const YAML::Node& node, const std::string& key, const std::string& context) {
  std::string name = ReadField<std::string>(node, key, context);
  if (name.empty()) Throw("{}: field '{}' is empty", context, key);
  return name;
}

std::string ConfigPath(const std::string& value, const std::string& dir) {
  if (value.rfind("package://", 0) == 0 || fs::path(value).is_absolute()) return value;
  return (fs::path(dir) / value).lexically_normal().string();
}

// The camera frame the URDF lacks, fixed to a link: {parent, xyz [m], rpy_deg [deg]}.
AddedLink ReadMount(const YAML::Node& node, const std::string& link, const std::string& context) {
  CheckFields(node, {"parent", "xyz", "rpy_deg"}, context);
  AddedLink added;
  added.name = link;
  added.parent = ReadField<std::string>(node, "parent", context);
  const Vector3 xyz = node["xyz"] ? ReadVector3(node, "xyz", context) : Vector3::Zero();
  const Vector3 rpy = node["rpy_deg"] ? Vector3(ReadVector3(node, "rpy_deg", context) * kDegToRad) : Vector3::Zero();
  added.X_PL = MakePose(xyz, rpy);
  return added;
}

// The links the self-filter's arms name, from the mission section (as SegmentationParams reads them).
std::vector<std::pair<std::string, std::string>> SelfFilterArms(const YAML::Node& mission) {
  std::vector<std::pair<std::string, std::string>> arms;
  if (!mission || !mission.IsMap() || !mission["perception"] || !mission["perception"]["self_filter"]) return arms;
  const YAML::Node list = mission["perception"]["self_filter"]["arms"];
  if (!list || !list.IsSequence()) return arms;
  for (const YAML::Node& arm : list)
    if (arm.IsMap() && arm["base_link"] && arm["tip_link"])
      arms.emplace_back(arm["base_link"].as<std::string>(), arm["tip_link"].as<std::string>());
  return arms;
}

}  // namespace

std::string DefaultRobotConfigPath() { return DataDir() + "/configs/robots/baxter.yaml"; }

RobotConfig LoadRobotConfig(const std::string& path, const std::vector<std::string>& extra_package_paths) {
  const std::string file = ResolveDataPath(path);
  const YAML::Node root = LoadYamlFile(file);
  if (!root.IsMap()) Throw("{}: a robot config must be a map of fields (urdf, srdf, planning_group, ...)", file);
  CheckFields(root,
              {"name", "urdf", "srdf", "package_paths", "planning_group", "arm_base_link", "wrist_camera", "scene",
               "scene_generator", "mission"},
              file);
  const std::string dir = fs::path(file).parent_path().string();
  RobotConfig c;
  c.file = file;
  c.name = ReadFieldOr<std::string>(root, "name", file, fs::path(file).stem().string());
  c.description.urdf = ConfigPath(ReadName(root, "urdf", file), dir);
  if (root["srdf"]) c.description.srdf = ConfigPath(ReadName(root, "srdf", file), dir);
  c.description.package_path.paths = extra_package_paths;
  if (const YAML::Node paths = root["package_paths"]) {
    if (!paths.IsSequence()) Throw("{}: field 'package_paths' must be a list of folders", file);
    for (std::size_t i = 0; i < paths.size(); ++i) {
      if (!paths[i].IsScalar()) Throw("{}: package_paths[{}] must be a folder, got '{}'", file, i, YAML::Dump(paths[i]));
      c.description.package_path.paths.push_back(ConfigPath(paths[i].as<std::string>(), dir));
    }
  }
  c.planning_group = ReadName(root, "planning_group", file);
  c.arm_base_link = ReadName(root, "arm_base_link", file);

  // The wrist camera: the struct defaults (640 x 400, fx = fy = 404), then the config's fields.
  const YAML::Node camera = root["wrist_camera"];
  const std::string camera_ctx = file + ": wrist_camera";
  if (!camera || !camera.IsMap()) Throw("{}: missing field 'wrist_camera' (its link, and its mount if the URDF lacks it)", file);
  c.wrist_camera = DefaultSceneStructs().wrist_camera;
  c.wrist_camera.link = ReadName(camera, "link", camera_ctx);
  YAML::Node intrinsics = YAML::Clone(camera);
  intrinsics.remove("mount");
  ReadWristCameraSpec(intrinsics, camera_ctx, &c.wrist_camera);
  if (const YAML::Node mount = camera["mount"])
    c.description.added_links.push_back(ReadMount(mount, c.wrist_camera.link, camera_ctx + ".mount"));

  c.scene = ConfigPath(ReadName(root, "scene", file), dir);
  c.scene_generator = ParseSceneGeneratorParams(root["scene_generator"], file + ": scene_generator");
  c.mission = root["mission"] ? YAML::Clone(root["mission"]) : YAML::Node(YAML::NodeType::Map);
  if (!c.mission.IsMap()) Throw("{}: field 'mission' must be a map of parameter sections", file);
  return c;
}

RobotDescription LoadRobotConfigDescription(const RobotConfig& c) {
  RobotDescription d = WithErrorContext(c.file, [&] { return LoadRobotDescription(c.description); });
  const RobotModel& model = *d.model;
  const auto link = [&](const std::string& name, const std::string& field) {
    if (!model.FindLink(name)) Throw("{}: field '{}': link '{}' is not in the URDF '{}' ({})", c.file, field, name, model.name(), d.urdf_path);
  };
  link(c.arm_base_link, "arm_base_link");
  link(c.wrist_camera.link, "wrist_camera.link");
  WithErrorContext(c.file + ": wrist_camera.link", [&] { KinematicChain(model, c.arm_base_link, c.wrist_camera.link); });
  if (!d.has_srdf()) Throw("{}: field 'srdf' is missing: the planning group comes from the robot's SRDF", c.file);
  const std::vector<int> group = WithErrorContext(c.file + ": planning_group", [&] {
    return ResolveGroupJoints(d.srdf, model, c.planning_group);
  });
  const KinematicChain chain(model, c.arm_base_link, c.wrist_camera.link);
  for (int k : chain.movable_indices())
    if (std::find(group.begin(), group.end(), k) == group.end())
      Throw("{}: field 'planning_group': group '{}' does not move joint '{}', which moves the camera link '{}'", c.file,
            c.planning_group, model.movable_joint_names()[k], c.wrist_camera.link);
  for (const auto& [base, tip] : SelfFilterArms(c.mission)) {
    link(base, "mission.perception.self_filter.arms base_link");
    link(tip, "mission.perception.self_filter.arms tip_link");
  }
  return d;
}

void PlaceRobot(const RobotConfig& c, Scene* scene) {
  scene->robot.urdf = c.description.urdf;
  scene->robot.package_path = c.description.package_path;
  scene->robot.added_links = c.description.added_links;
  scene->robot.arm_chain_base = c.arm_base_link;
  scene->robot.arm_chain_tip = c.wrist_camera.link;
  scene->wrist_camera = c.wrist_camera;
}

Scene RobotBaseScene(const RobotConfig& c) {
  Scene scene = DefaultSceneStructs();
  PlaceRobot(c, &scene);
  return scene;
}

Scene RobotDefaultScene(const RobotConfig& c) { return LoadScene(c.scene, RobotBaseScene(c)); }

nlohmann::json ToJson(const RobotConfig& c) {
  return {{"name", c.name},
          {"file", c.file},
          {"urdf", c.description.urdf},
          {"srdf", c.description.srdf},
          {"package_paths", c.description.package_path.paths},
          {"planning_group", c.planning_group},
          {"arm_base_link", c.arm_base_link},
          {"camera_link", c.wrist_camera.link}};
}

}  // namespace vsrrt
