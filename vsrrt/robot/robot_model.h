#pragma once
// The robot as a tree of links and joints, loaded from URDF (urdfdom). Plain data: every stage and
// the simulator read it; no urdfdom type leaks out of this header. Collision meshes are loaded (their
// URIs resolved like ROS resolves them, see resource_uri.h); visual meshes are only recorded.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vsrrt/common/geometry.h"
#include "vsrrt/robot/resource_uri.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {

struct KinematicErrorParams;

/// Shape of a collision or visual element: a primitive or a triangle mesh.
enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// A shape attached to a link. Cylinders run along the z axis of their frame.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  /// box: full extents [m]; cylinder: (radius, length, 0); sphere: (radius, 0, 0); mesh: the extents of
  /// its vertices' bounding box (0 when not loaded).
  Vector3 size = Vector3::Zero();
  Pose X_LS = Pose::Identity();    ///< Pose of the shape in its link frame.
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};  ///< Visual colour (from the URDF material when given).
  /// kMesh: the triangles in the shape frame, scale applied [m]. Always set for collision meshes; null for
  /// visual meshes (planning ignores them; the simulator draws the collision geometry instead).
  std::shared_ptr<const TriangleMesh> mesh;
  std::string mesh_uri;                      ///< kMesh: the filename as the URDF writes it.
  std::string mesh_file;                     ///< kMesh: the file it resolved to; empty when it resolved to none.
  Vector3 mesh_scale = Vector3::Ones();      ///< kMesh: URDF's per-axis scale (already in `mesh`).
};

/// Joint types. URDF `continuous` joints load as kRevolute with infinite limits; planar and floating
/// joints are rejected by the loader.
enum class JointType { kFixed, kRevolute, kPrismatic };

/// "fixed", "revolute" or "prismatic".
std::string to_string(JointType type);

/// A joint between a parent and a child link (URDF semantics: the child frame is
/// X_PC(q) = origin * Rot(axis, q)).
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;              ///< Index into RobotModel::links().
  int child_link = -1;               ///< Index into RobotModel::links().
  Pose origin = Pose::Identity();    ///< X_PJ: joint frame in the parent link frame.
  Vector3 axis = Vector3::UnitZ();   ///< Unit rotation axis in the joint frame.
  double lower = 0, upper = 0;       ///< Position limits [rad].
  double velocity = 0;               ///< Velocity limit [rad/s] ([m/s] for prismatic joints).
  double effort = 0;                 ///< Effort limit [N m] ([N]).
  /// URDF <mimic>: this joint follows `mimic_joint` as multiplier * q + offset (empty: independent). It is
  /// still a variable of q; planning groups leave it out, as MoveIt does.
  std::string mimic_joint;
  double mimic_multiplier = 1, mimic_offset = 0;
  bool movable() const { return type != JointType::kFixed; }
};

/// How a URDF is read: where `package://` mesh URIs are looked up, and the folder relative mesh paths
/// start from (FromUrdfFile sets it to the file's folder).
struct UrdfOptions {
  PackageSearchPath package_path;
  std::string base_dir;
};

/// A rigid body with its collision and visual primitives.
struct Link {
  std::string name;
  int parent_joint = -1;  ///< Joint whose child this link is; -1 for the root.
  std::vector<int> child_joints;
  std::vector<Shape> collision;
  std::vector<Shape> visual;
  double mass = 0;                     ///< [kg], 0 when the URDF gives none.
  Vector3 com = Vector3::Zero();       ///< Centre of mass in the link frame [m].
  Vector3 inertia_diag = Vector3::Zero();  ///< Principal inertia [kg m^2] (off-diagonals ignored).
};

