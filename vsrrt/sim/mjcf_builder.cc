#include "vsrrt/sim/mjcf_builder.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <set>

#include <fmt/format.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/xml_escape.h"

namespace vsrrt {
namespace {

using namespace mjcf_names;

std::string Num(double x) { return fmt::format("{:.17g}", x); }
std::string Vec(const Vector3& v) { return fmt::format("{:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z()); }
std::string Quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", q.w(), q.x(), q.y(), q.z());
}
std::string PoseAttributes(const Pose& X) {
  return fmt::format("pos=\"{}\" quat=\"{}\"", Vec(X.translation()), Quat(X.rotation()));
}
std::string Rgba(const Eigen::Vector4d& c) {
  return fmt::format("{:.6g} {:.6g} {:.6g} {:.6g}", c[0], c[1], c[2], c[3]);
}

// MuJoCo cameras look along -z with y up; the optical frame looks along +z with y down.
const Eigen::Matrix3d& OpticalToMujoco() {
  static const Eigen::Matrix3d R = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return R;
}

double FovyDeg(const CameraIntrinsics& k) { return 2 * std::atan(k.height / (2 * k.fy)) * 180 / M_PI; }

// MuJoCo mesh asset names, one per collision mesh shape of the robot.
std::string MeshAssetName(int link, std::size_t shape) { return fmt::format("mesh_{}_{}", link, shape); }

// A mesh asset with the loaded triangles inline (MuJoCo then needs no file, whatever its format).
std::string MeshAsset(const std::string& name, const TriangleMesh& mesh) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "<mesh name=\"{}\" vertex=\"", name);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    fmt::format_to(std::back_inserter(out), "{}{:.17g} {:.17g} {:.17g}", i ? " " : "", mesh.vertices[i].x(),
                   mesh.vertices[i].y(), mesh.vertices[i].z());
  fmt::format_to(std::back_inserter(out), "\" face=\"");
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    fmt::format_to(std::back_inserter(out), "{}{} {} {}", i ? " " : "", mesh.triangles[i][0], mesh.triangles[i][1],
                   mesh.triangles[i][2]);
  fmt::format_to(std::back_inserter(out), "\"/>");
  return fmt::to_string(out);
}

std::string ShapeGeom(const Shape& s, const std::string& name, const std::string& mesh_asset = "") {
  std::string type, size;
  switch (s.type) {
    case ShapeType::kBox:
      type = "box";
      size = Vec(s.size / 2);
      break;
    case ShapeType::kCylinder:
      type = "cylinder";
      size = Num(s.size.x()) + " " + Num(s.size.y() / 2);
      break;
    case ShapeType::kSphere:
      type = "sphere";
      size = Num(s.size.x());
      break;
    case ShapeType::kMesh:
      return fmt::format("<geom name=\"{}\" type=\"mesh\" mesh=\"{}\" {} rgba=\"{}\" contype=\"1\" conaffinity=\"2\"/>",
                         EscapeXml(name), mesh_asset, PoseAttributes(s.X_LS), Rgba(s.rgba));
  }
  return fmt::format("<geom name=\"{}\" type=\"{}\" size=\"{}\" {} rgba=\"{}\" contype=\"1\" conaffinity=\"2\"/>",
                     EscapeXml(name), type, size, PoseAttributes(s.X_LS), Rgba(s.rgba));
}

struct Builder {
  const Scene& scene;
  const RobotModel& robot;
  const SimOptions& options;
  int wrist_link = -1;
  std::string out;

  void Line(int indent, const std::string& text) {
    out.append(size_t(indent) * 2, ' ');
    out += text;
    out += '\n';
  }

  // The link's contents (inertial, geoms, camera) and, recursively, its children.
  void EmitLinkContents(int link_index, int indent) {
    const Link& link = robot.links()[link_index];
    if (link.mass > 0) {
      const Vector3 I = link.inertia_diag.cwiseMax(1e-8);
      Line(indent, fmt::format("<inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>", Vec(link.com), Num(link.mass), Vec(I)));
    }
    for (size_t i = 0; i < link.collision.size(); ++i) {
      Line(indent, ShapeGeom(link.collision[i], fmt::format("{}{}:{}", kRobotGeomPrefix, link.name, i),
                             MeshAssetName(link_index, i)));
    }
    if (link_index == wrist_link) {
      Line(indent, fmt::format("<camera name=\"{}\" pos=\"0 0 0\" quat=\"{}\" fovy=\"{}\" ipd=\"0\"/>", kWristCamera,
                               Quat(OpticalToMujoco()), Num(FovyDeg(scene.wrist_camera.intrinsics))));
    }
    for (int j : link.child_joints) EmitJointBody(j, indent);
  }

