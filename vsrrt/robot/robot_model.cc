#include "vsrrt/robot/robot_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/xml_escape.h"

namespace vsrrt {
namespace {

// urdfdom reports problems through console_bridge; while it parses, this handler collects its
// warnings and errors (instead of letting them reach the terminal) so they go into our message.
class CollectingOutput : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (!messages.empty()) messages += "; ";
    messages += text;
  }
  std::string messages;
};

std::mutex& ParserMutex() {
  static std::mutex mutex;
  return mutex;
}

Pose ToPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Vector3(p.position.x, p.position.y, p.position.z);
  return X;
}

// A shape from urdfdom geometry (nullopt for an empty geometry). Meshes are resolved; a collision mesh
// is loaded (and must resolve), a visual mesh only recorded.
std::optional<Shape> ToShape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, bool collision,
                             const std::string& link, const std::string& source_name, const UrdfOptions& options) {
  if (!geometry) return std::nullopt;
  Shape shape;
  shape.X_LS = ToPose(origin);
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      shape.type = ShapeType::kBox;
      shape.size = Vector3(box.dim.x, box.dim.y, box.dim.z);
      return shape;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      shape.type = ShapeType::kCylinder;
      shape.size = Vector3(cylinder.radius, cylinder.length, 0);
      return shape;
    }
    case urdf::Geometry::SPHERE: {
      shape.type = ShapeType::kSphere;
      shape.size = Vector3(static_cast<const urdf::Sphere&>(*geometry).radius, 0, 0);
      return shape;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      shape.type = ShapeType::kMesh;
      shape.mesh_uri = mesh.filename;
      shape.mesh_scale = Vector3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      const std::string what = fmt::format("'{}': link '{}': {} mesh", source_name, link, collision ? "collision" : "visual");
      if (!collision) {
        shape.mesh_file = ResolveResourceUri(mesh.filename, options.base_dir, options.package_path).value_or("");
        return shape;
      }
      shape.mesh_file = ResolveResourceUriOrThrow(mesh.filename, options.base_dir, options.package_path, what);
      auto loaded = std::make_shared<TriangleMesh>(WithErrorContext(what, [&] {
        return LoadTriangleMesh(shape.mesh_file, shape.mesh_scale);
      }));
      shape.size = loaded->max() - loaded->min();
      shape.mesh = std::move(loaded);
      return shape;
    }
  }
  return std::nullopt;
}

// Names of the <link> or <joint> children of <robot> in document order.
std::vector<std::string> ElementNames(const TiXmlElement* robot, const char* tag) {
  std::vector<std::string> names;
  for (const TiXmlElement* e = robot->FirstChildElement(tag); e; e = e->NextSiblingElement(tag)) {
    if (const char* name = e->Attribute("name")) names.emplace_back(name);
  }
  return names;
}

// The <joint> elements' child -> parent links must form a tree: urdfdom refuses a link with two parents
// or a cycle of joints too, but only after linking the links by shared pointers, and a cycle of them is
// never freed (found by fuzz/urdf_fuzzer.cc under LeakSanitizer). So both are refused here, first.
void CheckJointTree(const TiXmlElement* robot, const std::string& source_name) {
  std::map<std::string, std::string> parent_of;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (!p || !c) continue;  // urdfdom names what is missing
    if (!parent_of.emplace(c, p).second)
      Throw("'{}' is not a valid URDF: link '{}' is the child of two joints", source_name, c);
  }
  for (const auto& [link, first_parent] : parent_of) {
    std::string at = first_parent;
    for (std::size_t steps = 0; parent_of.count(at); ++steps) {
      if (at == link || steps > parent_of.size())
        Throw("'{}' is not a valid URDF: the joints form a cycle through link '{}'", source_name, link);
      at = parent_of.at(at);
    }
  }
}

