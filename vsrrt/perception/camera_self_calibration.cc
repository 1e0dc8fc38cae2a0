#include "vsrrt/perception/camera_self_calibration.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_rejection_median_distance.h>
#include <pcl/registration/icp.h>

#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/point_cloud.h"

namespace vsrrt {
namespace {

// Points and outward normals on one primitive's surface (shape frame), about `s` apart.
void SampleShape(const Shape& shape, double s, std::vector<Vector3>* p, std::vector<Vector3>* n) {
  const auto add = [&](const Vector3& point, const Vector3& normal) {
    p->push_back(point);
    n->push_back(normal);
  };
  switch (shape.type) {
    case ShapeType::kBox: {
      const Vector3 h = shape.size / 2;
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const int nu = std::max(1, int(std::ceil(shape.size[u] / s))), nv = std::max(1, int(std::ceil(shape.size[v] / s)));
        for (int sign : {-1, 1})
          for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) {
              Vector3 q = Vector3::Zero(), normal = Vector3::Zero();
              q[axis] = sign * h[axis];
              q[u] = -h[u] + shape.size[u] * (i + 0.5) / nu;
              q[v] = -h[v] + shape.size[v] * (j + 0.5) / nv;
              normal[axis] = sign;
              add(q, normal);
            }
      }
      break;
    }
    case ShapeType::kCylinder: {
      const double r = shape.size[0], len = shape.size[1];
      const int na = std::max(6, int(std::ceil(2 * M_PI * r / s))), nz = std::max(1, int(std::ceil(len / s)));
      for (int a = 0; a < na; ++a) {
        const double angle = 2 * M_PI * (a + 0.5) / na;
        const Vector3 radial(std::cos(angle), std::sin(angle), 0);
        for (int k = 0; k < nz; ++k) add(r * radial + Vector3(0, 0, -len / 2 + len * (k + 0.5) / nz), radial);
      }
      const int nr = std::max(1, int(std::ceil(r / s)));
      for (int sign : {-1, 1})
        for (int i = 0; i < nr; ++i) {
          const double rho = r * (i + 0.5) / nr;
          const int ring = std::max(3, int(std::ceil(2 * M_PI * rho / s)));
          for (int a = 0; a < ring; ++a) {
            const double angle = 2 * M_PI * (a + 0.5) / ring;
            add(Vector3(rho * std::cos(angle), rho * std::sin(angle), sign * len / 2), Vector3(0, 0, sign));
          }
        }
      break;
    }
    case ShapeType::kSphere: {
      // A Fibonacci lattice of about 4 pi r^2 / s^2 points.
      const double r = shape.size[0];
      const int count = std::max(12, int(std::ceil(4 * M_PI * r * r / (s * s))));
      const double golden = M_PI * (3 - std::sqrt(5.0));
      for (int i = 0; i < count; ++i) {
        const double z = 1 - 2 * (i + 0.5) / count, rho = std::sqrt(1 - z * z);
        const Vector3 d(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
        add(r * d, d);
      }
      break;
    }
    case ShapeType::kMesh: {
      if (!shape.mesh) break;
      const TriangleMesh& m = *shape.mesh;
      for (const auto& t : m.triangles) {
        const Vector3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        const Vector3 cross = (b - a).cross(c - a);
        const double area = cross.norm() / 2;
        if (area <= 0) continue;
        // A triangular grid of k(k+1)/2 points, k from the area.
        const int k = std::max(1, int(std::ceil(std::sqrt(2 * area) / s)));
        for (int i = 0; i < k; ++i)
          for (int j = 0; i + j < k; ++j) add(a + (b - a) * ((i + 1.0 / 3) / k) + (c - a) * ((j + 1.0 / 3) / k), cross.normalized());
      }
      break;
    }
  }
}

pcl::PointNormal ToPcl(const Vector3& p, const Vector3& n) {
  pcl::PointNormal q;
  q.x = float(p.x()), q.y = float(p.y()), q.z = float(p.z());
  q.normal_x = float(n.x()), q.normal_y = float(n.y()), q.normal_z = float(n.z());
  return q;
}

}  // namespace

