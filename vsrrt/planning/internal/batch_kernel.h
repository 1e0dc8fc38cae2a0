#pragma once
// Internal: the data of the batch collision checker in flat float arrays, and its SIMD kernel (one
// configuration per lane, Google Highway with run-time dispatch). Built by BatchCollisionChecker.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vsrrt::internal {

/// A transform in float: rotation row-major r[0..8], translation r[9..11].
struct Transform12 {
  float r[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
};

/// How a moving body's joint turns it.
enum class BatchJoint : std::uint8_t {
  kRevoluteZ,      ///< About +z of the joint frame.
  kRevoluteMinusZ, ///< About -z.
  kRevolute,       ///< About `axis`.
  kPrismatic,      ///< Along `axis`.
  kFixed,          ///< Its joint is not active: X_PJ already includes the joint's fixed value.
};

/// A body that moves with the active joints (topological order: a parent before its children).
struct BatchBody {
  int parent_slot = -1;      ///< Slot (index in BatchModel::bodies) of a moving parent; -1: a fixed parent.
  Transform12 X_WJ;          ///< With a fixed parent: the joint frame in the world (constant).
  Transform12 X_PJ;          ///< With a moving parent: the joint frame in the parent frame.
  /// X_PJ's rotation as a signed permutation (URDF frames are mostly axis-aligned): column c is
  /// perm_sign[c] times the unit vector perm[c]; perm[0] = -1 when it is not one.
  int perm[3] = {-1, -1, -1};
  float perm_sign[3] = {1, 1, 1};
  BatchJoint joint = BatchJoint::kFixed;
  int q_row = -1;            ///< Row of the active joint in the lane input.
  float axis[3] = {0, 0, 1};
  int body = -1;             ///< RobotCollisionModel body index.
  // Spheres (for obstacles) of the body, if any: clusters[cluster_begin, cluster_end).
  int cluster_begin = 0, cluster_end = 0;
  float bound_center[3] = {0, 0, 0};  ///< Bounding sphere of its spheres, body frame.
  float bound_radius = -1;            ///< Unpadded; -1: no spheres.
};

/// Spheres of one link close together, with their bounding sphere (body frame).
struct BatchCluster {
  int link = -1;
  int sphere_begin = 0, sphere_end = 0;
  float center[3] = {0, 0, 0};
  float radius = 0;  ///< Unpadded.
};

/// A box, cylinder (axis z, half = radius, half length) or sphere in the world.
struct BatchPrimitive {
  int type = 0;        ///< 0 box, 1 cylinder, 2 sphere.
  float R_OW[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  float p_WO[3] = {0, 0, 0};
  float half[3] = {0, 0, 0};
  float padding = 0;   ///< Its own padding [m].
  float bound_radius = 0;
  int link = -1;       ///< Static link primitives: the link; obstacles: -1.
  int body = -1;       ///< Static link primitives: the body.
};

/// A node of a fixed body's tree of bounding spheres over its clusters (a static mesh covered by
/// thousands of spheres is met in a few tests, not one per cluster).
struct BatchNode {
  float center[3] = {0, 0, 0};  ///< Bounding sphere of the node's spheres, world [m].
  float radius = 0;             ///< Unpadded.
  int left = -1, right = -1;    ///< Children (BatchModel::fixed_nodes); -1: a leaf.
  int cluster_begin = 0, cluster_end = 0;  ///< A leaf's clusters: BatchModel::fixed_clusters[begin, end).
};

/// A body that does not move, met by self-collision pairs: its tree of clusters and spheres in the world.
struct BatchFixedBody {
  int root = -1;  ///< BatchModel::fixed_nodes index; -1: no spheres.
};

/// A self-collision pair with at least one moving body; `a` is a moving slot.
struct BatchPair {
  int a = -1;              ///< Moving slot.
  int b_slot = -1;         ///< Moving slot of b, or -1.
  int b_body = -1;         ///< Body index of b.
  bool b_static = false;   ///< b is checked through static primitives (statics with body == b_body).
  bool masked = false;     ///< Some link pairs of the two are allowed (link_allowed).
  int table = -1;          ///< BatchModel::pair_tables index (two moving bodies of one chain), or -1.
};

/// Where a self pair of one chain cannot collide, over the one or two active joints between its bodies
/// (internal/pair_table.h): a lane's cell along joint j is floor((q - lo[j]) * inv_cell[j]); cells outside
/// [0, cells[j]) and cells marked in `may_collide` (row-major, joint 0 slowest) are tested sphere by sphere.
struct BatchPairTable {
  int num_joints = 0;
  int q_row[2] = {-1, -1};
  float lo[2] = {0, 0};
  float inv_cell[2] = {0, 0};
  int cells[2] = {1, 1};
  std::vector<std::uint8_t> may_collide;
};

/// Everything the kernel reads. Paddings are folded into the radii (plus the float margin).
struct BatchModel {
  int dim = 0;
  std::vector<BatchBody> bodies;
  std::vector<int> all_slots;              ///< 0, 1, ..., bodies.size() - 1.
  std::vector<std::vector<int>> chains;    ///< Per slot: its moving ancestors and itself, parents first.
  std::vector<BatchCluster> clusters;
  // Spheres in body frames (moving bodies) or in the world (fixed bodies), SoA.
  std::vector<float> sx, sy, sz;
  std::vector<float> r_obstacle, r_self;  ///< Padded radii + margin.
  std::vector<int> sphere_link;
  float link_padding = 0, self_padding = 0, margin = 0;
  std::vector<BatchPrimitive> obstacles;
  /// Per moving slot: the obstacles its bounding sphere can meet at some configuration (indices in
  /// `obstacles`); the others are never tested against it.
  std::vector<std::vector<int>> slot_obstacles;
  std::vector<BatchPrimitive> statics;
  std::vector<BatchPair> pairs;
  std::vector<BatchPairTable> pair_tables;
  std::vector<int> statics_begin, statics_end;  ///< Per body index: its range in `statics`.
  // Bodies that do not move, by body index: their clusters and spheres in the world.
  std::vector<BatchFixedBody> fixed_bodies;
  std::vector<BatchNode> fixed_nodes;
  std::vector<BatchCluster> fixed_clusters;                 ///< Centres in the world, in leaf order.
  std::vector<float> fx, fy, fz, f_r_self;                  ///< Fixed spheres in the world.
  std::vector<int> f_link;
  int num_links = 0;
  std::vector<std::uint8_t> link_allowed;  ///< num_links x num_links.
};

/// What the last query with first_hit found first: kind 1, the spheres of `cluster` (of moving slot a) met
/// obstacle b; 0 nothing yet.
struct BatchHit {
  int kind = 0, a = 0, b = 0, cluster = 0;
};

/// How many recent hits a first_hit query tries before the full check.
constexpr int kRecentHits = 16;

/// Scratch memory of one checker (one thread).
struct BatchScratch {
  std::vector<float> transforms;   ///< [slot][12][lanes]
  std::vector<float> centers;      ///< [sphere][3][lanes]
  std::vector<std::uint32_t> cluster_stamp;  ///< Spheres of the cluster posed in this call.
  std::vector<float> bounds;       ///< [slot][3][lanes]: world centre of each moving body's bounding sphere
  std::vector<float> cluster_centers;  ///< [cluster][3][lanes]
  std::vector<std::uint32_t> cluster_center_stamp;
  std::vector<std::uint32_t> posed_stamp;  ///< Per moving slot: posed in this call.
  BatchHit recent[kRecentHits];            ///< The last hits, latest first: tried first by first_hit queries.
  std::uint32_t stamp = 0;
  // Input: lane i's configuration is q_from + t_i * q_delta (each joint's value computed where its body is
  // posed, so a query that ends in the recent hits interpolates only the joints of their chains), with
  // t_i = (first + min(i, count - 1) * stride) / steps in float (the kernel computes the lanes' t in a vector:
  // a vector load of values just stored one by one would wait for the stores).
  std::vector<float> q_from, q_delta;  ///< [dim]
  int first = 1, stride = 0, count = 1, steps = 1;
  std::vector<float> sines;            ///< [slot][sin, cos][lanes]: of the slot's joint, in this call
};

/// Lanes of the dispatched target (float vectors: 16 with AVX-512, 8 with AVX2, 4 with SSE4, 1 scalar).
std::size_t BatchLanes();
/// Name of the dispatched target ("AVX3", "AVX2", "SSE4", "EMU128", ...).
const char* BatchTargetName();
/// The SIMD targets the kernel was compiled for that this CPU runs (each an HWY_* bit).
std::vector<std::int64_t> BatchTargets();
/// Makes the kernel dispatch to `target` (one of BatchTargets()), or back to the best with 0. For tests.
void UseBatchTargetForTest(std::int64_t target);
/// As UseBatchTargetForTest, by name ("AVX3", "AVX2", "SSE4", "SSSE3", "EMU128" or "SCALAR"; other names:
/// no change). BatchCollisionChecker calls it with $VSRRT_SIMD_TARGET, for benchmarks of the widths.
void UseBatchTargetNamed(const char* name);
/// Bit i set when lane i's configuration (scratch.q_from + t_i * scratch.q_delta) collides; with
/// `first_hit`, returns as soon as some lane collides (the mask then may not have every colliding lane),
/// and tries the recent hits before the full check when `recent_hits_first`.
std::uint64_t CollidingLanes(const BatchModel& model, BatchScratch* scratch, bool first_hit,
                             bool recent_hits_first = true);

}  // namespace vsrrt::internal