// Roll-pitch-yaw (URDF convention) that reproduces R to rounding even at and near gimbal lock
// (pitch = +-pi/2, as some arms' elbow and wrist origins have): yaw first, then roll and pitch from Rz(-yaw) R,
// whose middle row is (0, cos roll, -sin roll) whatever the pitch.
Vector3 RpyOf(const Eigen::Matrix3d& R) {
  const double c = std::hypot(R(0, 0), R(1, 0));
  const double yaw = c < 1e-12 ? 0.0 : std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d Rp = Eigen::AngleAxisd(-yaw, Vector3::UnitZ()).toRotationMatrix() * R;
  return {std::atan2(-Rp(1, 2), Rp(1, 1)), std::atan2(-Rp(2, 0), Rp(0, 0)), yaw};
}

std::string OriginXml(const Pose& X) {
  const Vector3 p = X.translation();
  const Vector3 rpy = RpyOf(X.linear());
  return fmt::format(R"(<origin xyz="{} {} {}" rpy="{} {} {}"/>)", p.x(), p.y(), p.z(), rpy.x(), rpy.y(), rpy.z());
}

std::string GeometryXml(const Shape& s) {
  switch (s.type) {
    case ShapeType::kBox:
      return fmt::format(R"(<box size="{} {} {}"/>)", s.size.x(), s.size.y(), s.size.z());
    case ShapeType::kCylinder:
      return fmt::format(R"(<cylinder radius="{}" length="{}"/>)", s.size.x(), s.size.y());
    case ShapeType::kMesh:
      return fmt::format(R"(<mesh filename="{}" scale="{} {} {}"/>)", EscapeXml(s.mesh_file.empty() ? s.mesh_uri : s.mesh_file),
                         s.mesh_scale.x(), s.mesh_scale.y(), s.mesh_scale.z());
    case ShapeType::kSphere:
      break;
  }
  return fmt::format(R"(<sphere radius="{}"/>)", s.size.x());
}

}  // namespace

std::string to_string(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kPrismatic: return "prismatic";
  }
  return "unknown";
}

RobotModel RobotModel::FromUrdfFile(const std::string& path, UrdfOptions options) {
  if (options.base_dir.empty()) options.base_dir = std::filesystem::path(path).parent_path().string();
  return FromUrdfString(ReadTextFile(path), path, options);
}

namespace {

// tinyxml (urdfdom's parser) reads a file without an encoding declaration as one byte per character, so a
// numeric character reference above U+007F becomes a single byte of that value, not its UTF-8 sequence:
// such a name loads and its ToUrdf() is not UTF-8 (fuzz/findings/urdf/character_reference_not_ascii.urdf).
void CheckCharacterReferences(const std::string& xml, const std::string& source_name) {
  for (std::size_t at = xml.find("&#"); at != std::string::npos; at = xml.find("&#", at + 2)) {
    const bool hex = at + 2 < xml.size() && (xml[at + 2] == 'x' || xml[at + 2] == 'X');
    std::size_t i = at + 2 + (hex ? 1 : 0);
    unsigned long value = 0;
    for (; i < xml.size(); ++i) {
      const int c = static_cast<unsigned char>(xml[i]);
      if (!(hex ? std::isxdigit(c) : std::isdigit(c))) break;
      const int digit = std::isdigit(c) ? c - '0' : std::tolower(c) - 'a' + 10;
      value = std::min<unsigned long>(0x110000, value * (hex ? 16 : 10) + unsigned(digit));  // capped: no overflow
    }
    if (value > 0x7F) {
      const std::size_t line = 1 + std::size_t(std::count(xml.begin(), xml.begin() + std::ptrdiff_t(at), '\n'));
      Throw("'{}' line {}: the character reference '{}' is above U+007F: write the character itself, in UTF-8",
            source_name, line, xml.substr(at, std::min<std::size_t>(i + 1, xml.size()) - at));
    }
  }
}

}  // namespace

