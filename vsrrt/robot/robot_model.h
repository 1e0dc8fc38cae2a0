#pragma once
// The robot as a tree of links and joints, loaded from URDF (urdfdom). Plain data: every stage and
// the simulator read it; no urdfdom type leaks out of this header.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vsrrt/common/geometry.h"

namespace vsrrt {

struct KinematicErrorParams;

/// Primitive shape of a collision or visual element.
enum class ShapeType { kBox, kCylinder, kSphere };

/// A primitive attached to a link. Cylinders run along the z axis of their frame.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  Vector3 size = Vector3::Zero();  ///< box: full extents [m]; cylinder: (radius, length, 0); sphere: (radius, 0, 0).
  Pose X_LS = Pose::Identity();    ///< Pose of the shape in its link frame.
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};  ///< Visual colour (from the URDF material when given).
};

/// Joint types. URDF `continuous` joints load as kRevolute with infinite limits; prismatic, planar and
/// floating joints are rejected by the loader.
enum class JointType { kFixed, kRevolute };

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
  double velocity = 0;               ///< Velocity limit [rad/s].
  double effort = 0;                 ///< Effort limit [N m].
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
/// (revolute) are numbered 0..num_movable()-1 in the order of movable_joints().
class RobotModel {
 public:
  /// Loads a URDF file. Mesh geometry is ignored (this project's models use primitives).
  /// @throws vsrrt::Error naming the file when it is missing or not a valid URDF tree.
  static RobotModel FromUrdfFile(const std::string& path);

  /// Loads URDF text; `source_name` is used in error messages.
  /// @throws vsrrt::Error naming `source_name` (and the XML line, element or value) when the text is not
  /// valid XML, not a URDF tree, or has an unsupported joint type, a zero axis or lower > upper.
  static RobotModel FromUrdfString(const std::string& xml, const std::string& source_name = "<string>");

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

  /// Indices (into joints()) of the revolute joints, in URDF order.
  const std::vector<int>& movable_joints() const { return movable_joints_; }
  /// Number of movable (revolute) joints, i.e. the size of a full q.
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

  /// Renders the model (links, primitives with colours, inertials with the diagonal inertia only,
  /// joints) as URDF text that FromUrdfString loads back to the same model (to ~1e-15).
  std::string ToUrdf() const;

 private:
  friend RobotModel ApplyKinematicError(const RobotModel& nominal, const KinematicErrorParams& params);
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
