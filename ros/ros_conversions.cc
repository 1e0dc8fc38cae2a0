#include "ros/ros_conversions.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include <cv_bridge/cv_bridge.h>
#include <fmt/format.h>
#include <opencv2/core.hpp>
#include <sensor_msgs/image_encodings.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include "vsrrt/common/error.h"

namespace vsrrt::ros1 {
namespace {

// An image of ours as a cv::Mat sharing its data (for cv_bridge).
template <typename T>
cv::Mat Wrap(const Image<T>& image, int depth) {
  return cv::Mat(image.height, image.width, CV_MAKETYPE(depth, image.channels),
                 const_cast<T*>(image.data.data()));
}

// A cv::Mat (continuous or not) copied into one of our images.
template <typename T>
Image<T> Copy(const cv::Mat& mat) {
  Image<T> out(mat.cols, mat.rows, mat.channels());
  const std::size_t row_bytes = std::size_t(mat.cols) * mat.channels() * sizeof(T);
  for (int v = 0; v < mat.rows; ++v) std::memcpy(out.data.data() + std::size_t(v) * mat.cols * mat.channels(), mat.ptr(v), row_bytes);
  return out;
}

cv_bridge::CvImageConstPtr Convert(const sensor_msgs::Image& msg, const std::string& encoding, const std::string& what) {
  if (msg.width == 0 || msg.height == 0) Throw("{}: the image is empty ({}x{})", what, msg.width, msg.height);
  try {
    return cv_bridge::toCvCopy(msg, encoding);
  } catch (const std::exception& e) {
    Throw("{}: cannot read encoding '{}' as {}: {}", what, msg.encoding, encoding, e.what());
  }
}

std_msgs::ColorRGBA Colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

const char* TruthNamespace(int truth) {
  switch (truth) {
    case SegmentationGroundTruth::kTable: return "table";
    case SegmentationGroundTruth::kRobot: return "robot";
    case SegmentationGroundTruth::kOther: return "other";
    default: return "object";
  }
}

void CheckQuaternion(double x, double y, double z, double w, const std::string& what) {
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  if (!std::isfinite(n) || n < 1e-9) Throw("{}: the orientation ({}, {}, {}, {}) is not a rotation", what, x, y, z, w);
}

}  // namespace

sensor_msgs::Image ToImageMsg(const ImageU8& image, const std_msgs::Header& header) {
  if (image.channels != 1 && image.channels != 3) Throw("ToImageMsg: {} channels (1 or 3 expected)", image.channels);
  const std::string encoding = image.channels == 3 ? sensor_msgs::image_encodings::RGB8 : sensor_msgs::image_encodings::MONO8;
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, encoding, Wrap(image, CV_8U)).toImageMsg(msg);
  return msg;
}

sensor_msgs::Image ToImageMsg(const ImageF& image, const std_msgs::Header& header) {
  if (image.channels != 1) Throw("ToImageMsg: a float image has {} channels (1 expected)", image.channels);
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, sensor_msgs::image_encodings::TYPE_32FC1, Wrap(image, CV_32F)).toImageMsg(msg);
  return msg;
}

ImageU8 RgbFromImageMsg(const sensor_msgs::Image& msg, const std::string& what) {
  return Copy<std::uint8_t>(Convert(msg, sensor_msgs::image_encodings::RGB8, what)->image);
}

ImageU8 MonoFromImageMsg(const sensor_msgs::Image& msg, const std::string& what) {
  return Copy<std::uint8_t>(Convert(msg, sensor_msgs::image_encodings::MONO8, what)->image);
}

ImageF DepthFromImageMsg(const sensor_msgs::Image& msg, const std::string& what) {
  namespace enc = sensor_msgs::image_encodings;
  if (msg.encoding == enc::TYPE_32FC1) return Copy<float>(Convert(msg, enc::TYPE_32FC1, what)->image);
  if (msg.encoding == enc::TYPE_16UC1 || msg.encoding == enc::MONO16) {
    const cv::Mat mm = Convert(msg, enc::TYPE_16UC1, what)->image;
    ImageF out(mm.cols, mm.rows, 1);
    for (int v = 0; v < mm.rows; ++v)
      for (int u = 0; u < mm.cols; ++u) {
        const std::uint16_t d = mm.at<std::uint16_t>(v, u);
        out.at(u, v) = d == 0 ? std::numeric_limits<float>::quiet_NaN() : float(d) * 1e-3f;
      }
    return out;
  }
  Throw("{}: depth encoding '{}' (32FC1 [m] or 16UC1 [mm] expected)", what, msg.encoding);
}

