#include "vsrrt/robot/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr double kTwoPi = 2 * M_PI;

void CheckOptions(const IkOptions& o) {
  if (!(o.position_tolerance > 0) || !(o.orientation_tolerance > 0))
    Throw("IkOptions: tolerances must be > 0, got position {} m, orientation {} rad", o.position_tolerance,
          o.orientation_tolerance);
  if (o.max_iterations < 1 || o.max_restarts < 0 || o.stall_iterations < 1 || o.attempts_per_solution < 1)
    Throw("IkOptions: max_iterations = {}, stall_iterations = {}, attempts_per_solution = {} must be >= 1 and "
          "max_restarts = {} >= 0",
          o.max_iterations, o.stall_iterations, o.attempts_per_solution, o.max_restarts);
  if (!(o.orientation_weight > 0) || !(o.max_step > 0) || !(o.damping >= 0) || !(o.error_damping >= 0) ||
      !(o.distinct_distance >= 0))
    Throw("IkOptions: orientation_weight = {}, max_step = {} must be > 0 and damping = {}, error_damping = {}, "
          "distinct_distance = {} >= 0",
          o.orientation_weight, o.max_step, o.damping, o.error_damping, o.distinct_distance);
}

// Rotation vector (axis * angle) of R, accurate for small angles.
Vector3 LogRotation(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2 * q.vec();
  return q.vec() * (2 * std::atan2(s, q.w()) / s);
}

// The solver, with fixed-size matrices for N joints (or fixed-capacity ones for N = Dynamic).
template <int N>
class Solver {
 public:
  static constexpr int kCap = N == Eigen::Dynamic ? KinematicChain::kMaxJoints : N;
  using VecN = Eigen::Matrix<double, N, 1, Eigen::ColMajor, kCap, 1>;
  using Mat6N = Eigen::Matrix<double, 6, N, Eigen::ColMajor, 6, kCap>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;

  Solver(const KinematicChain& chain, const Pose& X_target, const IkOptions& options)
      : chain_(chain), X_target_(X_target), o_(options), n_(chain.num_joints()), J_(6, n_) {}

  // Wraps joints that left their range by a full turn when that lands inside, else clamps.
  void KeepWithinLimits(VecN& q) const {
    const VectorX& lo = chain_.lower();
    const VectorX& hi = chain_.upper();
    for (int i = 0; i < n_; ++i) {
      if (q[i] > hi[i]) {
        const double wrapped = q[i] - kTwoPi * std::ceil((q[i] - hi[i]) / kTwoPi);
        q[i] = wrapped >= lo[i] ? wrapped : hi[i];
      } else if (q[i] < lo[i]) {
        const double wrapped = q[i] + kTwoPi * std::ceil((lo[i] - q[i]) / kTwoPi);
        q[i] = wrapped <= hi[i] ? wrapped : lo[i];
      }
    }
  }

  // Errors of q: returns the 6-vector [p_t - p; log(R_t R^T)] in the base frame.
  Vector6 Error(const Pose& X) const {
    Vector6 e;
    e.head<3>() = X_target_.translation() - X.translation();
    e.tail<3>() = LogRotation(X_target_.linear() * X.linear().transpose());
    return e;
  }

  // One attempt from q (updated in place). Returns true when converged; sets the errors of q.
  bool Attempt(VecN& q, double* position_error, double* orientation_error, int* iterations) {
    const double w = o_.orientation_weight;
    double best = std::numeric_limits<double>::infinity();
    int since_best = 0;
    Pose X;
    for (int it = 0;; ++it) {
      chain_.ForwardKinematicsAndJacobian(q, &X, J_);
      Vector6 e = Error(X);
      *position_error = e.head<3>().norm();
      *orientation_error = e.tail<3>().norm();
      if (*position_error <= o_.position_tolerance && *orientation_error <= o_.orientation_tolerance) return true;
      if (it == o_.max_iterations) return false;
      ++*iterations;

      // Weighted damped least squares: dq = Jw^T (Jw Jw^T + lambda I)^-1 ew, lambda growing with the error.
      e.tail<3>() *= w;
      J_.template bottomRows<3>() *= w;
      const double cost = e.squaredNorm();
      const double lambda = o_.damping + o_.error_damping * 0.5 * cost;
      Mat6 A = J_.lazyProduct(J_.transpose());
      A.diagonal().array() += lambda;
      const Vector6 y = A.llt().solve(e);
      double dq[kCap];
      double largest = 0;
      for (int i = 0; i < n_; ++i) {
        dq[i] = J_.col(i).dot(y);
        largest = std::max(largest, std::abs(dq[i]));
      }
      const double scale = largest > o_.max_step ? o_.max_step / largest : 1.0;
      for (int i = 0; i < n_; ++i) q[i] += scale * dq[i];
      KeepWithinLimits(q);

      // Stalled (a local minimum or a joint limit): give up this seed.
      if (cost < best * 0.98) {
        best = cost;
        since_best = 0;
      } else if (++since_best >= o_.stall_iterations) {
        chain_.ForwardKinematicsAndJacobian(q, &X, Eigen::Ref<Matrix6X>(J_.leftCols(0)));
        const Vector6 e_end = Error(X);
        *position_error = e_end.head<3>().norm();
        *orientation_error = e_end.tail<3>().norm();
        return *position_error <= o_.position_tolerance && *orientation_error <= o_.orientation_tolerance;
      }
    }
  }

