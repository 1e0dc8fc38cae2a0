#pragma once
// The fast collision checker used while planning: some joints (a group) move, the others stay at fixed
// values, so the bodies that never move are posed once and checked once, and each query only
// computes the moving bodies' forward kinematics and their pairs.

#include <cstdint>
#include <memory>
#include <vector>

#include "vsrrt/planning/planning_scene.h"

namespace vsrrt {

class FclLinkShapes;

namespace internal {
struct CompiledPrimitive;
}

/// Collision checker specialized for a set of active joints. Copies the scene's obstacles when built
/// (later scene changes do not affect it). Queries are const but use scratch memory: one checker per thread.
class GroupCollisionChecker {
 public:
  /// @param active movable joint indices (into the full q) that vary, each once.
  /// @param q_fixed full configuration [rad] giving the values of the other joints.
  /// @throws vsrrt::Error on an invalid index or a q_fixed of the wrong size / not finite.
  GroupCollisionChecker(const PlanningScene& scene, std::vector<int> active, const VectorX& q_fixed);
  ~GroupCollisionChecker();
  GroupCollisionChecker(const GroupCollisionChecker&) = delete;
  GroupCollisionChecker& operator=(const GroupCollisionChecker&) = delete;

  int dim() const { return static_cast<int>(active_.size()); }
  const std::vector<int>& active() const { return active_; }
  const RobotCollisionModel& collision_model() const { return *model_; }

  /// True when the bodies that never move (static links, bodies of inactive joints) are free of
  /// obstacles and of each other; when false every configuration is in collision.
  bool fixed_part_free() const { return !fixed_report_.in_collision; }
  /// The contacts of the fixed part (see fixed_part_free()).
  const CollisionReport& fixed_part_report() const { return fixed_report_; }

  /// True when the configuration with the active joints at q_active [rad] is collision-free
  /// (the fixed part included). @pre q_active points to dim() values.
  bool IsFree(const double* q_active) const;
  bool IsFree(const VectorX& q_active) const { return IsFree(q_active.data()); }
  /// All contacts at q_active, the fixed part's included (up to `max_contacts`).
  CollisionReport Check(const VectorX& q_active, std::size_t max_contacts = 32) const;

  /// Upper bound [m] on how far any robot point moves along a -> b: the largest, over the bodies, sum of
  /// the joint deltas above the body times their lever arms (RobotCollisionModel::MotionBound).
  double MotionBound(const double* a, const double* b) const;
  /// Number of sub-motions a -> b is cut into so that each moves every point at most `resolution` [m].
  int MotionSteps(const double* a, const double* b, double resolution) const;
  /// True when the states along a -> b at `resolution` [m] are free; b is checked, a is assumed valid.
  /// States are visited end first, then by bisection (a collision is found early).
  bool IsMotionFree(const double* a, const double* b, double resolution) const;
  /// Walks a -> b in order; returns false at the first colliding state and sets *last_valid_fraction
  /// to the fraction in [0, 1) of the last free state before it.
  bool CheckMotionPrefix(const double* a, const double* b, double resolution, double* last_valid_fraction) const;

  /// Full configuration from the active values (the inactive joints at their fixed values).
  VectorX FullConfiguration(const double* q_active) const;
  /// Number of IsFree calls so far (all entry points), for statistics.
  std::uint64_t num_checks() const { return num_checks_; }

  /// A self-collision pair checked per query.
  struct PairTask {
    int a, b;       ///< Bodies; a moves and has spheres.
    bool b_static;  ///< b is checked through its exact static primitives.
    bool masked;    ///< Some link pairs of (a, b) are allowed.
  };
  /// Bodies that move with the active joints, parents first.
  const std::vector<int>& moving_bodies() const { return moving_bodies_; }
  bool is_moving(int body) const { return is_moving_[body] != 0; }
  /// Self-collision pairs with at least one moving body (the others are checked once: fixed_part_free()).
  const std::vector<PairTask>& pairs() const { return pairs_; }
  /// Pose in the world of a body that does not move.
  const RigidTransform& FixedBodyPose(int body) const { return X_WB_[body]; }
  const VectorX& q_fixed() const { return q_fixed_; }

 private:
  template <bool kReport>
  bool Run(const std::vector<int>& obstacle_bodies, const std::vector<PairTask>& pairs, CollisionReport* report) const;
  // Exact confirmation of sphere hits (params.exact_confirmation), memoized per query.
  bool ConfirmObstacle(int link, int obstacle) const;
  bool ConfirmLinks(int a, int b) const;
  bool Confirms(int a, int b) const;  // whether a hit between links a and b (b = -1: an obstacle) is confirmed
  RigidTransform LinkPoseW(int link) const;
  void Prepare(const double* q_active) const;
  const Vector3& Center(int sphere) const;

  std::shared_ptr<const RobotCollisionModel> model_;
  std::vector<int> active_;
  VectorX q_fixed_;
  std::vector<internal::CompiledPrimitive> obstacles_;
  std::vector<internal::CompiledPrimitive> statics_;
  std::vector<std::string> obstacle_names_;
  std::vector<int> moving_bodies_;           // in topological order
  std::vector<int> moving_geom_bodies_;      // moving bodies that have spheres
  std::vector<std::uint8_t> is_moving_;
  std::vector<PairTask> pairs_;               // self pairs with at least one moving body
  std::vector<double> r_obstacle_, r_self_;  // per sphere, padded radii
  std::vector<double> lever_;                // per active joint
  std::vector<std::vector<int>> chains_;     // active rows above each leaf body (RobotCollisionModel::joint_chains)
  CollisionReport fixed_report_;
  std::unique_ptr<FclLinkShapes> exact_;     // null: no confirmation
  std::vector<std::uint8_t> confirm_link_;   // per link: its hits are confirmed
  mutable std::vector<std::uint32_t> memo_stamp_;  // per (link, obstacle or link) pair
  mutable std::vector<std::uint8_t> memo_hit_;
  // Scratch (mutable: queries are logically const).
  mutable std::vector<RigidTransform> X_WB_;
  mutable std::vector<Vector3> centers_;
  mutable std::vector<Vector3> bound_W_;  // world centre of each body's bounding sphere
  mutable std::vector<std::uint32_t> cluster_stamp_;
  std::vector<int> cluster_of_sphere_;
  mutable std::uint32_t stamp_ = 1;
  mutable std::vector<double> q_full_, q_tmp_;
  mutable std::uint64_t num_checks_ = 0;
};

}  // namespace vsrrt