  void EmitJointBody(int joint_index, int indent) {
    const Joint& joint = robot.joints()[joint_index];
    const Link& child = robot.links()[joint.child_link];
    Line(indent, fmt::format("<body name=\"{}\" {}>", EscapeXml(child.name), PoseAttributes(joint.origin)));
    if (joint.movable()) {
      std::string range;
      if (std::isfinite(joint.lower) && std::isfinite(joint.upper)) {
        range = fmt::format(" range=\"{} {}\"", Num(joint.lower), Num(joint.upper));
      }
      Line(indent + 1, fmt::format("<joint name=\"{}\" type=\"{}\" axis=\"{}\"{} armature=\"{}\"/>",
                                   EscapeXml(joint.name), joint.type == JointType::kPrismatic ? "slide" : "hinge",
                                   Vec(joint.axis), range, Num(options.joint_armature)));
    }
    EmitLinkContents(joint.child_link, indent + 1);
    Line(indent, "</body>");
  }
};

}  // namespace

Vector3 OccluderParkedPosition(const Scene& scene) { return Vector3(0, 0, scene.floor_z - 30); }

namespace {

// The scene's own checks (the robot model's are its loader's): names unique, sizes positive; the wrist link.
int CheckScene(const Scene& scene, const RobotModel& robot) {
  if (robot.links().empty()) Throw("robot model '{}' has no links", robot.name());
  const std::optional<int> wrist = robot.FindLink(scene.wrist_camera.link);
  if (!wrist) {
    Throw("wrist camera link '{}' is not a link of the robot model '{}'", scene.wrist_camera.link, robot.name());
  }
  std::set<std::string> names;
  for (const SceneObject& o : scene.objects) {
    if (!names.insert(o.name).second) Throw("two scene objects are named '{}'", o.name);
    if (!(o.size.minCoeff() > 0) || !o.size.allFinite()) Throw("object '{}' has a non-positive size {}", o.name, ToString(o.size));
  }
  if (!(scene.table.size.minCoeff() > 0)) Throw("table size {} must be positive", ToString(scene.table.size));
  return *wrist;
}

// <compiler>, <option>, <statistic>, <visual>.
void EmitHeader(Builder& b, int offscreen_width, int offscreen_height) {
  const Scene& scene = b.scene;
  const RobotModel& robot = b.robot;
  const SimOptions& options = b.options;
  // Inertia: the URDF's where it gives any; a URDF with none (planning-only descriptions, such as MoveIt's
  // test Panda) gets inertia from its collision geometry at the density of water.
  const bool urdf_has_inertia =
      std::any_of(robot.links().begin(), robot.links().end(), [](const Link& l) { return l.mass > 0; });
  b.Line(0, fmt::format("<mujoco model=\"vsrrt {}\">", EscapeXml(scene.name)));
  b.Line(1, fmt::format("<compiler angle=\"radian\" autolimits=\"true\" inertiafromgeom=\"{}\" boundmass=\"1e-4\" "
                        "boundinertia=\"1e-8\" balanceinertia=\"true\"/>",
                        urdf_has_inertia ? "false" : "auto"));
  b.Line(1, fmt::format("<option timestep=\"{}\" integrator=\"Euler\" gravity=\"0 0 -9.81\"/>", Num(options.timestep)));
  // extent = 1 keeps vis.map.znear/zfar in metres; sensor renders set their own clipping planes.
  b.Line(1, "<statistic extent=\"1\" center=\"0.4 0 -0.2\"/>");
  b.Line(1, "<visual>");
  b.Line(2, fmt::format("<global offwidth=\"{}\" offheight=\"{}\" ipd=\"0\" fovy=\"40\"/>", offscreen_width, offscreen_height));
  // Tessellation: llvmpipe's cost grows with triangles (64 slices cost 50% more render time than 40); 40
  // slices and 24 stacks keep facets within 0.3 mm (cylinders of radius <= 0.09 m) and 0.5 mm (the 0.22 m
  // head sphere) of the true surface, which mj_ray sees (the depth test allows 1 mm).
  b.Line(2, "<quality shadowsize=\"2048\" offsamples=\"0\" numslices=\"40\" numstacks=\"24\" numquads=\"2\"/>");
  b.Line(2, "<map znear=\"0.02\" zfar=\"60\" haze=\"0\" shadowclip=\"3\"/>");
  b.Line(2, "<headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.3 0.3 0.3\" specular=\"0.05 0.05 0.05\"/>");
  b.Line(1, "</visual>");
}

// <asset>: the robot's meshes, the textures (placeholders the simulator fills) and the materials.
void EmitAssets(Builder& b, MjcfModel& model) {
  const Scene& scene = b.scene;
  const RobotModel& robot = b.robot;
  const SimOptions& options = b.options;
  // Textures: flat placeholders of the right size; the simulator writes the generated pixels.
  const int face = std::max(8, options.object_texture_size);
  b.Line(1, "<asset>");
  b.Line(2, "<texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.65 0.78\" rgb2=\"0.12 0.12 0.16\" "
            "width=\"256\" height=\"256\"/>");
  const Vector3& ts = scene.table.size;
  const int table_long = std::max(16, options.table_texture_size);
  // MuJoCo maps a 2D texture's columns along the box's y and its rows along x: same texel size both ways.
  const int table_w = ts.y() >= ts.x() ? table_long : std::max(16, int(std::lround(table_long * ts.y() / ts.x())));
  const int table_h = ts.x() >= ts.y() ? table_long : std::max(16, int(std::lround(table_long * ts.x() / ts.y())));
  model.textures.push_back({"tex_table", false, table_w, table_h, scene.table.texture_seed, TextureStyle::kWood});
  model.textures.push_back({"tex_floor", false, 512, 512, scene.table.texture_seed + 7919u, TextureStyle::kFloor});
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].flat_colour) continue;
    model.textures.push_back({fmt::format("tex_object_{}", i), true, face, face, scene.objects[i].texture_seed,
                              TextureStyle::kObject});
  }
  if (scene.occluder.enabled)
    model.textures.push_back({"tex_occluder", true, face, face, scene.occluder.texture_seed, TextureStyle::kObject});
  for (int l = 0; l < static_cast<int>(robot.links().size()); ++l) {
    const auto& shapes = robot.links()[l].collision;
    for (std::size_t i = 0; i < shapes.size(); ++i)
      if (shapes[i].type == ShapeType::kMesh) b.Line(2, MeshAsset(MeshAssetName(l, i), *shapes[i].mesh));
  }
  for (const MjcfTexture& t : model.textures) {
    b.Line(2, fmt::format("<texture name=\"{}\" type=\"{}\" builtin=\"flat\" width=\"{}\" height=\"{}\" rgb1=\"1 1 1\" "
                          "rgb2=\"1 1 1\"/>",
                          t.name, t.cube ? "cube" : "2d", t.width, t.height));
  }
  b.Line(2, "<material name=\"mat_table\" texture=\"tex_table\" specular=\"0.15\" shininess=\"0.2\"/>");
  b.Line(2, "<material name=\"mat_table_leg\" rgba=\"0.36 0.25 0.16 1\" specular=\"0.1\"/>");
  b.Line(2, "<material name=\"mat_floor\" texture=\"tex_floor\" texuniform=\"true\" texrepeat=\"1 1\" specular=\"0.05\"/>");
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].flat_colour)  // one flat, matte colour: nothing for a feature detector
      b.Line(2, fmt::format("<material name=\"mat_object_{}\" rgba=\"0.62 0.58 0.52 1\" specular=\"0\" shininess=\"0\"/>", i));
    else
      b.Line(2, fmt::format("<material name=\"mat_object_{0}\" texture=\"tex_object_{0}\" specular=\"0.2\" shininess=\"0.3\"/>", i));
  }
  if (scene.occluder.enabled)
    b.Line(2, "<material name=\"mat_occluder\" texture=\"tex_occluder\" specular=\"0.2\" shininess=\"0.3\"/>");
  b.Line(1, "</asset>");
}

