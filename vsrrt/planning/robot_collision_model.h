#pragma once
// The robot's collision model for planning: spheres covering every link's URDF collision shapes
// (primitives and meshes), links joined by fixed joints merged into rigid bodies, a fast forward
// kinematics of those bodies, lever arms for motion bounds, and the allowed-collision matrix (ACM) for
// self-collision: the SRDF's disabled pairs as MoveIt reads them, or, for a robot without SRDF, pairs
// found by sampling as MoveIt's setup assistant finds them.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vsrrt/common/geometry.h"
#include "vsrrt/planning/collision_object.h"
#include "vsrrt/robot/robot_description.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// The sets no other set contains, each sorted, an equal pair kept once (a tree's joint chains: only the
/// leaves' matter to a bound that sums over a chain).
std::vector<std::vector<int>> MaximalSets(std::vector<std::vector<int>> sets);

/// Which sphere hits are confirmed on the exact link geometry before a state counts as colliding.
enum class ExactConfirmation {
  kNone,    ///< Spheres are the answer (conservative by their excess).
  kMeshes,  ///< A hit involving a link with a collision mesh is confirmed on its shapes (FCL).
  kAll,     ///< Every hit is confirmed on the links' URDF shapes: the answer is the exact geometry's (MoveIt's).
};

/// "none", "meshes", "all".
std::string to_string(ExactConfirmation confirmation);

/// How the collision model is built.
struct CollisionModelParams {
  double link_padding = 0.01;      ///< Added to every robot sphere against obstacles [m].
  double self_padding = 0.0;       ///< Added to every robot sphere (and static link primitive) for self-collision [m].
  double cylinder_excess = 0.15;   ///< Covering spheres of a cylinder have radius <= (1 + this) * cylinder radius.
  double box_cell_ratio = 0.5;     ///< A box is cut into cells no longer than this times its smallest extent...
  int box_max_cells = 6;           ///< ...but at most this many cells along any axis; one sphere per cell...
  double box_min_cell = 0.015;     ///< ...and cells no shorter than this [m] (thin plates get few spheres).
  /// A mesh's covering spheres reach at most this far outside it [m] (CoverMeshWithSpheres).
  double mesh_max_excess = 0.01;
  /// A link's spheres are grouped in space into clusters of at most this many, each with a bounding
  /// sphere tested first.
  int sphere_cluster_size = 8;
  /// Sphere hits confirmed on the exact shapes (paddings grow the primitives of a pair; a pair with a mesh,
  /// which cannot grow, is checked by distance).
  ExactConfirmation exact_confirmation = ExactConfirmation::kMeshes;
  /// Static links (no movable joint above them: a torso, a pedestal, a fixed base) keep their exact shapes
  /// (primitives, mesh surfaces) for self-collision against moving spheres, and their meshes meet
  /// obstacles exactly (FCL, once per checker); false: they are spheres like the others.
  bool exact_static_links = true;
  /// Random configurations drawn to build the ACM of a robot WITHOUT an SRDF (0: none); with an SRDF the
  /// ACM is the SRDF's, as in MoveIt.
  int acm_samples = 2000;
  std::uint64_t acm_seed = 7;          ///< Seed of those draws (the ACM is deterministic).
  double acm_always_fraction = 0.95;   ///< Body pairs colliding in at least this fraction are allowed ("always").
  bool acm_prune_never = false;        ///< Also allow pairs never colliding in the samples (MoveIt's "never"; unsafe-ish).
  std::vector<std::pair<std::string, std::string>> allowed_links;  ///< Extra allowed link pairs (by name).
  /// Allow the SRDF's <disable_collisions> pairs (the robot's MoveIt ACM).
  bool srdf_disabled_collisions = true;
};

/// Reads CollisionModelParams from YAML (fields as in the struct; `allowed_links` a list of [a, b];
/// `robot_default_allowed`, the old name of srdf_disabled_collisions, is read too).
/// @throws vsrrt::Error naming `context` and the field on a bad value.
CollisionModelParams ParseCollisionModelParams(const YAML::Node& node, const std::string& context);

/// JSON of the parameters (for run records).
nlohmann::json ToJson(const CollisionModelParams& params);

/// A rigid transform X_AB as a rotation and a translation (cheaper than Eigen::Isometry3d here).
struct RigidTransform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vector3 p = Vector3::Zero();
  Vector3 operator*(const Vector3& v) const { return R * v + p; }
  RigidTransform operator*(const RigidTransform& o) const { return {R * o.R, R * o.p + p}; }
  Pose ToPose() const;
  static RigidTransform FromPose(const Pose& X);
};

