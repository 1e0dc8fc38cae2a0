#include "vsrrt/perception/plane_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "vsrrt/common/split_mix64.h"

namespace vsrrt {
namespace {

// SplitMix64 with an index below n (same sequence on every platform).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : mix_(seed) {}
  std::uint64_t Next() { return mix_.Next(); }
  std::size_t Below(std::size_t n) { return std::size_t(Next() % n); }
  double Uniform() { return mix_.Uniform(); }

 private:
  SplitMix64 mix_;
};

// Counts |a x + b y + c z + d| < t over structure-of-arrays points (vectorizes).
int CountInliers(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z, float a,
                 float b, float c, float d, float t) {
  int count = 0;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) count += std::abs(a * x[i] + b * y[i] + c * z[i] + d) < t;
  return count;
}

// Least-squares plane through the given coordinates, in double.
bool FitSoA(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z,
            const std::vector<int>& use, Plane* plane) {
  if (use.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : use) mean += Eigen::Vector3d(x[i], y[i], z[i]);
  mean /= double(use.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : use) {
    const Eigen::Vector3d d = Eigen::Vector3d(x[i], y[i], z[i]) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (!n.allFinite() || eig.eigenvalues()(1) <= 1e-18) return false;  // collinear
  plane->normal = n.normalized();
  plane->offset = -plane->normal.dot(mean);
  return true;
}

}  // namespace

double AngleBetweenDeg(const Vector3& a, const Vector3& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
}

Plane OrientPlane(Plane plane, const Vector3& up) {
  if (plane.normal.dot(up) < 0) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  return plane;
}

Plane FitPlaneLeastSquares(PointSpan points, const std::vector<int>& indices, const Vector3& up) {
  std::vector<float> x, y, z;
  std::vector<int> use(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const auto& p = points[indices[k]];
    x.push_back(p.x());
    y.push_back(p.y());
    z.push_back(p.z());
    use[k] = int(k);
  }
  Plane plane;
  FitSoA(x, y, z, use, &plane);
  return OrientPlane(plane, up);
}

PlaneFit FitPlaneRansac(PointSpan points, const std::vector<int>& candidates,
                        const PlaneParams& params, const Vector3& sensor_origin) {
  PlaneFit fit;
  const std::size_t n = candidates.size();
  if (n < 3) return fit;
  Rng rng(params.seed);

  // Stratified subsample of the candidates (one random pick per stratum), as structure of arrays.
  const std::size_t m = std::min<std::size_t>(n, std::size_t(params.sample_size));
  std::vector<float> x(m), y(m), z(m);
  for (std::size_t i = 0; i < m; ++i) {
    const double stride = double(n) / double(m);
    const std::size_t k = std::min(n - 1, std::size_t((double(i) + rng.Uniform()) * stride));
    const Eigen::Vector3f& p = points[candidates[k]];
    x[i] = p.x();
    y[i] = p.y();
    z[i] = p.z();
  }

  const Vector3 axis = params.expected_normal.normalized();
  const double cos_max = std::cos(params.max_normal_angle_deg * M_PI / 180.0);
  const float t = float(params.distance_threshold);

  // RANSAC with the adaptive bound on the number of hypotheses.
  int best_count = -1;
  Eigen::Vector4d best = Eigen::Vector4d::Zero();
  double needed = params.max_iterations;
  const int max_draws = 20 * params.max_iterations;
  for (int draw = 0; draw < max_draws && fit.iterations < std::min<double>(needed, params.max_iterations); ++draw) {
    const std::size_t i0 = rng.Below(m), i1 = rng.Below(m), i2 = rng.Below(m);
    if (i0 == i1 || i1 == i2 || i0 == i2) continue;
    const Eigen::Vector3d p0(x[i0], y[i0], z[i0]), p1(x[i1], y[i1], z[i1]), p2(x[i2], y[i2], z[i2]);
    Eigen::Vector3d nrm = (p1 - p0).cross(p2 - p0);
    const double len = nrm.norm();
    if (!(len > 1e-12)) continue;
    nrm /= len;
    if (params.constrain_normal && std::abs(nrm.dot(axis)) < cos_max) continue;
    ++fit.iterations;
    const double d = -nrm.dot(p0);
    const int count = CountInliers(x, y, z, float(nrm.x()), float(nrm.y()), float(nrm.z()), float(d), t);
    if (count > best_count) {
      best_count = count;
      best << nrm, d;
      const double w = double(count) / double(m);
      const double miss = 1 - w * w * w;
      needed = miss <= 1e-12 ? 1.0 : std::log(1 - params.probability) / std::log(miss);
    }
  }
  if (best_count < 3) return fit;

  // Least-squares refits on the subsample's inliers.
  Plane plane{best.head<3>(), best[3]};
  std::vector<int> use;
  for (int r = 0; r < params.refine_iterations; ++r) {
    use.clear();
    for (std::size_t i = 0; i < m; ++i)
      if (std::abs(plane.normal.x() * x[i] + plane.normal.y() * y[i] + plane.normal.z() * z[i] + plane.offset) < t)
        use.push_back(int(i));
    Plane refit;
    if (!FitSoA(x, y, z, use, &refit)) break;
    if (params.constrain_normal && std::abs(refit.normal.dot(axis)) < cos_max) break;
    plane = refit;
  }

  // Orientation: towards the expected normal, or towards the sensor.
  if (params.constrain_normal) {
    plane = OrientPlane(plane, axis);
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < m; ++i) mean += Eigen::Vector3d(x[i], y[i], z[i]);
    mean /= double(m);
    plane = OrientPlane(plane, sensor_origin - plane.Project(mean));
  }

  // Inliers over all candidates.
  const Eigen::Vector3f nf = plane.normal.cast<float>();
  const float df = float(plane.offset);
  int count = 0;
  for (int idx : candidates) count += std::abs(nf.dot(points[idx]) + df) < t;
  fit.plane = plane;
  fit.num_inliers = count;
  fit.found = count >= params.min_inliers;
  return fit;
}

}  // namespace vsrrt