RobotModel RobotModel::FromUrdfString(const std::string& xml, const std::string& source_name, const UrdfOptions& options) {
  // UTF-8 (tinyxml reads a bad lead byte's next bytes as its sequence, a closing quote among them, so a
  // name of such bytes loads but does not load again from ToUrdf()), then XML, for a message with the
  // line; also gives the document order of links and joints.
  CheckUtf8Text(xml, source_name);
  CheckCharacterReferences(xml, source_name);
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error())
    Throw("'{}' is not valid XML (line {}, column {}): {}", source_name, document.ErrorRow(), document.ErrorCol(),
          document.ErrorDesc());
  const TiXmlElement* robot = document.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    Throw("'{}' is not a URDF: its root element is not <robot>", source_name);
  CheckJointTree(robot, source_name);

  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string parser_messages;
  {
    std::lock_guard<std::mutex> lock(ParserMutex());
    CollectingOutput output;
    console_bridge::useOutputHandler(&output);
    try {
      urdf_model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      output.messages += e.what();
    }
    console_bridge::restorePreviousOutputHandler();
    parser_messages = output.messages;
  }
  if (!urdf_model)
    Throw("'{}' is not a valid URDF: {}", source_name, parser_messages.empty() ? "urdfdom rejected it" : parser_messages);

  RobotModel model;
  model.name_ = urdf_model->getName();
  model.urdf_xml_ = xml;

  // Links: the root first, then the others in document order.
  const std::string root = urdf_model->getRoot()->name;
  std::vector<std::string> link_names{root};
  for (const std::string& name : ElementNames(robot, "link"))
    if (name != root && urdf_model->getLink(name)) link_names.push_back(name);
  for (const std::string& name : link_names) {
    const urdf::LinkConstSharedPtr u = urdf_model->getLink(name);
    Link link;
    link.name = name;
    for (const auto& collision : u->collision_array)
      if (collision)
        if (auto shape = ToShape(collision->geometry, collision->origin, true, name, source_name, options))
          link.collision.push_back(*shape);
    for (const auto& visual : u->visual_array) {
      if (!visual) continue;
      auto shape = ToShape(visual->geometry, visual->origin, false, name, source_name, options);
      if (!shape) continue;
      if (visual->material) {
        const urdf::Color& c = visual->material->color;
        shape->rgba = Eigen::Vector4d(c.r, c.g, c.b, c.a);
      }
      link.visual.push_back(*shape);
    }
    if (u->inertial) {
      link.mass = u->inertial->mass;
      const auto& p = u->inertial->origin.position;
      link.com = Vector3(p.x, p.y, p.z);
      link.inertia_diag = Vector3(u->inertial->ixx, u->inertial->iyy, u->inertial->izz);
    }
    model.links_.push_back(std::move(link));
  }

  // Joints in document order.
  for (const std::string& name : ElementNames(robot, "joint")) {
    const urdf::JointConstSharedPtr u = urdf_model->getJoint(name);
    if (!u) continue;
    Joint joint;
    joint.name = name;
    joint.parent_link = model.LinkIndex(u->parent_link_name);
    joint.child_link = model.LinkIndex(u->child_link_name);
    joint.origin = ToPose(u->parent_to_joint_origin_transform);
    switch (u->type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        joint.type = u->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
        const Vector3 axis(u->axis.x, u->axis.y, u->axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-9)
          Throw("'{}': joint '{}' has an invalid axis {}", source_name, name, ToString(axis));
        joint.axis = axis.normalized();
        if (u->limits) {
          joint.velocity = u->limits->velocity;
          joint.effort = u->limits->effort;
          joint.lower = u->limits->lower;
          joint.upper = u->limits->upper;
        }
        if (u->type == urdf::Joint::CONTINUOUS) {
          joint.lower = -std::numeric_limits<double>::infinity();
          joint.upper = std::numeric_limits<double>::infinity();
        } else if (!(joint.lower <= joint.upper)) {
          Throw("'{}': joint '{}' has lower limit {} > upper limit {}", source_name, name, joint.lower, joint.upper);
        }
        if (u->mimic) {
          joint.mimic_joint = u->mimic->joint_name;
          joint.mimic_multiplier = u->mimic->multiplier;
          joint.mimic_offset = u->mimic->offset;
        }
        break;
      }
      default:
        Throw("'{}': joint '{}' is of a type vsrrt does not support (only fixed, revolute, continuous and prismatic)",
              source_name, name);
    }
    model.joints_.push_back(std::move(joint));
  }

  model.Index(source_name);
  for (const Joint& joint : model.joints_)
    if (!joint.mimic_joint.empty() && (!model.FindJoint(joint.mimic_joint) || !model.joints_[model.JointIndex(joint.mimic_joint)].movable()))
      Throw("'{}': joint '{}' mimics '{}', which is not a movable joint of the URDF", source_name, joint.name,
            joint.mimic_joint);
  return model;
}