// The world's lights, floor, table and objects.
void EmitWorldGeometry(Builder& b) {
  const Scene& scene = b.scene;
  b.Line(2, "<light name=\"sun\" directional=\"true\" pos=\"0.6 0.2 3\" dir=\"-0.15 -0.1 -1\" diffuse=\"0.45 0.45 0.45\" "
            "specular=\"0.1 0.1 0.1\" castshadow=\"true\"/>");
  b.Line(2, "<light name=\"fill\" pos=\"2.5 -1.5 2.0\" dir=\"-0.6 0.4 -0.5\" diffuse=\"0.3 0.3 0.3\" specular=\"0 0 0\" "
            "castshadow=\"false\"/>");
  b.Line(2, fmt::format("<geom name=\"{}\" type=\"plane\" size=\"6 6 1\" pos=\"0.5 0 {}\" material=\"mat_floor\" "
                        "contype=\"2\" conaffinity=\"1\"/>",
                        kFloorGeom, Num(scene.floor_z)));

  // Table: top slab and four legs under its corners (in the table frame).
  const Vector3& ts = scene.table.size;
  const Pose& X_WT = scene.table.X_WT;
  b.Line(2, fmt::format("<geom name=\"{}\" type=\"box\" size=\"{}\" {} material=\"mat_table\" contype=\"2\" conaffinity=\"1\"/>",
                        kTableGeom, Vec(ts / 2), PoseAttributes(X_WT)));
  if (scene.table.leg_height > 0) {
    const double leg = 0.04, inset = 0.05;
    for (int i = 0; i < 4; ++i) {
      const double sx = (i & 1) ? 1 : -1, sy = (i & 2) ? 1 : -1;
      const Vector3 p_T(sx * (ts.x() / 2 - inset), sy * (ts.y() / 2 - inset), -ts.z() / 2 - scene.table.leg_height / 2);
      const Pose X_WL = X_WT * Eigen::Translation3d(p_T);
      b.Line(2, fmt::format("<geom name=\"{}{}\" type=\"box\" size=\"{}\" {} material=\"mat_table_leg\" contype=\"2\" "
                            "conaffinity=\"1\"/>",
                            kTableLegPrefix, i, Vec(Vector3(leg / 2, leg / 2, scene.table.leg_height / 2)), PoseAttributes(X_WL)));
    }
  }

  // Objects: static geoms in the world body (no free joint, nothing drifts).
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string type = o.shape == ObjectShape::kBox ? "box" : "cylinder";
    const std::string size = o.shape == ObjectShape::kBox ? Vec(o.size / 2) : Num(o.size.x() / 2) + " " + Num(o.size.z() / 2);
    b.Line(2, fmt::format("<geom name=\"{}{}\" type=\"{}\" size=\"{}\" {} material=\"mat_object_{}\" contype=\"2\" "
                          "conaffinity=\"1\"/>",
                          kObjectGeomPrefix, EscapeXml(o.name), type, size, PoseAttributes(o.X_WO), i));
  }

}

