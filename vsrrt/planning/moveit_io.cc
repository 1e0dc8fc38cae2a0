#include "vsrrt/planning/moveit_io.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {

namespace {

std::string Keys(const YAML::Node& node) {
  if (!node.IsMap()) return node.IsSequence() ? "(a list)" : "(a scalar)";
  std::string keys;
  for (const auto& kv : node) keys += (keys.empty() ? "" : ", ") + YAML::Dump(kv.first);
  return keys.empty() ? "(none)" : keys;
}

// A scalar as text (names, ids, types); a list or a map there is bad input.
std::string Text(const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar()) Throw("{}: expected a name (text), got '{}'", where, YAML::Dump(node));
  return node.Scalar();
}

// A node that must be a map of fields.
YAML::Node Map(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) Throw("{}: must be a map of fields, got '{}'", where, YAML::Dump(node));
  return node;
}

double Number(const YAML::Node& node, const std::string& where) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Throw("{}: '{}' is not a number", where, YAML::Dump(node));
  }
  if (!std::isfinite(v)) Throw("{}: value {} is not finite", where, v);
  return v;
}

// [a, b, c, ...] or {x: a, y: b, z: c, (w: d)}.
std::vector<double> Numbers(const YAML::Node& node, const std::vector<const char*>& map_keys, const std::string& where) {
  std::vector<double> out;
  if (node.IsSequence()) {
    if (node.size() != map_keys.size())
      Throw("{}: expected {} numbers, got '{}'", where, map_keys.size(), YAML::Dump(node));
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(Number(node[i], where));
  } else if (node.IsMap()) {
    for (const char* k : map_keys) {
      if (!node[k]) Throw("{}: missing '{}'", where, k);
      out.push_back(Number(node[k], where + "." + k));
    }
  } else {
    Throw("{}: expected a list or a map, got '{}'", where, YAML::Dump(node));
  }
  return out;
}

Pose ReadRosPose(const YAML::Node& node, const std::string& where) {
  Pose X = Pose::Identity();
  if (!node.IsMap()) Throw("{}: a pose must be a map with position and orientation", where);
  if (node["position"]) {
    const auto p = Numbers(node["position"], {"x", "y", "z"}, where + ".position");
    X.translation() = Vector3(p[0], p[1], p[2]);
  }
  if (node["orientation"]) {
    const auto q = Numbers(node["orientation"], {"x", "y", "z", "w"}, where + ".orientation");
    const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    if (quat.norm() < 1e-9) Throw("{}.orientation has zero norm", where);
    X.linear() = quat.normalized().toRotationMatrix();
  }
  return X;
}

void CheckFrame(const YAML::Node& object, const std::string& where) {
  if (!object["header"] || !Map(object["header"], where + ".header")["frame_id"]) return;
  std::string frame = Text(object["header"]["frame_id"], where + ".header.frame_id");
  if (!frame.empty() && frame[0] == '/') frame = frame.substr(1);
  if (!frame.empty() && frame != "world" && frame != "base")
    Throw("{}: frame '{}' is not supported (objects must be in 'world' = 'base')", where, frame);
}

std::map<std::string, double> ReadJointState(const YAML::Node& js, const std::string& where) {
  std::map<std::string, double> out;
  if (!js) return out;
  Map(js, where + ".joint_state");
  const YAML::Node names = js["name"], positions = js["position"];
  if (!names && !positions) return out;
  if (!names || !names.IsSequence() || !positions || !positions.IsSequence())
    Throw("{}: joint_state needs lists 'name' and 'position'", where);
  if (positions.size() == 0 && names.size() > 0) return out;  // names only: no positions given
  if (names.size() != positions.size())
    Throw("{}: joint_state has {} names but {} positions", where, names.size(), positions.size());
  for (std::size_t i = 0; i < names.size(); ++i)
    out[Text(names[i], fmt::format("{}.name[{}]", where, i))] =
        Number(positions[i], fmt::format("{}.position[{}]", where, i));
  return out;
}

}  // namespace

