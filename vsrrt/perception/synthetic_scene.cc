#include "vsrrt/perception/synthetic_scene.h"

#include <cmath>
#include <limits>
#include <random>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Nearest hit t > 0 of the ray o + t d (in the shape frame) with the shape, or kInf.
double HitBox(const Vector3& o, const Vector3& d, const Vector3& half) {
  double t0 = -kInf, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (std::abs(o[i]) > half[i]) return kInf;
      continue;
    }
    double a = (-half[i] - o[i]) / d[i], b = (half[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  return t0 > 1e-9 ? t0 : kInf;
}

double HitCylinder(const Vector3& o, const Vector3& d, double r, double half_len) {
  double best = kInf;
  // Side.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0) {
      const double t = (-b - std::sqrt(disc)) / a;
      if (t > 1e-9 && std::abs(o.z() + t * d.z()) <= half_len) best = t;
    }
  }
  // Caps.
  if (std::abs(d.z()) > 1e-15)
    for (double z : {-half_len, half_len}) {
      const double t = (z - o.z()) / d.z();
      if (t > 1e-9 && t < best) {
        const Vector3 p = o + t * d;
        if (p.x() * p.x() + p.y() * p.y() <= r * r) best = t;
      }
    }
  return best;
}

double HitSphere(const Vector3& o, const Vector3& d, double r) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - c;  // d is unit
  if (disc < 0) return kInf;
  const double t = -b - std::sqrt(disc);
  return t > 1e-9 ? t : kInf;
}

double BoundingRadius(const SyntheticShape& s) {
  switch (s.type) {
    case ShapeType::kBox: return s.size.norm() / 2;
    case ShapeType::kCylinder: return std::hypot(s.size.x(), s.size.y() / 2);
    case ShapeType::kSphere: return s.size.x();
    case ShapeType::kMesh: break;  // synthetic scenes hold primitives only
  }
  return kInf;
}

}  // namespace

void SyntheticScene::AddTable(const Vector3& c, const Vector3& size, double leg_height) {
  SyntheticShape top;
  top.type = ShapeType::kBox;
  top.size = size;
  top.X_WS.translation() = c;
  top.truth = SegmentationGroundTruth::kTable;
  shapes.push_back(top);
  table_normal = Vector3::UnitZ();
  table_top_point = c + Vector3(0, 0, size.z() / 2);
  const double leg = 0.05;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      SyntheticShape s;
      s.type = ShapeType::kBox;
      s.size = Vector3(leg, leg, leg_height);
      s.X_WS.translation() = c + Vector3(sx * (size.x() / 2 - leg), sy * (size.y() / 2 - leg), -size.z() / 2 - leg_height / 2);
      s.truth = SegmentationGroundTruth::kOther;
      shapes.push_back(s);
    }
}

int SyntheticScene::AddBox(const std::string& name, const Vector3& size, const Pose& X_WO) {
  const int index = int(objects.size());
  SyntheticShape s;
  s.type = ShapeType::kBox;
  s.size = size;
  s.X_WS = X_WO;
  s.truth = index;
  shapes.push_back(s);
  objects.push_back({name, OrientedBox{X_WO, size}, false});
  return index;
}

int SyntheticScene::AddCylinder(const std::string& name, double diameter, double height, const Pose& X_WO) {
  const int index = int(objects.size());
  SyntheticShape s;
  s.type = ShapeType::kCylinder;
  s.size = Vector3(diameter / 2, height, 0);
  s.X_WS = X_WO;
  s.truth = index;
  shapes.push_back(s);
  objects.push_back({name, OrientedBox{X_WO, Vector3(diameter, diameter, height)}, true});
  return index;
}

void SyntheticScene::AddRobot(const RobotModel& model, const VectorX& q) {
  if (std::size_t(q.size()) != model.movable_joints().size())
    Throw("AddRobot: got {} joint positions, the model '{}' has {} movable joints", q.size(), model.name(),
          model.movable_joints().size());
  const std::vector<Pose> X_WL = model.LinkPoses(q);
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const Shape& shape : model.links()[l].collision) {
      SyntheticShape s;
      s.type = shape.type;
      s.size = shape.size;
      s.X_WS = X_WL[l] * shape.X_LS;
      s.truth = SegmentationGroundTruth::kRobot;
      shapes.push_back(s);
    }
}