  // Final check with the public FK and the common error measures: never report a wrong answer.
  bool Verify(const VectorX& q, double* position_error, double* orientation_error) const {
    const Pose X = chain_.ForwardKinematics(q);
    *position_error = PositionError(X, X_target_);
    *orientation_error = OrientationError(X, X_target_);
    return chain_.WithinLimits(q) && *position_error <= o_.position_tolerance &&
           *orientation_error <= o_.orientation_tolerance;
  }

  VecN Seed(const VectorX& q) const {
    VecN s = q;
    KeepWithinLimits(s);
    return s;
  }

 private:
  const KinematicChain& chain_;
  const Pose& X_target_;
  const IkOptions& o_;
  const int n_;
  Mat6N J_;
};

// Classifies the input; kSuccess means "go on".
IkStatus CheckInput(const KinematicChain& chain, const Pose& X_target, const IkOptions& options) {
  if (!IsValidPose(X_target)) return IkStatus::kInvalidInput;
  const double distance = (X_target.translation() - chain.first_joint_position()).norm();
  if (distance > chain.reach() + options.position_tolerance) return IkStatus::kOutOfReach;
  return IkStatus::kSuccess;
}

template <int N>
IkResult SolveIkN(const KinematicChain& chain, const Pose& X_target, const VectorX& q_seed, const IkOptions& options) {
  IkResult result;
  result.q = q_seed;
  if (!q_seed.allFinite()) {
    result.status = IkStatus::kInvalidInput;
    return result;
  }
  result.q = chain.Clamp(q_seed);
  if (const IkStatus input = CheckInput(chain, X_target, options); input != IkStatus::kSuccess) {
    result.status = input;
    if (input == IkStatus::kOutOfReach) {
      const Pose X = chain.ForwardKinematics(result.q);
      result.position_error = PositionError(X, X_target);
      result.orientation_error = OrientationError(X, X_target);
    }
    return result;
  }

  Solver<N> solver(chain, X_target, options);
  std::mt19937_64 rng(options.seed);
  double best_cost = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt <= options.max_restarts; ++attempt) {
    typename Solver<N>::VecN q = solver.Seed(attempt == 0 ? result.q : chain.RandomPosition(rng));
    double position_error = 0, orientation_error = 0;
    const bool converged = solver.Attempt(q, &position_error, &orientation_error, &result.iterations);
    result.attempts = attempt + 1;
    const double cost = position_error + options.orientation_weight * orientation_error;
    if (converged) {
      const VectorX q_solution = q;
      if (solver.Verify(q_solution, &position_error, &orientation_error)) {
        result.status = IkStatus::kSuccess;
        result.q = q_solution;
        result.position_error = position_error;
        result.orientation_error = orientation_error;
        return result;
      }
    }
    if (cost < best_cost) {
      best_cost = cost;
      result.q = q;
    }
  }
  result.status = IkStatus::kNoSolution;
  solver.Verify(result.q, &result.position_error, &result.orientation_error);
  return result;
}

template <int N>
IkManyResult SolveIkManyN(const KinematicChain& chain, const Pose& X_target, int n, const IkOptions& options) {
  IkManyResult many;
  if (n == 0) return many;
  if (const IkStatus input = CheckInput(chain, X_target, options); input != IkStatus::kSuccess) {
    many.status = input;
    return many;
  }
  Solver<N> solver(chain, X_target, options);
  std::mt19937_64 rng(options.seed);
  const int max_attempts = n * options.attempts_per_solution;
  while (many.attempts < max_attempts && static_cast<int>(many.solutions.size()) < n) {
    typename Solver<N>::VecN q = solver.Seed(many.attempts == 0 ? chain.MidPosition() : chain.RandomPosition(rng));
    ++many.attempts;
    IkResult r;
    if (!solver.Attempt(q, &r.position_error, &r.orientation_error, &r.iterations)) continue;
    r.q = q;
    if (!solver.Verify(r.q, &r.position_error, &r.orientation_error)) continue;
    bool distinct = true;
    for (const IkResult& s : many.solutions) distinct = distinct && (s.q - r.q).norm() > options.distinct_distance;
    if (!distinct) continue;
    r.status = IkStatus::kSuccess;
    r.attempts = 1;
    many.solutions.push_back(std::move(r));
  }
  many.status = many.solutions.empty() ? IkStatus::kNoSolution : IkStatus::kSuccess;
  return many;
}

}  // namespace

std::string to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kSuccess:
      return "success";
    case IkStatus::kNoSolution:
      return "no solution";
    case IkStatus::kOutOfReach:
      return "out of reach";
    case IkStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

IkResult SolveIk(const KinematicChain& chain, const Pose& X_target, const VectorX& q_seed, const IkOptions& options) {
  CheckOptions(options);
  if (q_seed.size() != chain.num_joints())
    Throw("SolveIk: chain '{}' -> '{}' has {} joints, the seed has {} values", chain.base_link(), chain.tip_link(),
          chain.num_joints(), q_seed.size());
  if (chain.num_joints() == 7) return SolveIkN<7>(chain, X_target, q_seed, options);
  return SolveIkN<Eigen::Dynamic>(chain, X_target, q_seed, options);
}

IkManyResult SolveIkMany(const KinematicChain& chain, const Pose& X_target, int n, const IkOptions& options) {
  CheckOptions(options);
  if (n < 0) Throw("SolveIkMany: the number of solutions must be >= 0, got {}", n);
  if (chain.num_joints() == 7) return SolveIkManyN<7>(chain, X_target, n, options);
  return SolveIkManyN<Eigen::Dynamic>(chain, X_target, n, options);
}

}  // namespace vsrrt