/// A sphere fixed to a rigid body.
struct CollisionSphere {
  int link = -1;                 ///< Link (index into RobotModel::links()) whose primitive it covers.
  int body = -1;                 ///< Rigid body it belongs to (index into RobotCollisionModel::bodies()).
  Vector3 p_BS = Vector3::Zero();  ///< Centre in the body frame [m].
  double radius = 0;             ///< Radius without padding [m].
};

/// Spheres of one link within its body that lie close together, with their bounding sphere (a second
/// level of culling; a link with many spheres has several).
struct SphereCluster {
  int link = -1;
  int sphere_begin = 0, sphere_end = 0;      ///< spheres()[sphere_begin, sphere_end).
  Vector3 center_B = Vector3::Zero();        ///< Bounding sphere centre in the body frame [m].
  double radius = 0;                         ///< Bounding sphere radius (unpadded) [m].
};

/// A shape of a static link, posed in the world (static links never move).
struct StaticPrimitive {
  int link = -1;
  int body = -1;
  CollisionObject shape;  ///< X_WO is the pose in world; padding = params.self_padding; meshes are surfaces.
};

/// Links rigidly attached to each other (through fixed joints) with one movable joint above them.
struct RigidBody {
  std::string name;          ///< Name of its top link.
  std::vector<int> links;    ///< Links of the body.
  int parent = -1;           ///< Parent body; -1 for the root body.
  int joint = -1;            ///< Movable joint index (into q) between parent and this body; -1 for the root.
  RigidTransform X_PJ;       ///< Joint frame in the parent body frame; the body frame is the joint frame rotated by q.
  Vector3 axis = Vector3::UnitZ();  ///< Rotation axis in the joint frame (unit).
  bool prismatic = false;    ///< The joint translates along `axis` by q [m] instead of rotating.
  bool is_static = false;    ///< True when no movable joint is above it (its pose never changes).
  int sphere_begin = 0, sphere_end = 0;  ///< Its spheres: spheres()[sphere_begin, sphere_end).
  int cluster_begin = 0, cluster_end = 0;  ///< Its per-link clusters: clusters()[cluster_begin, cluster_end).
  Vector3 bound_center_B = Vector3::Zero();  ///< Bounding sphere of its spheres (unpadded) in the body frame [m].
  double bound_radius = -1;  ///< [m]; -1 when the body has no spheres.
  /// The body frame in the joint frame at joint value q (a rotation about `axis`, or a slide along it).
  RigidTransform Motion(double q) const;
};

/// Why a pair of bodies is excluded from self-collision checking.
enum class AllowedReason { kChecked, kSameBody, kAdjacent, kBothStatic, kDefault, kAlways, kNever, kUser, kNoGeometry };

/// "checked", "same body", "adjacent", "both static", "default", "always", "never", "user", "no geometry".
std::string to_string(AllowedReason reason);

class RobotCollisionModel;

/// The ACM as SRDF <disable_collisions> pairs, the way MoveIt's setup assistant writes them: every link
/// pair (both with collision geometry, on different rigid bodies) of body pairs allowed as adjacent,
/// default, always, never or user, with that reason ("Adjacent", "Default", "Always", "Never", "User").
/// Pairs that are never checked by structure (same body, both static) are left out.
std::vector<SrdfDisabledCollision> DisabledCollisionPairs(const RobotCollisionModel& model);

/// Collision model of a robot description. Immutable after construction; cheap to share.
class RobotCollisionModel {
 public:
  /// Builds spheres, bodies and the ACM (the SRDF's pairs, or params.acm_samples drawn configurations for
  /// a robot without SRDF).
  /// @throws vsrrt::Error on invalid parameters or an allowed link name the model does not have.
  explicit RobotCollisionModel(RobotDescription description, const CollisionModelParams& params = {});
  /// A robot without SRDF.
  explicit RobotCollisionModel(std::shared_ptr<const RobotModel> model, const CollisionModelParams& params = {});

  const RobotModel& robot() const { return *model_; }
  const std::shared_ptr<const RobotModel>& robot_ptr() const { return model_; }
  /// The description (URDF model and SRDF: groups, end effectors).
  const RobotDescription& description() const { return description_; }
  const CollisionModelParams& params() const { return params_; }
  int num_joints() const { return model_->num_movable(); }
  const std::vector<RigidBody>& bodies() const { return bodies_; }
  const std::vector<CollisionSphere>& spheres() const { return spheres_; }
  /// Spheres grouped by link within each body (contiguous; a link's in one or more clusters), with bounding spheres.
  const std::vector<SphereCluster>& clusters() const { return clusters_; }
  /// Exact primitives of static links (used for self-collision when params.exact_static_links).
  const std::vector<StaticPrimitive>& static_primitives() const { return static_primitives_; }
  /// Body of a link (index into bodies()).
  int body_of_link(int link) const { return body_of_link_[link]; }
  /// Link pose in its body frame.
  const RigidTransform& X_BL(int link) const { return X_BL_[link]; }