void RobotModel::Index(const std::string& source_name) {
  movable_index_.assign(joints_.size(), -1);
  movable_joints_.clear();
  topological_joints_.clear();
  for (Link& link : links_) {
    link.parent_joint = -1;
    link.child_joints.clear();
  }
  for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
    Joint& joint = joints_[j];
    links_[joint.child_link].parent_joint = j;
    links_[joint.parent_link].child_joints.push_back(j);
    if (joint.movable()) {
      movable_index_[j] = static_cast<int>(movable_joints_.size());
      movable_joints_.push_back(j);
    }
  }
  // The order in which LinkPoses visits joints: every parent before its children.
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int link = stack.back();
    stack.pop_back();
    const auto& children = links_[link].child_joints;
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      topological_joints_.push_back(*it);
      stack.push_back(joints_[*it].child_link);
    }
  }
  if (topological_joints_.size() != joints_.size())
    Throw("'{}' is not a single tree of links rooted at '{}'", source_name, links_.empty() ? "" : links_[0].name);
}

void RobotModel::AddFixedLink(const std::string& name, const std::string& parent, const Pose& X_PL) {
  if (FindLink(name)) Throw("robot '{}' already has a link '{}'", name_, name);
  if (FindJoint(name + "_joint")) Throw("robot '{}' already has a joint '{}_joint'", name_, name);
  if (!X_PL.matrix().allFinite()) Throw("robot '{}': the pose of the added link '{}' is not finite", name_, name);
  Link link;
  link.name = name;
  links_.push_back(link);
  Joint joint;
  joint.name = name + "_joint";
  joint.type = JointType::kFixed;
  joint.parent_link = LinkIndex(parent);
  joint.child_link = static_cast<int>(links_.size()) - 1;
  joint.origin = X_PL;
  joints_.push_back(joint);
  Index(name_);
  urdf_xml_ = ToUrdf();
}

std::optional<int> RobotModel::FindLink(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i)
    if (links_[i].name == name) return i;
  return std::nullopt;
}

std::optional<int> RobotModel::FindJoint(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(joints_.size()); ++i)
    if (joints_[i].name == name) return i;
  return std::nullopt;
}

int RobotModel::LinkIndex(const std::string& name) const {
  if (auto i = FindLink(name)) return *i;
  Throw("robot '{}' has no link '{}'", name_, name);
}

int RobotModel::JointIndex(const std::string& name) const {
  if (auto i = FindJoint(name)) return *i;
  Throw("robot '{}' has no joint '{}'", name_, name);
}

std::vector<std::string> RobotModel::movable_joint_names() const {
  std::vector<std::string> names;
  for (int j : movable_joints_) names.push_back(joints_[j].name);
  return names;
}

VectorX RobotModel::PositionsFromMap(const std::map<std::string, double>& values, double fill) const {
  VectorX q = VectorX::Constant(num_movable(), fill);
  for (const auto& [name, value] : values) {
    const auto j = FindJoint(name);
    if (!j || movable_index_[*j] < 0) Throw("robot '{}' has no movable joint '{}'", name_, name);
    q[movable_index_[*j]] = value;
  }
  return q;
}