MoveItScene ParseMoveItScene(const YAML::Node& node, const std::string& context, double padding) {
  if (!node.IsMap() || !node["world"] || !node["world"].IsMap() || !node["world"]["collision_objects"])
    Throw("{}: not a MoveIt PlanningScene: no 'world.collision_objects' (top-level keys: {})", context, Keys(node));
  MoveItScene scene;
  if (node["name"]) scene.name = Text(node["name"], context + ": name");
  if (node["robot_state"])
    scene.robot_state =
        ReadJointState(Map(node["robot_state"], context + ": robot_state")["joint_state"], context + ": robot_state");
  if (const YAML::Node acm = node["allowed_collision_matrix"];
      acm && Map(acm, context + ": allowed_collision_matrix")["entry_names"] && acm["entry_values"]) {
    const YAML::Node names = acm["entry_names"], values = acm["entry_values"];
    if (!names.IsSequence() || !values.IsSequence() || values.size() != names.size())
      Throw("{}: allowed_collision_matrix has {} entry_names but {} rows of entry_values", context,
            names.IsSequence() ? names.size() : 0, values.IsSequence() ? values.size() : 0);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!values[i].IsSequence() || values[i].size() != names.size())
        Throw("{}: allowed_collision_matrix row {} does not have {} values", context, i, names.size());
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        bool allowed = false;
        try {
          allowed = values[i][j].as<bool>();
        } catch (const YAML::Exception&) {
          Throw("{}: allowed_collision_matrix[{}][{}] is not a boolean", context, i, j);
        }
        if (allowed)
          scene.allowed_collisions.emplace_back(Text(names[i], context + ": allowed_collision_matrix.entry_names"),
                                                Text(names[j], context + ": allowed_collision_matrix.entry_names"));
      }
    }
  }
  const YAML::Node objects = node["world"]["collision_objects"];
  if (!objects.IsSequence()) Throw("{}: 'world.collision_objects' must be a list", context);
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node o = Map(objects[i], fmt::format("{}: collision_objects[{}]", context, i));
    const std::string id = o["id"] ? Text(o["id"], fmt::format("{}: collision_objects[{}].id", context, i))
                                   : fmt::format("object_{}", i);
    const std::string where = fmt::format("{}: collision_objects[{}] ('{}')", context, i, id);
    CheckFrame(o, where);
    for (const char* unsupported : {"meshes", "planes"})
      if (o[unsupported] && o[unsupported].IsSequence() && o[unsupported].size() > 0)
        Throw("{}: {} are not supported (only box, cylinder and sphere primitives)", where, unsupported);
    const Pose X_WO = o["pose"] ? ReadRosPose(o["pose"], where + ".pose") : Pose::Identity();
    const YAML::Node prims = o["primitives"], poses = o["primitive_poses"];
    if (!prims) continue;
    if (!prims.IsSequence()) Throw("{}: 'primitives' must be a list", where);
    if (!poses || !poses.IsSequence() || poses.size() != prims.size())
      Throw("{}: {} primitives but {} primitive_poses", where, prims.size(), poses && poses.IsSequence() ? poses.size() : 0);
    for (std::size_t k = 0; k < prims.size(); ++k) {
      const std::string pw = fmt::format("{}.primitives[{}]", where, k);
      const YAML::Node p = Map(prims[k], pw);
      if (!p["type"]) Throw("{}: missing 'type'", pw);
      std::string type = Text(p["type"], pw + ".type");
      std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return std::tolower(c); });
      // shape_msgs/SolidPrimitive numeric codes: 1 box, 2 sphere, 3 cylinder, 4 cone.
      if (type == "1") type = "box";
      else if (type == "2") type = "sphere";
      else if (type == "3") type = "cylinder";
      else if (type == "4") type = "cone";
      if (!p["dimensions"] || !p["dimensions"].IsSequence()) Throw("{}: missing list 'dimensions'", pw);
      const YAML::Node dims = p["dimensions"];
      std::vector<double> dim;
      for (std::size_t j = 0; j < dims.size(); ++j) dim.push_back(Number(dims[j], pw + ".dimensions"));
      const Pose X_WP = X_WO * ReadRosPose(poses[k], fmt::format("{}.primitive_poses[{}]", where, k));
      const std::string name = prims.size() > 1 ? fmt::format("{}/{}", id, k) : id;
      if (!names.insert(name).second) Throw("{}: duplicate object id '{}'", where, name);
      CollisionObject obstacle;
      if (type == "box") {
        if (dim.size() != 3) Throw("{}: a box needs 3 dimensions [x, y, z], got {}", pw, dim.size());
        obstacle = MakeBox(name, Vector3(dim[0], dim[1], dim[2]), X_WP, padding);
      } else if (type == "cylinder") {
        if (dim.size() != 2) Throw("{}: a cylinder needs 2 dimensions [height, radius], got {}", pw, dim.size());
        obstacle = MakeCylinder(name, dim[1], dim[0], X_WP, padding);
      } else if (type == "sphere") {
        if (dim.size() != 1) Throw("{}: a sphere needs 1 dimension [radius], got {}", pw, dim.size());
        obstacle = MakeSphere(name, dim[0], X_WP.translation(), padding);
      } else {
        Throw("{}: primitive type '{}' is not supported (box, cylinder, sphere)", pw, type);
      }
      ValidateCollisionObject(obstacle, where);
      scene.obstacles.push_back(obstacle);
    }
  }
  return scene;
}