  /// Why bodies a and b are not checked against each other (kChecked when they are, possibly with some
  /// of their link pairs allowed: see link_allowed()).
  AllowedReason allowed(int body_a, int body_b) const { return acm_[body_a * bodies_.size() + body_b]; }
  /// True when the link pair was allowed by name (params.allowed_links or the SRDF's disabled pairs).
  bool link_allowed(int link_a, int link_b) const { return link_allowed_[link_a * body_of_link_.size() + link_b] != 0; }
  /// True when checked bodies a and b have some allowed link pairs (checks must consult link_allowed()).
  bool has_link_exceptions(int body_a, int body_b) const { return link_masked_[body_a * bodies_.size() + body_b] != 0; }
  /// Number of body pairs checked for self-collision.
  int num_checked_pairs() const;

  /// Poses X_WB of every body for a full configuration q (size num_joints()) [rad].
  /// @pre q.size() == num_joints() (not checked: the fast path).
  void BodyPoses(const double* q, std::vector<RigidTransform>* X_WB) const;
  /// Re-poses only `bodies` (parents before children) in X_WB, the other poses kept: for the bodies a group
  /// moves. @pre X_WB holds every body's pose (from BodyPoses) and q.size() == num_joints().
  void UpdateBodyPoses(const double* q, const std::vector<int>& bodies, std::vector<RigidTransform>* X_WB) const;
  /// Pose of one link in the world for a full q. @throws vsrrt::Error on a wrong size.
  Pose LinkPose(const VectorX& q, int link) const;

  /// Upper bound [m] of the distance any robot point (sphere surfaces included) can be from joint k's
  /// axis, over all configurations: the chain length from the joint to the farthest sphere below it
  /// (prismatic joints below counted at their longest travel). 1 for a prismatic joint k: its points move
  /// as far as it slides [m per m].
  double lever_arm(int joint) const { return lever_arm_[joint]; }
  /// Upper bound [m] of how far any robot point moves along the straight joint-space motion q0 -> q1: a
  /// point of body b moves at most the sum over the joints above b of |q1 - q0| * lever_arm, so the bound is
  /// the largest such sum over the bodies (two arms on one torso: the larger arm's sum, not both).
  double MotionBound(const VectorX& q0, const VectorX& q1) const;
  /// The joints above each body with spheres, keeping only sets no other set contains (a tree's leaves).
  const std::vector<std::vector<int>>& joint_chains() const { return joint_chains_; }

  /// True when movable joint k lies on the path from the root to body b (so q[k] moves b).
  bool moves(int joint, int body) const { return moved_by_[body * num_joints() + joint] != 0; }

  /// Zero configuration clamped into the joint limits (the "home" used by the ACM's "default" rule).
  VectorX HomeConfiguration() const;

  /// Self-colliding link pairs at q ignoring the ACM (for tests and tools): pairs of link indices.
  std::vector<std::pair<int, int>> SelfCollisionsIgnoringAcm(const VectorX& q) const;

 private:
  void BuildBodies();
  void BuildSpheres();
  // Clusters of spheres_[begin, end) (one link), reordering them in space.
  void AddClusters(int begin, int end);
  void BuildLeverArms();
  void BuildAcm();
  // Colliding body pairs at q (upper triangle, row-major a*n+b with a<b), ignoring the ACM.
  void CollidingBodyPairs(const VectorX& q, std::vector<std::uint8_t>* out) const;

  RobotDescription description_;
  std::shared_ptr<const RobotModel> model_;
  CollisionModelParams params_;
  std::vector<RigidBody> bodies_;
  std::vector<int> body_of_link_;
  std::vector<RigidTransform> X_BL_;
  std::vector<CollisionSphere> spheres_;
  std::vector<SphereCluster> clusters_;
  std::vector<StaticPrimitive> static_primitives_;
  std::vector<AllowedReason> acm_;
  std::vector<std::uint8_t> link_allowed_, link_masked_;
  std::vector<double> lever_arm_;
  std::vector<std::vector<int>> joint_chains_;
  std::vector<std::uint8_t> moved_by_;
};

}  // namespace vsrrt