std::vector<Pose> RobotModel::LinkPoses(const VectorX& q) const {
  if (q.size() != num_movable())
    Throw("robot '{}': LinkPoses needs {} joint values, got {}", name_, num_movable(), q.size());
  std::vector<Pose> poses(links_.size(), Pose::Identity());
  for (int j : topological_joints_) {
    const Joint& joint = joints_[j];
    Pose X = poses[joint.parent_link] * joint.origin;
    if (joint.type == JointType::kRevolute) X.linear() *= AxisAngle(joint.axis, q[movable_index_[j]]);
    if (joint.type == JointType::kPrismatic) X.translation() += X.linear() * joint.axis * q[movable_index_[j]];
    poses[joint.child_link] = X;
  }
  return poses;
}

Pose RobotModel::LinkPose(const VectorX& q, const std::string& link) const {
  if (q.size() != num_movable())
    Throw("robot '{}': LinkPose needs {} joint values, got {}", name_, num_movable(), q.size());
  Pose X = Pose::Identity();
  for (int l = LinkIndex(link); links_[l].parent_joint >= 0;) {
    const int j = links_[l].parent_joint;
    const Joint& joint = joints_[j];
    Pose X_PC = joint.origin;
    if (joint.type == JointType::kRevolute) X_PC.linear() *= AxisAngle(joint.axis, q[movable_index_[j]]);
    if (joint.type == JointType::kPrismatic) X_PC.translation() += X_PC.linear() * joint.axis * q[movable_index_[j]];
    X = X_PC * X;
    l = joint.parent_link;
  }
  return X;
}

std::string RobotModel::ToUrdf() const {
  // Names go through EscapeXml: a name read from "a&amp;b" is "a&b", which must be written back escaped.
  std::string out = fmt::format("<?xml version=\"1.0\"?>\n<robot name=\"{}\">\n", EscapeXml(name_));
  for (const Link& link : links_) {
    out += fmt::format("  <link name=\"{}\">\n", EscapeXml(link.name));
    for (size_t i = 0; i < link.visual.size(); ++i) {
      const Shape& s = link.visual[i];
      out += fmt::format(
          "    <visual>{}<geometry>{}</geometry><material name=\"{}_{}\"><color rgba=\"{} {} {} {}\"/></material>"
          "</visual>\n",
          OriginXml(s.X_LS), GeometryXml(s), EscapeXml(link.name), i, s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]);
    }
    for (const Shape& s : link.collision)
      out += fmt::format("    <collision>{}<geometry>{}</geometry></collision>\n", OriginXml(s.X_LS), GeometryXml(s));
    if (link.mass > 0)
      out += fmt::format(
          "    <inertial><origin xyz=\"{} {} {}\"/><mass value=\"{}\"/>"
          "<inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/></inertial>\n",
          link.com.x(), link.com.y(), link.com.z(), link.mass, link.inertia_diag.x(), link.inertia_diag.y(),
          link.inertia_diag.z());
    out += "  </link>\n";
  }
  for (const Joint& joint : joints_) {
    const bool continuous = joint.type == JointType::kRevolute && !std::isfinite(joint.lower);
    const std::string type = continuous ? "continuous" : to_string(joint.type);
    out += fmt::format("  <joint name=\"{}\" type=\"{}\"><parent link=\"{}\"/><child link=\"{}\"/>{}", EscapeXml(joint.name),
                       type, EscapeXml(links_[joint.parent_link].name), EscapeXml(links_[joint.child_link].name),
                       OriginXml(joint.origin));
    if (joint.movable()) {
      out += fmt::format("<axis xyz=\"{} {} {}\"/>", joint.axis.x(), joint.axis.y(), joint.axis.z());
      if (continuous)
        out += fmt::format("<limit effort=\"{}\" velocity=\"{}\"/>", joint.effort, joint.velocity);
      else
        out += fmt::format("<limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>", joint.lower, joint.upper,
                           joint.effort, joint.velocity);
      if (!joint.mimic_joint.empty())
        out += fmt::format("<mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>", EscapeXml(joint.mimic_joint),
                           joint.mimic_multiplier, joint.mimic_offset);
    }
    out += "</joint>\n";
  }
  out += "</robot>\n";
  return out;
}

}  // namespace vsrrt