std::vector<std::pair<std::string, std::string>> AllowedLinksIn(const MoveItScene& scene, const RobotModel& model) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto has_geometry = [&](const std::string& name) {
    const auto l = model.FindLink(name);
    return l && !model.links()[*l].collision.empty();
  };
  for (const auto& [a, b] : scene.allowed_collisions)
    if (has_geometry(a) && has_geometry(b)) out.emplace_back(a, b);
  return out;
}

MoveItScene LoadMoveItScene(const std::string& path, double padding) {
  return WithYamlErrors(path, [&] { return ParseMoveItScene(LoadYamlFile(path), path, padding); });
}

MoveItRequest ParseMoveItRequest(const YAML::Node& node, const std::string& context) {
  if (!node.IsMap() || !node["goal_constraints"])
    Throw("{}: not a MoveIt MotionPlanRequest: no 'goal_constraints' (top-level keys: {})", context, Keys(node));
  MoveItRequest r;
  r.group = ReadFieldOr<std::string>(node, "group_name", context, "");
  if (r.group.empty()) Throw("{}: missing field 'group_name'", context);
  r.planner_id = ReadFieldOr<std::string>(node, "planner_id", context, "");
  r.allowed_planning_time = ReadFieldOr(node, "allowed_planning_time", context, 0.0);
  if (node["start_state"])
    r.start =
        ReadJointState(Map(node["start_state"], context + ": start_state")["joint_state"], context + ": start_state");
  const YAML::Node goals = node["goal_constraints"];
  if (!goals.IsSequence() || goals.size() == 0) Throw("{}: 'goal_constraints' must be a non-empty list", context);
  r.num_goal_constraints = static_cast<int>(goals.size());
  const YAML::Node jcs = Map(goals[0], context + ": goal_constraints[0]")["joint_constraints"];
  if (!jcs || !jcs.IsSequence() || jcs.size() == 0)
    Throw("{}: goal_constraints[0] has no joint_constraints (only joint goals are supported)", context);
  for (std::size_t i = 0; i < jcs.size(); ++i) {
    const std::string where = fmt::format("{}: goal_constraints[0].joint_constraints[{}]", context, i);
    if (!Map(jcs[i], where)["joint_name"] || !jcs[i]["position"]) Throw("{}: needs 'joint_name' and 'position'", where);
    r.goal[Text(jcs[i]["joint_name"], where + ".joint_name")] = Number(jcs[i]["position"], where + ".position");
  }
  return r;
}

MoveItRequest LoadMoveItRequest(const std::string& path) {
  return WithYamlErrors(path, [&] { return ParseMoveItRequest(LoadYamlFile(path), path); });
}

PlanRequest ToPlanRequest(const MoveItRequest& request, const RobotModel& model,
                          const std::map<std::string, double>& scene_state, std::vector<std::string>* ignored) {
  PlanRequest out;
  out.group = request.group;
  const auto names = model.movable_joint_names();
  const auto movable = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  std::map<std::string, double> start;
  std::set<std::string> skipped;
  for (const auto* source : {&scene_state, &request.start})
    for (const auto& [name, value] : *source) {
      if (movable(name)) start[name] = value;
      else skipped.insert(name);
    }
  out.start = model.PositionsFromMap(start, 0.0);
  for (int k = 0; k < model.num_movable(); ++k) {
    if (start.count(names[k])) continue;
    const Joint& j = model.joints()[model.movable_joints()[k]];
    out.start[k] = std::clamp(0.0, j.lower, j.upper);
  }
  out.goal_joints = request.goal;
  if (ignored) ignored->assign(skipped.begin(), skipped.end());
  return out;
}

}  // namespace vsrrt