void CameraSelfCalibrationParams::Validate() const {
  const auto positive = [](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) Throw("camera_calibration.{} = {} must be > 0", field, v);
  };
  positive(model_spacing, "model_spacing");
  positive(max_translation_m, "max_translation_m");
  positive(max_rotation_deg, "max_rotation_deg");
  positive(floor_spacing, "floor_spacing");
  if (!(min_conditioning >= 0 && min_conditioning < 1))
    Throw("camera_calibration.min_conditioning = {} must be in [0, 1)", min_conditioning);
  if (!(median_factor >= 0) || !std::isfinite(median_factor))
    Throw("camera_calibration.median_factor = {} must be >= 0", median_factor);
  if (cloud_stride < 1) Throw("camera_calibration.cloud_stride = {} must be >= 1", cloud_stride);
  if (iterations_per_stage < 1) Throw("camera_calibration.iterations_per_stage = {} must be >= 1", iterations_per_stage);
  if (min_correspondences < 6) Throw("camera_calibration.min_correspondences = {} must be >= 6", min_correspondences);
  if (correspondence_distances.empty()) Throw("camera_calibration.correspondence_distances must not be empty");
  for (double d : correspondence_distances) positive(d, "correspondence_distances[]");
}

CameraSelfCalibrationParams CameraSelfCalibrationParams::FromYaml(const YAML::Node& node, const std::string& context) {
  CameraSelfCalibrationParams p;
  if (!node) return p;
  CheckFields(node,
              {"links", "model_spacing", "cloud_stride", "correspondence_distances", "iterations_per_stage",
               "min_correspondences", "max_translation_m", "max_rotation_deg", "floor", "floor_spacing", "median_factor",
               "min_conditioning"},
              context);
  p.links = ReadFieldOr(node, "links", context, p.links);
  p.model_spacing = ReadFieldOr(node, "model_spacing", context, p.model_spacing);
  p.cloud_stride = ReadFieldOr(node, "cloud_stride", context, p.cloud_stride);
  p.correspondence_distances = ReadFieldOr(node, "correspondence_distances", context, p.correspondence_distances);
  p.iterations_per_stage = ReadFieldOr(node, "iterations_per_stage", context, p.iterations_per_stage);
  p.min_correspondences = ReadFieldOr(node, "min_correspondences", context, p.min_correspondences);
  p.max_translation_m = ReadFieldOr(node, "max_translation_m", context, p.max_translation_m);
  p.max_rotation_deg = ReadFieldOr(node, "max_rotation_deg", context, p.max_rotation_deg);
  p.floor = ReadFieldOr(node, "floor", context, p.floor);
  p.floor_spacing = ReadFieldOr(node, "floor_spacing", context, p.floor_spacing);
  p.median_factor = ReadFieldOr(node, "median_factor", context, p.median_factor);
  p.min_conditioning = ReadFieldOr(node, "min_conditioning", context, p.min_conditioning);
  WithErrorContext(context, [&] { p.Validate(); });
  return p;
}

nlohmann::json CameraSelfCalibrationParams::ToJson() const {
  return {{"links", links},
          {"model_spacing", model_spacing},
          {"cloud_stride", cloud_stride},
          {"correspondence_distances", correspondence_distances},
          {"iterations_per_stage", iterations_per_stage},
          {"min_correspondences", min_correspondences},
          {"max_translation_m", max_translation_m},
          {"max_rotation_deg", max_rotation_deg},
          {"floor", floor},
          {"floor_spacing", floor_spacing},
          {"median_factor", median_factor},
          {"min_conditioning", min_conditioning}};
}

std::string to_string(CameraCalibrationStatus status) {
  switch (status) {
    case CameraCalibrationStatus::kOk: return "ok";
    case CameraCalibrationStatus::kNoModelPoints: return "no_model_points";
    case CameraCalibrationStatus::kTooFewPoints: return "too_few_points";
    case CameraCalibrationStatus::kRejected: return "rejected";
  }
  return "unknown";
}