/// A kinematic tree. Link 0 is the root. Joints are stored in URDF order; movable joints
/// (revolute and prismatic) are numbered 0..num_movable()-1 in the order of movable_joints().
class RobotModel {
 public:
  /// Loads a URDF file; relative mesh paths are against its folder unless options.base_dir says otherwise.
  /// @throws vsrrt::Error naming the file when it is missing or not a valid URDF tree, and as FromUrdfString.
  static RobotModel FromUrdfFile(const std::string& path, UrdfOptions options = {});

  /// Loads URDF text; `source_name` is used in error messages. Collision meshes are resolved and loaded;
  /// visual meshes are resolved when they can be (their mesh stays null).
  /// @throws vsrrt::Error naming `source_name` (and the XML line, element or value) when the text is not
  /// valid XML, not a URDF tree, or has an unsupported joint type, a zero axis or lower > upper, and
  /// naming the link and the URI when a collision mesh does not resolve, cannot be read or has no triangles.
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source_name = "<string>",
                                   const UrdfOptions& options = {});

  /// Adds a link `name` fixed to `parent` at X_PL (through a fixed joint "<name>_joint"), e.g. a camera
  /// frame the URDF lacks. @throws vsrrt::Error when `name` exists or `parent` does not.
  void AddFixedLink(const std::string& name, const std::string& parent, const Pose& X_PL);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  std::vector<Joint>& mutable_joints() { return joints_; }

  /// Index of a link by name. @throws vsrrt::Error naming the link when absent.
  int LinkIndex(const std::string& name) const;
  /// Index of a joint by name. @throws vsrrt::Error naming the joint when absent.
  int JointIndex(const std::string& name) const;
  std::optional<int> FindLink(const std::string& name) const;
  std::optional<int> FindJoint(const std::string& name) const;

  /// Indices (into joints()) of the revolute and prismatic joints, in URDF order.
  const std::vector<int>& movable_joints() const { return movable_joints_; }
  /// Position of joint j (index into joints()) in q, or -1 for a fixed joint.
  int movable_index(int joint) const { return movable_index_[joint]; }
  /// Number of movable joints, i.e. the size of a full q.
  int num_movable() const { return static_cast<int>(movable_joints_.size()); }
  /// Names of the movable joints in q order.
  std::vector<std::string> movable_joint_names() const;
  /// Full q [rad] from values by joint name; joints not named get `fill`.
  /// @throws vsrrt::Error naming a joint that is not a movable joint of the model.
  VectorX PositionsFromMap(const std::map<std::string, double>& values, double fill = 0) const;

  /// Poses of every link in the root frame for a full map of movable joint values
  /// (q[k] is the value of joints()[movable_joints()[k]]).
  /// @pre q.size() == movable_joints().size()
  /// @throws vsrrt::Error naming the sizes when q has the wrong size.
  std::vector<Pose> LinkPoses(const VectorX& q) const;

  /// Pose X_RL of one link in the root frame (walks only that link's path to the root).
  /// @pre q.size() == num_movable() @throws vsrrt::Error on a wrong size or an unknown link.
  Pose LinkPose(const VectorX& q, const std::string& link) const;

  /// URDF text describing this model: the source text for a loaded model; for a model made by
  /// ApplyKinematicError, ToUrdf() of the changed model (so a simulator can load the true robot).
  const std::string& urdf_xml() const { return urdf_xml_; }

  /// Renders the model (links, shapes with colours, meshes by their resolved files, inertials with the
  /// diagonal inertia only, joints) as URDF text that FromUrdfString loads back to the same model (to ~1e-15).
  std::string ToUrdf() const;

 private:
  friend RobotModel ApplyKinematicError(const RobotModel& nominal, const KinematicErrorParams& params);
  // Indices, cross references and the joint visiting order, from links_ and joints_.
  void Index(const std::string& source_name);
  // Joint indices ordered so that every parent link's pose is known before its children's.
  std::vector<int> topological_joints_;
  // For each joint, its position in movable_joints() or -1.
  std::vector<int> movable_index_;

  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> movable_joints_;
  std::string urdf_xml_;
};

}  // namespace vsrrt