SyntheticScene SyntheticScene::DefaultTabletop() {
  SyntheticScene scene;
  scene.floor_z = -0.93;
  scene.AddTable(Vector3(0.80, 0.0, -0.21), Vector3(0.80, 1.40, 0.04), 0.70);
  const double top = -0.19;
  auto pose = [&](double x, double y, double h, double yaw_deg) {
    return MakePose(Vector3(x, y, top + h / 2), Vector3(0, 0, yaw_deg * M_PI / 180));
  };
  scene.AddBox("cereal_box", Vector3(0.07, 0.19, 0.27), pose(0.86, 0.30, 0.27, 10));
  scene.AddBox("target_box", Vector3(0.12, 0.16, 0.08), pose(0.66, 0.20, 0.08, -15));
  scene.AddCylinder("can", 0.08, 0.16, pose(0.62, 0.42, 0.16, 0));
  scene.AddCylinder("tall_can", 0.10, 0.24, pose(0.92, 0.05, 0.24, 0));
  scene.AddBox("book", Vector3(0.22, 0.15, 0.04), pose(0.75, -0.25, 0.04, 30));
  return scene;
}

SyntheticCamera SyntheticCamera::DefaultPedestal() {
  SyntheticCamera camera;
  camera.X_WC = LookAtPose(Vector3(1.85, 0.0, 0.55), Vector3(0.75, 0.05, -0.19));
  return camera;
}

Pose LookAtPose(const Vector3& eye, const Vector3& target, const Vector3& up) {
  const Vector3 z = (target - eye).normalized();
  Vector3 x = z.cross(up);
  if (x.norm() < 1e-9) x = z.cross(Vector3::UnitX());
  x.normalize();
  Pose X;
  X.linear() << x, z.cross(x), z;
  X.translation() = eye;
  return X;
}

SyntheticFrame RenderSynthetic(const SyntheticScene& scene, const SyntheticCamera& camera) {
  const CameraIntrinsics& K = camera.intrinsics;
  SyntheticFrame frame;
  frame.depth = ImageF(K.width, K.height, 1, std::numeric_limits<float>::quiet_NaN());
  frame.truth.objects = scene.objects;
  frame.truth.table_normal = scene.table_normal;
  frame.truth.table_top_point = scene.table_top_point;
  frame.truth.point_truth.assign(std::size_t(K.width) * K.height, SegmentationGroundTruth::kOther);

  // Shapes in the camera frame, with bounding spheres for quick rejection.
  struct Local { Pose X_SC; Vector3 centre_C; double radius; const SyntheticShape* shape; };
  const Pose X_CW = camera.X_WC.inverse();
  std::vector<Local> local;
  for (const auto& s : scene.shapes) {
    const Pose X_CS = X_CW * s.X_WS;
    local.push_back({X_CS.inverse(), X_CS.translation(), BoundingRadius(s), &s});
  }
  std::mt19937_64 rng(camera.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const Vector3 floor_n_C = X_CW.linear() * Vector3::UnitZ();
  const double floor_d = scene.floor_z ? -(floor_n_C.dot(X_CW * Vector3(0, 0, *scene.floor_z))) : 0;

  const std::vector<Eigen::Vector2d> rays = K.PixelGridToNormalized();
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector2d& xy = rays[std::size_t(v) * K.width + u];
      const Vector3 ray(xy.x(), xy.y(), 1.0);
      const Vector3 d = ray.normalized();
      double best = kInf;
      int truth = SegmentationGroundTruth::kOther;
      for (const Local& l : local) {
        // Bounding sphere test (origin is the camera).
        const double b = l.centre_C.dot(d);
        if ((l.centre_C - b * d).squaredNorm() > l.radius * l.radius || b + l.radius < 0 || b - l.radius > best) continue;
        const Vector3 o_S = l.X_SC.translation();
        const Vector3 d_S = l.X_SC.linear() * d;
        double t = kInf;
        switch (l.shape->type) {
          case ShapeType::kBox: t = HitBox(o_S, d_S, l.shape->size / 2); break;
          case ShapeType::kCylinder: t = HitCylinder(o_S, d_S, l.shape->size.x(), l.shape->size.y() / 2); break;
          case ShapeType::kSphere: t = HitSphere(o_S, d_S, l.shape->size.x()); break;
          case ShapeType::kMesh: break;  // synthetic scenes hold primitives only
        }
        if (t < best) {
          best = t;
          truth = l.shape->truth;
        }
      }
      if (scene.floor_z) {
        const double denom = floor_n_C.dot(d);
        if (std::abs(denom) > 1e-12) {
          const double t = -floor_d / denom;
          if (t > 1e-9 && t < best) {
            best = t;
            truth = SegmentationGroundTruth::kOther;
          }
        }
      }
      if (!std::isfinite(best)) continue;
      double z = best * d.z();  // depth along the optical axis
      if (z > camera.z_far) continue;
      const std::size_t i = std::size_t(v) * K.width + u;
      // Only the top face of the table is "table"; its edges and legs are something else.
      if (truth == SegmentationGroundTruth::kTable &&
          (camera.X_WC * Vector3(best * d) - scene.table_top_point).dot(scene.table_normal) < -1e-3)
        truth = SegmentationGroundTruth::kOther;
      frame.truth.point_truth[i] = truth;
      if (camera.sigma_base > 0 || camera.sigma_quadratic > 0)
        z += (camera.sigma_base + camera.sigma_quadratic * z * z) * gauss(rng);
      if (camera.dropout > 0 && uniform(rng) < camera.dropout) continue;
      frame.depth.data[i] = float(z);
    }
  return frame;
}