nlohmann::json CameraCalibrationResult::ToJson() const {
  const Eigen::AngleAxisd aa(correction.linear());
  return {{"status", to_string(status)},
          {"message", message},
          {"correction", {{"translation_mm", vsrrt::ToJson(Vector3(1e3 * correction.translation()))},
                          {"rotation_deg", vsrrt::ToJson(Vector3(kRadToDeg * aa.angle() * aa.axis()))}}},
          {"camera_moved_mm", 1e3 * (X_WC.translation() - X_WC_believed.translation()).norm()},
          {"camera_pose_believed", vsrrt::ToJson(X_WC_believed)},
          {"camera_pose", vsrrt::ToJson(X_WC)},
          {"model_points", model_points},
          {"floor_points", floor_points},
          {"floor_z", std::isfinite(floor_z) ? nlohmann::json(floor_z) : nlohmann::json(nullptr)},
          {"cloud_points", cloud_points},
          {"correspondences", correspondences},
          {"link_correspondences", link_correspondences},
          {"conditioning", conditioning},
          {"rms_mm", 1e3 * rms_m},
          {"time_ms", time_ms}};
}

void SampleRobotSurface(const RobotModel& model, const VectorX& q, const std::vector<std::string>& links, double spacing,
                        std::vector<Vector3>* points, std::vector<Vector3>* normals) {
  std::vector<int> chosen;
  if (links.empty())
    for (int l = 0; l < int(model.links().size()); ++l) chosen.push_back(l);
  else
    for (const std::string& name : links) {
      const std::optional<int> l = model.FindLink(name);
      if (!l) Throw("camera_calibration.links: the robot has no link '{}'", name);
      chosen.push_back(*l);
    }
  const std::vector<Pose> X_WL = model.LinkPoses(q);
  std::vector<Vector3> p, n;
  for (int l : chosen)
    for (const Shape& shape : model.links()[l].collision) {
      p.clear();
      n.clear();
      SampleShape(shape, spacing, &p, &n);
      const Pose X_WS = X_WL[l] * shape.X_LS;
      for (std::size_t i = 0; i < p.size(); ++i) {
        points->push_back(X_WS * p[i]);
        normals->push_back(X_WS.linear() * n[i]);
      }
    }
}

namespace {

using PclCloud = pcl::PointCloud<pcl::PointNormal>;

// Target points on the floor plane z = floor_z (normal +z), a grid of `spacing` over the xy extent of the
// cloud's usable points within `reach` of that plane (padded by reach): the floor the camera may see.
void AddFloorTarget(const PointCloud& cloud, const std::vector<std::uint8_t>* usable, int stride, double floor_z,
                    double reach, double spacing, PclCloud* target) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (int v = 0; v < int(cloud.height); v += stride)
    for (int u = 0; u < int(cloud.width); u += stride) {
      const std::size_t i = std::size_t(v) * cloud.width + u;
      const Eigen::Vector3f& p = cloud.points[i];
      if (!IsFinitePoint(p) || (usable && !(*usable)[i]) || std::abs(p.z() - floor_z) > reach) continue;
      lo = lo.cwiseMin(p.head<2>().cast<double>());
      hi = hi.cwiseMax(p.head<2>().cast<double>());
    }
  if (!(lo.x() <= hi.x())) return;
  lo -= Eigen::Vector2d::Constant(reach);
  hi += Eigen::Vector2d::Constant(reach);
  for (double x = lo.x(); x <= hi.x(); x += spacing)
    for (double y = lo.y(); y <= hi.y(); y += spacing) target->push_back(ToPcl(Vector3(x, y, floor_z), Vector3::UnitZ()));
}

// The cloud's usable points (one in stride x stride) within `reach` of a target point; `near_links` counts
// those whose nearest target point is one of the first `link_points` (the links, not the floor).
PclCloud::Ptr SourceNearTarget(const PointCloud& cloud, const std::vector<std::uint8_t>* usable, int stride,
                               const pcl::KdTreeFLANN<pcl::PointNormal>& tree, double reach, int link_points,
                               int* near_links) {
  *near_links = 0;
  auto source = pcl::make_shared<PclCloud>();
  std::vector<int> index(1);
  std::vector<float> d2(1);
  for (int v = 0; v < int(cloud.height); v += stride)
    for (int u = 0; u < int(cloud.width); u += stride) {
      const std::size_t i = std::size_t(v) * cloud.width + u;
      const Eigen::Vector3f& p = cloud.points[i];
      if (!IsFinitePoint(p) || (usable && !(*usable)[i])) continue;
      pcl::PointNormal s = ToPcl(p.cast<double>(), Vector3::Zero());
      if (tree.nearestKSearch(s, 1, index, d2) == 1 && d2[0] <= reach * reach) {
        source->push_back(s);
        *near_links += index[0] < link_points;
      }
    }
  return source;
}

