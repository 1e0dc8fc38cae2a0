#include "vsrrt/perception/segmentation_drawing.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

Rgb Mix(const Rgb& a, const Rgb& b, double w) {
  return {std::uint8_t(a[0] * (1 - w) + b[0] * w), std::uint8_t(a[1] * (1 - w) + b[1] * w),
          std::uint8_t(a[2] * (1 - w) + b[2] * w)};
}

// Colour of point i: its label tint over its own colour (grey when it has none).
Rgb PointColor(const PointCloud& cloud, const SegmentationResult& r, std::size_t i) {
  const Rgb base = cloud.has_rgb() ? cloud.rgb[i] : Rgb{150, 150, 150};
  const Rgb grey{std::uint8_t((base[0] + base[1] + base[2]) / 3), std::uint8_t((base[0] + base[1] + base[2]) / 3),
                 std::uint8_t((base[0] + base[1] + base[2]) / 3)};
  switch (r.labels[i]) {
    case PointLabel::kInvalid: return {0, 0, 0};
    case PointLabel::kCropped:
    case PointLabel::kBelowTable:
    case PointLabel::kNoise: return Mix(grey, {0, 0, 0}, 0.6);
    case PointLabel::kTable: return Mix(grey, {40, 200, 60}, 0.45);
    case PointLabel::kRobot: return Mix(grey, {40, 90, 255}, 0.6);
    case PointLabel::kObject: return Mix(grey, ClusterColor(r.cluster[i]), 0.75);
  }
  return base;
}

cv::Scalar Scalar(const Rgb& c) { return cv::Scalar(c[0], c[1], c[2]); }  // the Mat is RGB

const int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

// Draws a box's edges through a pinhole (each edge clipped to z >= 0.05 m).
void DrawBoxInImage(cv::Mat& img, const OrientedBox& box, const DrawingCamera& cam, const Rgb& color, int id) {
  const Pose X_CF = cam.X_FC.inverse();
  const auto corners = box.Corners();
  auto project = [&](const Vector3& p_C) {
    const auto uv = cam.intrinsics.Project(p_C);
    return uv ? cv::Point2d(uv->x(), uv->y()) : cv::Point2d(-1e6, -1e6);
  };
  const double z_min = 0.05;
  for (const auto& e : kEdges) {
    Vector3 a = X_CF * corners[e[0]], b = X_CF * corners[e[1]];
    if (a.z() < z_min && b.z() < z_min) continue;
    if (a.z() < z_min) a = a + (b - a) * ((z_min - a.z()) / (b.z() - a.z()));
    if (b.z() < z_min) b = b + (a - b) * ((z_min - b.z()) / (a.z() - b.z()));
    cv::line(img, project(a), project(b), Scalar(color), 1, cv::LINE_AA);
  }
  if (id > 0) {
    const Vector3 top = X_CF * (box.X_FB * Vector3(0, 0, box.size.z() / 2));
    if (top.z() > z_min) {
      const cv::Point2d p = project(top);
      cv::putText(img, std::to_string(id), p + cv::Point2d(3, -3), cv::FONT_HERSHEY_SIMPLEX, 0.45, Scalar(color), 1, cv::LINE_AA);
    }
  }
}

ImageU8 FromMat(const cv::Mat& mat) {
  ImageU8 out(mat.cols, mat.rows, 3);
  for (int v = 0; v < mat.rows; ++v) std::copy(mat.ptr<std::uint8_t>(v), mat.ptr<std::uint8_t>(v) + 3 * mat.cols, out.data.begin() + std::size_t(v) * 3 * mat.cols);
  return out;
}

}  // namespace

Rgb ClusterColor(int k) {
  static const Rgb kPalette[] = {{230, 25, 75},  {255, 225, 25}, {245, 130, 48}, {145, 30, 180}, {70, 240, 240},
                                 {240, 50, 230}, {210, 245, 60}, {250, 190, 212}, {0, 128, 128}, {220, 190, 255},
                                 {170, 110, 40}, {255, 250, 200}, {128, 0, 0},   {170, 255, 195}, {128, 128, 0}};
  const int n = int(sizeof(kPalette) / sizeof(kPalette[0]));
  return kPalette[((k % n) + n) % n];
}

