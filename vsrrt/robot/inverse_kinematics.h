#pragma once
// Inverse kinematics of a KinematicChain for a full 6-D pose: damped least squares
// (Levenberg-Marquardt with error-dependent damping), joint limits kept by wrapping or clamping,
// random restarts within the limits when an attempt stalls. A result is reported as kSuccess only
// when forward kinematics of the returned q meets both tolerances and q is within the limits.

#include <cstdint>
#include <string>
#include <vector>

#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {

/// Parameters of the IK solvers. Defaults reach FK(IK(X)) = X to 1e-8 m / 1e-8 rad on a 7-joint arm (the default robot's).
struct IkOptions {
  double position_tolerance = 1e-8;     ///< Largest accepted |p_target - p| [m].
  double orientation_tolerance = 1e-8;  ///< Largest accepted rotation angle between target and result [rad].
  int max_iterations = 60;              ///< Iterations per attempt (one seed).
  int max_restarts = 40;                ///< Random seeds tried after the caller's seed (SolveIk).
  double damping = 1e-8;                ///< Constant part of the damping lambda [m^2].
  double error_damping = 0.1;           ///< lambda += error_damping * 0.5 |weighted error|^2 (far: gradient-like).
  double orientation_weight = 0.3;      ///< [m/rad]: weighs rotation errors against position errors.
  double max_step = 1.0;                ///< Largest joint change in one iteration [rad].
  int stall_iterations = 5;             ///< An attempt ends when its error has not dropped 1% for this long.
  std::uint64_t seed = 0;               ///< Seed of the random restarts (results are deterministic).
  double distinct_distance = 0.1;       ///< SolveIkMany: least joint-space distance |q_a - q_b| [rad].
  int attempts_per_solution = 10;       ///< SolveIkMany: seeds tried per wanted solution.
};

/// Outcome of an IK call.
enum class IkStatus {
  kSuccess,       ///< q reaches the target within both tolerances, within the joint limits.
  kNoSolution,    ///< No attempt converged (the target may be unreachable or blocked by joint limits).
  kOutOfReach,    ///< The target is farther from the first joint than the chain can reach.
  kInvalidInput,  ///< The target pose is not finite / not a rotation, or the seed is not finite.
};

/// "success", "no solution", "out of reach", "invalid input".
std::string to_string(IkStatus status);

/// Result of SolveIk. On failure q is the closest configuration found (within limits), not a solution.
struct IkResult {
  IkStatus status = IkStatus::kNoSolution;
  VectorX q;                       ///< Joint positions [rad], chain order.
  double position_error = 0;       ///< |p_target - p(q)| [m].
  double orientation_error = 0;    ///< Rotation angle between target and FK(q) [rad].
  int iterations = 0;              ///< Iterations over all attempts.
  int attempts = 0;                ///< Seeds tried (1 + restarts used).
  bool ok() const { return status == IkStatus::kSuccess; }
};

/// Result of SolveIkMany: distinct solutions, each a kSuccess IkResult.
struct IkManyResult {
  IkStatus status = IkStatus::kNoSolution;  ///< kSuccess when at least one solution was found.
  std::vector<IkResult> solutions;          ///< Pairwise farther apart than IkOptions::distinct_distance.
  int attempts = 0;                         ///< Seeds tried.
};

/// Solves FK(q) = X_target (pose of the chain's tip in its base frame) starting from q_seed, then
/// from random seeds. A seed outside the limits is clamped first.
/// @throws vsrrt::Error when q_seed.size() != chain.num_joints() or the options are invalid
/// (non-positive tolerances, iterations, weight or step) -- misuse; bad data gives kInvalidInput.
IkResult SolveIk(const KinematicChain& chain, const Pose& X_target, const VectorX& q_seed,
                 const IkOptions& options = {});

/// Up to `n` distinct solutions for X_target from different seeds (the mid-range position first,
/// then random ones; at most n * options.attempts_per_solution seeds), in the order found.
/// @throws vsrrt::Error when n < 0 or the options are invalid.
IkManyResult SolveIkMany(const KinematicChain& chain, const Pose& X_target, int n, const IkOptions& options = {});

}  // namespace vsrrt