// How well the source's pairs with their nearest target points (within reach) fix the six degrees of freedom
// of point-to-plane ICP: the smallest over the largest eigenvalue of sum [p x n; n] [p x n; n]^T (0: a
// direction along which every pair slides, e.g. the height when every normal is horizontal).
double PointToPlaneConditioning(const PclCloud& source, const PclCloud& target,
                                const pcl::KdTreeFLANN<pcl::PointNormal>& tree, double reach) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<int> index(1);
  std::vector<float> d2(1);
  for (const pcl::PointNormal& s : source) {
    if (tree.nearestKSearch(s, 1, index, d2) != 1 || d2[0] > reach * reach) continue;
    const pcl::PointNormal& t = target[index[0]];
    const Vector3 p(t.x, t.y, t.z), n(t.normal_x, t.normal_y, t.normal_z);
    Eigen::Matrix<double, 6, 1> row;
    row << p.cross(n), n;
    A += row * row.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A, Eigen::EigenvaluesOnly);
  const double largest = eig.eigenvalues()(5);
  return largest > 0 ? eig.eigenvalues()(0) / largest : 0;
}

// Point-to-plane ICP, coarse to fine; each stage starts from the last one's transform. Returns T and the
// source aligned by it.
Eigen::Matrix4d RegisterCoarseToFine(const PclCloud::Ptr& source, const PclCloud::Ptr& target,
                                     const CameraSelfCalibrationParams& params, PclCloud* aligned) {
  pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal, double> icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaximumIterations(params.iterations_per_stage);
  icp.setTransformationEpsilon(1e-12);
  icp.setEuclideanFitnessEpsilon(1e-12);
  // Robust to the cloud's other things near the model (objects, the arm's own kinematic error): pairs
  // farther than median_factor x the median pair distance are dropped at each iteration.
  if (params.median_factor > 0) {
    auto rejector = pcl::make_shared<pcl::registration::CorrespondenceRejectorMedianDistance>();
    rejector->setMedianFactor(params.median_factor);
    icp.addCorrespondenceRejector(rejector);
  }
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (double distance : params.correspondence_distances) {
    icp.setMaxCorrespondenceDistance(distance);
    icp.align(*aligned, T);
    T = icp.getFinalTransformation();
    if (!T.allFinite()) break;  // degenerate: the caller refuses it
  }
  return T;
}

}  // namespace