namespace {

// The signed distance of a point given in the shape's own frame.
double SignedDistanceInShape(const SyntheticShape& shape, const Vector3& p) {
  switch (shape.type) {
    case ShapeType::kBox: {
      const Vector3 q = p.cwiseAbs() - shape.size / 2;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - shape.size.x(), std::abs(p.z()) - shape.size.y() / 2);
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case ShapeType::kSphere: return p.norm() - shape.size.x();
    case ShapeType::kMesh: break;  // synthetic scenes hold primitives only
  }
  return kInf;
}

}  // namespace

double SignedDistance(const SyntheticShape& shape, const Vector3& p_W) {
  return SignedDistanceInShape(shape, shape.X_WS.inverse() * p_W);
}

SegmentationGroundTruth GroundTruthForCloud(const SyntheticScene& scene, const PointCloud& cloud_W, double margin) {
  SegmentationGroundTruth truth;
  truth.objects = scene.objects;
  truth.table_normal = scene.table_normal;
  truth.table_top_point = scene.table_top_point;
  truth.point_truth.assign(cloud_W.size(), SegmentationGroundTruth::kOther);
  // Each shape's inverse pose once, and its bounding sphere: a point farther from the sphere than the
  // best distance so far is farther from the shape too (|distance| >= distance to the sphere), so the
  // shape is passed over without changing the answer.
  struct Bound { Pose X_SW; Vector3 centre_W; double radius; };
  std::vector<Bound> bounds;
  for (const auto& shape : scene.shapes) bounds.push_back({shape.X_WS.inverse(), shape.X_WS.translation(), BoundingRadius(shape)});
  for (std::size_t i = 0; i < cloud_W.size(); ++i) {
    if (!IsFinitePoint(cloud_W.points[i])) continue;
    const Vector3 p = cloud_W.points[i].cast<double>();
    double best = margin;
    const SyntheticShape* nearest = nullptr;
    for (std::size_t k = 0; k < scene.shapes.size(); ++k) {
      const Bound& b = bounds[k];
      if ((p - b.centre_W).norm() - b.radius > best + 1e-9) continue;
      const double d = std::abs(SignedDistanceInShape(scene.shapes[k], b.X_SW * p));
      if (d <= best) {
        best = d;
        nearest = &scene.shapes[k];
      }
    }
    int code = nearest ? nearest->truth : SegmentationGroundTruth::kOther;
    // Table: only points whose nearest face of the slab is its top.
    if (code == SegmentationGroundTruth::kTable && nearest->type == ShapeType::kBox) {
      const Vector3 p_S = nearest->X_WS.inverse() * p;
      const Vector3 q = p_S.cwiseAbs() - nearest->size / 2;
      Eigen::Index face;
      q.maxCoeff(&face);
      if (face != 2 || p_S.z() < 0) code = SegmentationGroundTruth::kOther;
    }
    truth.point_truth[i] = code;
  }
  return truth;
}

}  // namespace vsrrt