// The occluder, the pedestal camera and the robot's bodies.
void EmitWorldBodies(Builder& b) {
  const Scene& scene = b.scene;
  const RobotModel& robot = b.robot;
  // The occluder: moved by the simulator (mocap), touching nothing.
  if (scene.occluder.enabled) {
    if (!(scene.occluder.size.minCoeff() > 0) || !scene.occluder.size.allFinite())
      Throw("the occluder has a non-positive size {}", ToString(scene.occluder.size));
    b.Line(2, fmt::format("<body name=\"{0}\" mocap=\"true\" pos=\"{1}\">", kOccluder, Vec(OccluderParkedPosition(scene))));
    b.Line(3, fmt::format("<geom name=\"{}\" type=\"box\" size=\"{}\" material=\"mat_occluder\" contype=\"0\" "
                          "conaffinity=\"0\"/>",
                          kOccluder, Vec(scene.occluder.size / 2)));
    b.Line(2, "</body>");
  }

  // The pedestal camera, fixed in the world.
  const Pose& X_WC = scene.depth_camera.X_WC;
  b.Line(2, fmt::format("<camera name=\"{}\" pos=\"{}\" quat=\"{}\" fovy=\"{}\" ipd=\"0\"/>", kDepthCamera,
                        Vec(X_WC.translation()), Quat(X_WC.rotation() * OpticalToMujoco()),
                        Num(FovyDeg(scene.depth_camera.intrinsics))));

  // The robot: its root link is a body welded to the world at the origin (world = robot base frame).
  b.Line(2, fmt::format("<body name=\"{}\" pos=\"0 0 0\">", EscapeXml(robot.links()[0].name)));
  b.EmitLinkContents(0, 3);
  b.Line(2, "</body>");
}

// <actuator>: a position servo per movable joint, within the joint's limits.
void EmitActuators(Builder& b) {
  const RobotModel& robot = b.robot;
  b.Line(1, "<actuator>");
  for (int j : robot.movable_joints()) {
    const Joint& joint = robot.joints()[j];
    std::string range;
    if (std::isfinite(joint.lower) && std::isfinite(joint.upper)) {
      range = fmt::format(" ctrlrange=\"{} {}\"", Num(joint.lower), Num(joint.upper));
    }
    b.Line(2, fmt::format("<position name=\"{}{}\" joint=\"{}\" kp=\"100\"{}/>", kServoPrefix, EscapeXml(joint.name),
                          EscapeXml(joint.name), range));
  }
  b.Line(1, "</actuator>");
}

}  // namespace

MjcfModel BuildMjcf(const Scene& scene, const RobotModel& robot, const SimOptions& options, int offscreen_width,
                    int offscreen_height) {
  const int wrist = CheckScene(scene, robot);
  MjcfModel model;
  Builder b{scene, robot, options, wrist, {}};
  EmitHeader(b, offscreen_width, offscreen_height);
  EmitAssets(b, model);
  b.Line(1, "<worldbody>");
  EmitWorldGeometry(b);
  EmitWorldBodies(b);
  b.Line(1, "</worldbody>");
  EmitActuators(b);
  b.Line(0, "</mujoco>");
  model.xml = std::move(b.out);
  return model;
}

}  // namespace vsrrt