CameraCalibrationResult CalibrateCameraFromRobot(const ImageF& depth, const CameraIntrinsics& K, const Pose& X_WC_believed,
                                                 const RobotModel& model, const VectorX& q,
                                                 const CameraSelfCalibrationParams& params,
                                                 const std::vector<std::uint8_t>* usable) {
  params.Validate();
  if (usable && usable->size() != depth.data.size())
    Throw("camera self-calibration: the mask has {} pixels, the depth image {}", usable->size(), depth.data.size());
  if (depth.width != K.width || depth.height != K.height || depth.channels != 1)
    Throw("camera self-calibration: depth image is {}x{}x{} but the intrinsics are {}x{}", depth.width, depth.height,
          depth.channels, K.width, K.height);
  const auto t0 = std::chrono::steady_clock::now();
  CameraCalibrationResult r;
  r.X_WC_believed = r.X_WC = X_WC_believed;
  const auto done = [&](CameraCalibrationStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.time_ms = MsSince(t0);
    return r;
  };

  // The model's surface facing the believed camera (the far sides cannot be seen).
  std::vector<Vector3> points, normals;
  SampleRobotSurface(model, q, params.links, params.model_spacing, &points, &normals);
  auto target = pcl::make_shared<PclCloud>();
  const Vector3 eye = X_WC_believed.translation();
  for (std::size_t i = 0; i < points.size(); ++i)
    if (normals[i].dot(eye - points[i]) > 0) target->push_back(ToPcl(points[i], normals[i]));
  r.model_points = int(target->size());
  if (target->size() < 3) return done(CameraCalibrationStatus::kNoModelPoints, "no model surface faces the camera");

  // The floor under the lowest point of the chosen links, where the cloud may see it.
  const PointCloud cloud = PointCloudFromDepth(depth, K, X_WC_believed);
  const double reach = params.correspondence_distances.front();
  if (params.floor) {
    r.floor_z = INFINITY;
    for (const Vector3& p : points) r.floor_z = std::min(r.floor_z, p.z());
    AddFloorTarget(cloud, usable, params.cloud_stride, r.floor_z, reach, params.floor_spacing, target.get());
    r.floor_points = int(target->size()) - r.model_points;
  }

  // The cloud (believed pose) near the model: within the first stage's distance of a model point.
  pcl::KdTreeFLANN<pcl::PointNormal> tree;
  tree.setInputCloud(target);
  int near_links = 0;
  const PclCloud::Ptr source = SourceNearTarget(cloud, usable, params.cloud_stride, tree, reach, r.model_points, &near_links);
  r.cloud_points = int(source->size());
  if (near_links < params.min_correspondences)
    return done(CameraCalibrationStatus::kTooFewPoints,
                fmt::format("{} cloud points within {} m of the links' model{} (at least {} needed)", near_links, reach,
                            params.floor ? fmt::format(", {} more near the floor", source->size() - near_links) : "",
                            params.min_correspondences));

  // A pose the points in view cannot fix is refused before ICP (whose linear solve would be singular).
  r.conditioning = PointToPlaneConditioning(*source, *target, tree, reach);
  if (r.conditioning < params.min_conditioning)
    return done(CameraCalibrationStatus::kRejected,
                fmt::format("the points in view do not fix the pose (conditioning {:.2g} < {:.2g}: a direction along "
                            "which every pair slides; with fixed links seen from the side, add the floor): the "
                            "believed pose is kept",
                            r.conditioning, params.min_conditioning));

  PclCloud aligned;
  const Eigen::Matrix4d T = RegisterCoarseToFine(source, target, params, &aligned);
  if (!T.allFinite())
    return done(CameraCalibrationStatus::kRejected,
                "ICP's correction is not finite (a degenerate registration: no correspondences on the links?): the "
                "believed pose is kept");
  r.correction.matrix() = T;
  // Orthonormalize (float clouds, double estimation: the rotation is within 1e-7 of one).
  r.correction.linear() = Eigen::Quaterniond(r.correction.rotation()).normalized().toRotationMatrix();

  // The fit's residual on the last stage's correspondences.
  const double last = params.correspondence_distances.back();
  double sum = 0;
  std::vector<int> index(1);
  std::vector<float> d2(1);
  for (const pcl::PointNormal& s : aligned) {
    if (tree.nearestKSearch(s, 1, index, d2) == 1 && d2[0] <= last * last) {
      ++r.correspondences;
      r.link_correspondences += index[0] < r.model_points;
      sum += d2[0];
    }
  }
  r.rms_m = r.correspondences > 0 ? std::sqrt(sum / r.correspondences) : NAN;
  // How far the camera itself moves (the correction's own translation is about the world's origin: a turn of
  // 3 deg about the camera's centre alone has one of ~10 cm at 2 m from it).
  const double moved = ((r.correction * X_WC_believed).translation() - X_WC_believed.translation()).norm();
  const double turned = kRadToDeg * Eigen::AngleAxisd(r.correction.linear()).angle();
  if (r.link_correspondences < params.min_correspondences || moved > params.max_translation_m ||
      turned > params.max_rotation_deg) {
    const std::string why = fmt::format("ICP's correction (the camera moved {:.1f} mm, turned {:.2f} deg, {} "
                                        "correspondences on the links) is beyond the limits ({} m, {} deg, {} "
                                        "correspondences): the believed pose is kept",
                                        1e3 * moved, turned, r.link_correspondences, params.max_translation_m,
                                        params.max_rotation_deg, params.min_correspondences);
    r.correction = Pose::Identity();
    return done(CameraCalibrationStatus::kRejected, why);
  }
  r.X_WC = r.correction * X_WC_believed;
  return done(CameraCalibrationStatus::kOk, "");
}

}  // namespace vsrrt