std::optional<CameraIntrinsics> EstimateIntrinsics(const PointCloud& cloud) {
  if (!cloud.organized()) return std::nullopt;
  // Two independent 1D fits: u = fx (x/z) + cx and v = fy (y/z) + cy.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  std::size_t count = 0;
  for (int v = 0; v < cloud.height; v += 2)
    for (int u = 0; u < cloud.width; u += 2) {
      const auto& p = cloud.points[std::size_t(v) * cloud.width + u];
      if (!IsFinitePoint(p) || !(p.z() > 1e-6)) continue;
      const Eigen::Vector2d a(p.x() / p.z(), 1.0), b(p.y() / p.z(), 1.0);
      Au += a * a.transpose();
      bu += a * u;
      Av += b * b.transpose();
      bv += b * v;
      ++count;
    }
  if (count < 100) return std::nullopt;
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  if (!su.allFinite() || !sv.allFinite() || !(su[0] > 0) || !(sv[0] > 0)) return std::nullopt;
  double err2 = 0;
  for (int v = 0; v < cloud.height; v += 2)
    for (int u = 0; u < cloud.width; u += 2) {
      const auto& p = cloud.points[std::size_t(v) * cloud.width + u];
      if (!IsFinitePoint(p) || !(p.z() > 1e-6)) continue;
      const double du = su[0] * p.x() / p.z() + su[1] - u, dv = sv[0] * p.y() / p.z() + sv[1] - v;
      err2 += du * du + dv * dv;
    }
  if (std::sqrt(err2 / double(count)) > 1.0) return std::nullopt;
  CameraIntrinsics K;
  K.width = cloud.width;
  K.height = cloud.height;
  K.fx = su[0];
  K.cx = su[1];
  K.fy = sv[0];
  K.cy = sv[1];
  return K;
}

ImageU8 DrawSegmentation(const PointCloud& cloud, const SegmentationResult& r, const std::optional<DrawingCamera>& camera) {
  if (r.labels.size() != cloud.size() || r.cluster.size() != cloud.size())
    Throw("DrawSegmentation: the result has {} labels for a cloud of {} points", r.labels.size(), cloud.size());
  if (cloud.empty()) return ImageU8(64, 48, 3, 0);

  if (cloud.organized()) {
    cv::Mat img(cloud.height, cloud.width, CV_8UC3);
    for (int v = 0; v < cloud.height; ++v)
      for (int u = 0; u < cloud.width; ++u) {
        const Rgb c = PointColor(cloud, r, std::size_t(v) * cloud.width + u);
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(c[0], c[1], c[2]);
      }
    std::optional<DrawingCamera> cam = camera;
    if (!cam)
      if (auto K = EstimateIntrinsics(cloud)) cam = DrawingCamera{*K, Pose::Identity()};
    if (cam)
      for (const auto& o : r.obstacles)
        DrawBoxInImage(img, OrientedBox{o.X_FB, o.size}, *cam,
                       o.kind == ObstacleKind::kTable ? Rgb{255, 255, 255} : ClusterColor(o.id - 1), o.id);
    return FromMat(img);
  }

  // Top-down onto the table plane (or the xy plane when there is none).
  const Pose X_FP = r.ok() ? PlaneFrame(r.table_plane) : Pose::Identity();
  const Pose X_PF = X_FP.inverse();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<std::pair<double, std::size_t>> order;  // draw low points first
  // The view frames the table, the objects and the robot (everything drawn when there are none).
  bool any_kept = false;
  for (std::size_t i = 0; i < cloud.size() && !any_kept; ++i)
    any_kept = r.labels[i] == PointLabel::kTable || r.labels[i] == PointLabel::kObject || r.labels[i] == PointLabel::kRobot;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const PointLabel l = r.labels[i];
    if (l == PointLabel::kInvalid || l == PointLabel::kCropped) continue;
    const Vector3 p = X_PF * cloud.points[i].cast<double>();
    order.push_back({p.z(), i});
    if (any_kept && l != PointLabel::kTable && l != PointLabel::kObject && l != PointLabel::kRobot) continue;
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  if (order.empty()) return ImageU8(64, 48, 3, 0);
  const int kSize = 800, kMargin = 20;
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
  const double scale = (kSize - 2 * kMargin) / extent.maxCoeff();
  const int w = int(extent.x() * scale) + 2 * kMargin, h = int(extent.y() * scale) + 2 * kMargin;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  auto pixel = [&](const Vector3& p_P) {
    return cv::Point2d(kMargin + (p_P.x() - lo.x()) * scale, h - 1 - (kMargin + (p_P.y() - lo.y()) * scale));
  };
  std::sort(order.begin(), order.end());
  for (const auto& [z, i] : order) {
    const Rgb c = PointColor(cloud, r, i);
    const cv::Point2d p = pixel(X_PF * cloud.points[i].cast<double>());
    if (p.x < -2 || p.y < -2 || p.x > w + 2 || p.y > h + 2) continue;
    cv::circle(img, p, 1, Scalar(c), -1);
  }
  for (const auto& o : r.obstacles) {
    const OrientedBox b{o.X_FB, o.size};
    const auto corners = b.Corners();
    const Rgb color = o.kind == ObstacleKind::kTable ? Rgb{255, 255, 255} : ClusterColor(o.id - 1);
    const int ring[4] = {0, 1, 3, 2};
    for (int k = 0; k < 4; ++k)
      cv::line(img, pixel(X_PF * corners[ring[k]]), pixel(X_PF * corners[ring[(k + 1) % 4]]), Scalar(color), 1, cv::LINE_AA);
    if (o.id > 0)
      cv::putText(img, std::to_string(o.id), pixel(X_PF * corners[3]) + cv::Point2d(2, -2), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  Scalar(color), 1, cv::LINE_AA);
  }
  return FromMat(img);
}

}  // namespace vsrrt
