#pragma once
// Collision checking of many configurations at once, for planning at speed: the moving bodies' forward
// kinematics and every sphere test run in SIMD lanes, one configuration per lane (Google Highway; the
// widest target this CPU has, chosen at run time: 16 lanes with AVX-512, 8 with AVX2, 4 with SSE4, 1
// without SIMD), in float. The interpolated states of a motion fill the lanes.
//
// The geometry and the answer are GroupCollisionChecker's without exact confirmation (spheres against
// the obstacles' boxes, cylinders and spheres, spheres against each other and against static links'
// primitives), every radius grown by a float margin so that float rounding never turns a colliding
// configuration into a free one. A scene it cannot run in lanes (mesh obstacles, meshes of static links,
// exact confirmation of sphere hits) is checked by GroupCollisionChecker behind the same interface
// (vectorized() is false).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vsrrt/planning/group_collision_checker.h"

namespace vsrrt {

namespace internal {
struct BatchModel;
struct BatchScratch;
}  // namespace internal

class BatchCollisionChecker {
 public:
  /// Float margin [m] added to every padded radius: well above the float error of the poses (a few
  /// micrometres over a 2 m chain), well below any padding.
  static constexpr double kFloatMargin = 1e-4;

  /// @param active movable joint indices that vary; q_fixed the full configuration giving the others.
  /// @throws vsrrt::Error as GroupCollisionChecker does.
  BatchCollisionChecker(const PlanningScene& scene, std::vector<int> active, const VectorX& q_fixed);
  ~BatchCollisionChecker();
  BatchCollisionChecker(const BatchCollisionChecker&) = delete;
  BatchCollisionChecker& operator=(const BatchCollisionChecker&) = delete;

  /// Why a scene cannot be checked in lanes ("" when it can).
  static std::string WhyNotVectorized(const PlanningScene& scene);

  int dim() const { return group_->dim(); }
  /// True when queries run in SIMD lanes; false: through the scalar GroupCollisionChecker.
  bool vectorized() const { return model_ != nullptr; }
  /// Configurations per kernel call (1 when not vectorized).
  int lanes() const { return lanes_; }
  /// The SIMD target the kernel runs on ("AVX3", "AVX2", "SSE4", "EMU128", ...; "scalar checker").
  std::string target() const;
  const GroupCollisionChecker& group() const { return *group_; }
  bool fixed_part_free() const { return group_->fixed_part_free(); }

  /// True when the configuration is free.
  bool IsFree(const double* q_active) const;
  /// True when every state k / n (k = 1..n, n = group().MotionSteps(a, b, resolution)) of a -> b is free
  /// (a is assumed valid). The states fill the lanes spread over the whole motion, so a collision
  /// anywhere is found in the first kernel calls.
  bool IsMotionFree(const double* a, const double* b, double resolution) const;
  /// Configurations checked in lanes so far (not vectorized: see group().num_checks()).
  std::uint64_t num_states() const { return num_states_; }

 private:
  // The segment a -> b the next LanesFree calls interpolate (in float).
  void SetSegment(const double* a, const double* b) const;
  // Checks the states a + t_i (b - a) of the first `count` lanes, t_i in the scratch (the unused lanes
  // repeat the last); the recent hits first when `recent_hits_first`.
  bool LanesFree(int count, bool recent_hits_first = true) const;

  std::unique_ptr<GroupCollisionChecker> group_;
  std::unique_ptr<internal::BatchModel> model_;  // null: not vectorized
  std::unique_ptr<internal::BatchScratch> scratch_;
  int lanes_ = 1;
  mutable std::uint64_t num_states_ = 0;
};

}  // namespace vsrrt