sensor_msgs::CameraInfo ToCameraInfo(const CameraIntrinsics& K, const std_msgs::Header& header) {
  sensor_msgs::CameraInfo msg;
  msg.header = header;
  msg.width = K.width;
  msg.height = K.height;
  msg.distortion_model = "plumb_bob";
  msg.D = {K.k1, K.k2, K.p1, K.p2, K.k3};
  msg.K = {K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1};
  msg.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  msg.P = {K.fx, 0, K.cx, 0, 0, K.fy, K.cy, 0, 0, 0, 1, 0};
  return msg;
}

CameraIntrinsics FromCameraInfo(const sensor_msgs::CameraInfo& msg, const std::string& what) {
  if (msg.width == 0 || msg.height == 0) Throw("{}: width x height = {} x {}", what, msg.width, msg.height);
  CameraIntrinsics K;
  K.width = int(msg.width);
  K.height = int(msg.height);
  K.fx = msg.K[0];
  K.fy = msg.K[4];
  K.cx = msg.K[2];
  K.cy = msg.K[5];
  if (!(K.fx > 0) || !(K.fy > 0) || !std::isfinite(K.fx) || !std::isfinite(K.fy))
    Throw("{}: K has focal lengths fx = {}, fy = {} (> 0 expected)", what, K.fx, K.fy);
  if (!msg.D.empty()) {
    if (msg.distortion_model != "plumb_bob" && msg.distortion_model != "rational_polynomial")
      Throw("{}: distortion_model '{}' (plumb_bob expected)", what, msg.distortion_model);
    double* d[] = {&K.k1, &K.k2, &K.p1, &K.p2, &K.k3};
    for (std::size_t i = 0; i < 5 && i < msg.D.size(); ++i) *d[i] = msg.D[i];
  }
  return K;
}

geometry_msgs::Pose ToPoseMsg(const Pose& X) {
  geometry_msgs::Pose msg;
  const Eigen::Quaterniond q(X.linear());
  msg.position.x = X.translation().x();
  msg.position.y = X.translation().y();
  msg.position.z = X.translation().z();
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  msg.orientation.w = q.w();
  return msg;
}

Pose FromPoseMsg(const geometry_msgs::Pose& msg, const std::string& what) {
  const auto& o = msg.orientation;
  CheckQuaternion(o.x, o.y, o.z, o.w, what);
  const Vector3 p(msg.position.x, msg.position.y, msg.position.z);
  if (!p.allFinite()) Throw("{}: the position ({}, {}, {}) is not finite", what, p.x(), p.y(), p.z());
  Pose X = Pose::Identity();
  X.linear() = Eigen::Quaterniond(o.w, o.x, o.y, o.z).normalized().toRotationMatrix();
  X.translation() = p;
  return X;
}

geometry_msgs::Transform ToTransformMsg(const Pose& X) {
  const geometry_msgs::Pose p = ToPoseMsg(X);
  geometry_msgs::Transform msg;
  msg.translation.x = p.position.x;
  msg.translation.y = p.position.y;
  msg.translation.z = p.position.z;
  msg.rotation = p.orientation;
  return msg;
}

Pose FromTransformMsg(const geometry_msgs::Transform& msg, const std::string& what) {
  geometry_msgs::Pose p;
  p.position.x = msg.translation.x;
  p.position.y = msg.translation.y;
  p.position.z = msg.translation.z;
  p.orientation = msg.rotation;
  return FromPoseMsg(p, what);
}

sensor_msgs::PointCloud2 ToPointCloud2(const PointCloud& cloud, const std_msgs::Header& header) {
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  // Packed, 16 (or 12) bytes a point: x y z [rgb].
  using sensor_msgs::PointField;
  if (cloud.has_rgb())
    modifier.setPointCloud2Fields(4, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                                  PointField::FLOAT32, "rgb", 1, PointField::FLOAT32);
  else
    modifier.setPointCloud2Fields(3, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                                  PointField::FLOAT32);
  const bool organized = cloud.organized();
  modifier.resize(cloud.size());
  msg.width = organized ? cloud.width : cloud.size();
  msg.height = organized ? cloud.height : 1;
  msg.row_step = msg.width * msg.point_step;
  msg.is_dense = false;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  for (std::size_t i = 0; i < cloud.size(); ++i, ++x) {
    x[0] = cloud.points[i].x();
    x[1] = cloud.points[i].y();
    x[2] = cloud.points[i].z();
  }
  if (cloud.has_rgb()) {
    sensor_msgs::PointCloud2Iterator<std::uint8_t> rgb(msg, "rgb");  // bytes b, g, r, (a) of 0x00RRGGBB
    for (std::size_t i = 0; i < cloud.size(); ++i, ++rgb) {
      rgb[0] = cloud.rgb[i][2];
      rgb[1] = cloud.rgb[i][1];
      rgb[2] = cloud.rgb[i][0];
    }
  }
  return msg;
}

PointCloud FromPointCloud2(const sensor_msgs::PointCloud2& msg, const std::string& what) {
  std::map<std::string, const sensor_msgs::PointField*> fields;
  for (const sensor_msgs::PointField& f : msg.fields) fields[f.name] = &f;
  for (const char* name : {"x", "y", "z"}) {
    const auto it = fields.find(name);
    if (it == fields.end()) Throw("{}: the cloud has no field '{}'", what, name);
    if (it->second->datatype != sensor_msgs::PointField::FLOAT32)
      Throw("{}: field '{}' has datatype {} (FLOAT32 = 7 expected)", what, name, int(it->second->datatype));
  }
  const std::size_t n = std::size_t(msg.width) * msg.height;
  if (msg.is_bigendian) Throw("{}: big-endian clouds are not supported", what);
  if (msg.point_step < 12 || msg.row_step < msg.width * msg.point_step || msg.data.size() < std::size_t(msg.row_step) * msg.height)
    Throw("{}: {} bytes hold fewer than {} x {} points of {} bytes (row_step {})", what, msg.data.size(), msg.width,
          msg.height, msg.point_step, msg.row_step);
  PointCloud cloud;
  cloud.width = int(msg.width);
  cloud.height = int(msg.height);
  cloud.points.resize(n);
  sensor_msgs::PointCloud2ConstIterator<float> x(msg, "x");
  for (std::size_t i = 0; i < n; ++i, ++x) cloud.points[i] = Eigen::Vector3f(x[0], x[1], x[2]);
  const char* colour = fields.count("rgb") ? "rgb" : fields.count("rgba") ? "rgba" : nullptr;
  if (colour) {
    cloud.rgb.resize(n);
    sensor_msgs::PointCloud2ConstIterator<std::uint8_t> rgb(msg, colour);
    for (std::size_t i = 0; i < n; ++i, ++rgb) cloud.rgb[i] = {rgb[2], rgb[1], rgb[0]};
  }
  return cloud;
}

PedestalFrame ToPedestalFrame(const sensor_msgs::PointCloud2& cloud, const CameraIntrinsics& intrinsics,
                              const Pose& X_WC, VectorX q, const std::string& what) {
  PedestalFrame f;
  f.cloud_C = FromPointCloud2(cloud, what);
  f.intrinsics = intrinsics;
  f.X_WC_reported = X_WC;
  f.q = std::move(q);
  if (f.cloud_C.has_rgb() && f.cloud_C.organized()) {
    f.rgb = ImageU8(f.cloud_C.width, f.cloud_C.height, 3);
    for (std::size_t i = 0; i < f.cloud_C.size(); ++i)
      for (int c = 0; c < 3; ++c) f.rgb.data[3 * i + c] = f.cloud_C.rgb[i][c];
  }
  return f;
}

namespace {

std::map<std::string, std::size_t> NameIndex(const sensor_msgs::JointState& msg, const std::string& what) {
  if (msg.position.size() != msg.name.size())
    Throw("{}: {} positions for {} joint names", what, msg.position.size(), msg.name.size());
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < msg.name.size(); ++i) index[msg.name[i]] = i;
  return index;
}

}  // namespace

VectorX JointPositionsFromState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                                const std::string& what) {
  const auto index = NameIndex(msg, what);
  VectorX q(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto it = index.find(names[j]);
    if (it == index.end()) Throw("{}: no joint '{}' among its {} joints", what, names[j], msg.name.size());
    q[j] = msg.position[it->second];
  }
  return q;
}

VectorX JointVelocitiesFromState(const sensor_msgs::JointState& msg, const std::vector<std::string>& names,
                                 const std::string& what) {
  const auto index = NameIndex(msg, what);
  VectorX v = VectorX::Zero(names.size());
  if (msg.velocity.size() != msg.name.size()) return v;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto it = index.find(names[j]);
    if (it == index.end()) Throw("{}: no joint '{}' among its {} joints", what, names[j], msg.name.size());
    v[j] = msg.velocity[it->second];
  }
  return v;
}

visualization_msgs::MarkerArray ObstacleMarkers(const std::vector<Obstacle>& obstacles, const std_msgs::Header& header) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.ns = "obstacles";
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = "obstacles";
    m.id = int(i);
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose = ToPoseMsg(o.X_FB);
    m.scale.x = o.size.x();
    m.scale.y = o.size.y();
    m.scale.z = o.size.z();
    m.color = o.kind == ObstacleKind::kTable ? Colour(0.6f, 0.6f, 0.6f, 0.5f) : Colour(1.0f, 0.5f, 0.0f, 0.6f);
    m.text = o.name;
    out.markers.push_back(m);
  }
  return out;
}

visualization_msgs::Marker PathMarker(const std::vector<Vector3>& points, const std_msgs::Header& header) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = "planned_path";
  m.id = 0;
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1;
  m.scale.x = 0.005;
  m.color = Colour(0.1f, 0.9f, 0.2f, 1.0f);
  for (const Vector3& p : points) {
    geometry_msgs::Point g;
    g.x = p.x();
    g.y = p.y();
    g.z = p.z();
    m.points.push_back(g);
  }
  return m;
}

visualization_msgs::MarkerArray TruthSceneMarkers(const SyntheticScene& scene, const std_msgs::Header& header) {
  visualization_msgs::MarkerArray out;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    const SyntheticShape& s = scene.shapes[i];
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = TruthNamespace(s.truth);
    m.id = int(i);
    m.action = visualization_msgs::Marker::ADD;
    m.pose = ToPoseMsg(s.X_WS);
    m.color = Colour(0.2f, 0.4f, 1.0f, 0.3f);
    switch (s.type) {
      case ShapeType::kBox:
        m.type = visualization_msgs::Marker::CUBE;
        m.scale.x = s.size.x();
        m.scale.y = s.size.y();
        m.scale.z = s.size.z();
        break;
      case ShapeType::kCylinder:
        m.type = visualization_msgs::Marker::CYLINDER;
        m.scale.x = m.scale.y = 2 * s.size.x();
        m.scale.z = s.size.y();
        break;
      case ShapeType::kSphere:
        m.type = visualization_msgs::Marker::SPHERE;
        m.scale.x = m.scale.y = m.scale.z = 2 * s.size.x();
        break;
      case ShapeType::kMesh: continue;
    }
    if (s.truth >= 0) m.text = fmt::format("{}:{}", s.truth, scene.objects.at(s.truth).name);
    out.markers.push_back(m);
  }
  if (scene.floor_z) {
    visualization_msgs::Marker m;
    m.header = header;
    m.ns = "floor";
    m.id = int(scene.shapes.size());
    m.type = visualization_msgs::Marker::CUBE;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.position.z = *scene.floor_z;
    m.pose.orientation.w = 1;
    m.scale.x = m.scale.y = 10;
    m.scale.z = 0.001;
    m.color = Colour(0.5f, 0.5f, 0.5f, 0.1f);
    out.markers.push_back(m);
  }
  return out;
}

SyntheticScene TruthSceneFromMarkers(const visualization_msgs::MarkerArray& msg) {
  SyntheticScene scene;
  bool table_seen = false;
  std::map<int, GroundTruthObject> objects;
  for (const visualization_msgs::Marker& m : msg.markers) {
    const std::string what = fmt::format("truth marker {} '{}'", m.id, m.ns);
    if (m.ns == "floor") {
      scene.floor_z = m.pose.position.z;
      continue;
    }
    SyntheticShape s;
    s.X_WS = FromPoseMsg(m.pose, what);
    switch (m.type) {
      case visualization_msgs::Marker::CUBE:
        s.type = ShapeType::kBox;
        s.size = Vector3(m.scale.x, m.scale.y, m.scale.z);
        break;
      case visualization_msgs::Marker::CYLINDER:
        s.type = ShapeType::kCylinder;
        s.size = Vector3(m.scale.x / 2, m.scale.z, 0);
        break;
      case visualization_msgs::Marker::SPHERE:
        s.type = ShapeType::kSphere;
        s.size = Vector3(m.scale.x / 2, 0, 0);
        break;
      default: Throw("{}: marker type {} (CUBE, CYLINDER or SPHERE expected)", what, m.type);
    }
    if (m.ns == "table") {
      s.truth = SegmentationGroundTruth::kTable;
      if (!table_seen && s.type == ShapeType::kBox) {
        table_seen = true;
        scene.table_normal = s.X_WS.linear().col(2);
        scene.table_top_point = s.X_WS * Vector3(0, 0, s.size.z() / 2);
      }
    } else if (m.ns == "robot") {
      s.truth = SegmentationGroundTruth::kRobot;
    } else if (m.ns == "other") {
      s.truth = SegmentationGroundTruth::kOther;
    } else if (m.ns == "object") {
      const std::size_t colon = m.text.find(':');
      if (colon == std::string::npos || colon == 0) Throw("{}: text '{}' is not '<index>:<name>'", what, m.text);
      try {
        s.truth = std::stoi(m.text.substr(0, colon));
      } catch (const std::exception&) {
        Throw("{}: text '{}' is not '<index>:<name>'", what, m.text);
      }
      if (s.truth < 0) Throw("{}: object index {} < 0", what, s.truth);
      if (!objects.count(s.truth)) {
        const bool cylinder = s.type == ShapeType::kCylinder;
        const Vector3 box_size = cylinder ? Vector3(2 * s.size.x(), 2 * s.size.x(), s.size.y()) : s.size;
        objects[s.truth] = GroundTruthObject{m.text.substr(colon + 1), OrientedBox{s.X_WS, box_size}, cylinder};
      }
    } else {
      Throw("{}: unknown namespace (table, robot, other, object or floor expected)", what);
    }
    scene.shapes.push_back(s);
  }
  for (const auto& [index, object] : objects) {
    if (index != int(scene.objects.size())) Throw("truth markers: object {} is missing", scene.objects.size());
    scene.objects.push_back(object);
  }
  return scene;
}

vsrrt_msgs::RobotContacts ToContactsMsg(const CollisionMonitor& monitor, const std_msgs::Header& header) {
  vsrrt_msgs::RobotContacts msg;
  msg.header = header;
  msg.records = monitor.num_contacts();
  msg.steps_in_contact = monitor.num_steps_in_contact();
  for (const ContactPairSummary& p : monitor.pairs()) {
    msg.robot_links.push_back(p.robot_link);
    msg.others.push_back(p.other);
    msg.pair_records.push_back(p.count);
    msg.max_penetration.push_back(p.max_penetration);
  }
  return msg;
}

ContactTally ContactsBetween(const vsrrt_msgs::RobotContacts& before, const vsrrt_msgs::RobotContacts& after) {
  ContactTally tally;
  tally.records = int(after.records) - int(before.records);
  if (tally.records <= 0) {
    tally.records = std::max(tally.records, 0);
    tally.summary = "no contact";
    return tally;
  }
  std::map<std::pair<std::string, std::string>, unsigned> earlier;
  for (std::size_t i = 0; i < before.robot_links.size() && i < before.pair_records.size() && i < before.others.size(); ++i)
    earlier[{before.robot_links[i], before.others[i]}] = before.pair_records[i];
  std::string pairs;
  for (std::size_t i = 0; i < after.robot_links.size() && i < after.pair_records.size() && i < after.others.size(); ++i) {
    const unsigned was = earlier.count({after.robot_links[i], after.others[i]}) ? earlier[{after.robot_links[i], after.others[i]}] : 0;
    if (after.pair_records[i] <= was) continue;
    const double depth_mm = i < after.max_penetration.size() ? 1e3 * after.max_penetration[i] : 0;
    pairs += fmt::format("{}{} - {} ({}, {:.1f} mm)", pairs.empty() ? "" : ", ", after.robot_links[i], after.others[i],
                         after.pair_records[i] - was, depth_mm);
  }
  tally.summary = fmt::format("{} contacts: {}", tally.records, pairs);
  return tally;
}

}  // namespace vsrrt::ros1
