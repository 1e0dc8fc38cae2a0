// vsrrt.read_pcd, vsrrt.segment and what they return (vsrrt/perception).
#include <chrono>
#include <cmath>
#include <cstdint>

#include <yaml-cpp/yaml.h>

#include "python/src/conversions.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/pcd_io.h"
#include "vsrrt/perception/segmentation_drawing.h"
#include "vsrrt/perception/segmenter.h"

namespace vsrrt::python {
namespace {

using CloudPtr = std::shared_ptr<PointCloud>;

// Points (H, W, 3) for an organized cloud, else (N, 3); `per_point` values each.
std::vector<py::ssize_t> CloudShape(const PointCloud& cloud, py::ssize_t per_point) {
  std::vector<py::ssize_t> shape;
  if (cloud.organized()) shape = {cloud.height, cloud.width};
  else shape = {static_cast<py::ssize_t>(cloud.size())};
  if (per_point > 1) shape.push_back(per_point);
  return shape;
}

bool IsInfinitePoint(const Eigen::Vector3f& p) { return std::isinf(p.x()) || std::isinf(p.y()) || std::isinf(p.z()); }

// Index of the first point with an infinite coordinate, or points.size() when none.
std::size_t FirstInfinitePoint(PointSpan points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (IsInfinitePoint(points[i])) return i;
  return points.size();
}

void ThrowInfinitePoint(std::size_t i) { Throw("points: point {} has an infinite coordinate (NaN marks no point)", i); }

// The points of `value` read in place: a PointCloud's, or an (H, W, 3) / (N, 3) float array's. A float32
// C-contiguous array is not copied; any other float array is converted once by numpy. `keep` holds what the
// view reads (the cloud or the array) for as long as the view is used. `check_infinite` false: the caller
// checks for infinite coordinates itself (segment() does so after segmenting, see there).
PointCloudView ViewOfPoints(py::handle value, py::object* keep, bool check_infinite = true) {
  if (py::isinstance<PointCloud>(value)) {
    *keep = py::reinterpret_borrow<py::object>(value);
    return PointCloudView(value.cast<const PointCloud&>());
  }
  py::array array = py::array::ensure(value);
  if (!array) Throw("points: expected a numpy array (H, W, 3) or (N, 3), got {}", std::string(py::str(py::type::of(value))));
  if (array.dtype().kind() != 'f')
    Throw("points: expected dtype float32 or float64, got {}", std::string(py::str(array.dtype())));
  if (!((array.ndim() == 2 || array.ndim() == 3) && array.shape(array.ndim() - 1) == 3))
    Throw("points: expected shape (H, W, 3) or (N, 3), got ({})", ShapeString(array));
  // ensure() returns the array itself when it is already float32 and C-contiguous; a misaligned buffer (e.g.
  // np.frombuffer at an odd offset) is copied once more, since the points are read as floats in place.
  using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;
  Floats points = Floats::ensure(array);
  if (!points) Throw("points: could not read the array as float32");
  if (reinterpret_cast<std::uintptr_t>(points.data()) % alignof(float) != 0) points = Floats::ensure(points.attr("copy")());
  const std::size_t n = static_cast<std::size_t>(points.size() / 3);
  const PointSpan span = PointsOfFloats(points.data(), n);
  if (check_infinite)
    if (const std::size_t bad = FirstInfinitePoint(span); bad < n) ThrowInfinitePoint(bad);
  *keep = points;
  const bool organized = array.ndim() == 3;
  return PointCloudView(span, organized ? int(array.shape(1)) : int(n), organized ? int(array.shape(0)) : 1);
}

// A PointCloud owning a copy of the points (PointCloud(points), draw_segmentation).
PointCloud CloudFromArray(py::handle value) {
  py::object keep;
  const PointCloudView view = ViewOfPoints(value, &keep);
  PointCloud cloud;
  cloud.points.assign(view.points.begin(), view.points.end());
  cloud.width = view.width;
  cloud.height = view.height;
  return cloud;
}

CloudPtr ToCloud(py::handle value) {
  if (py::isinstance<PointCloud>(value)) return value.cast<CloudPtr>();
  return std::make_shared<PointCloud>(CloudFromArray(value));
}

}  // namespace

/// Segmentation parameters from None (`preset`), a dict (fields as the YAML files, over `preset`
/// unless it names its own) or a YAML file's path.
SegmentationParams ToSegmentationParams(py::handle params, const SegmentationParams& preset) {
  if (params.is_none()) return preset;
  if (py::isinstance<py::str>(params)) return LoadSegmentationParams(params.cast<std::string>());
  if (!py::isinstance<py::dict>(params)) Throw("params: expected None, a dict or a YAML file's path");
  nlohmann::json json = ToJson(params, "params");
  if (!json.contains("preset")) json["preset"] = preset.preset;
  return SegmentationParams::FromYaml(YAML::Load(json.dump()), "params");
}

namespace {

// The point cloud type, its labels and the PCD reader.
void BindPointClouds(py::module_& m) {
  BindEnum<SegmentationStatus>(m, "SegmentationStatus",
                               {SegmentationStatus::kOk, SegmentationStatus::kEmptyCloud, SegmentationStatus::kAllCropped,
                                SegmentationStatus::kNoPlane, SegmentationStatus::kInvalidPose,
                                SegmentationStatus::kInvalidJointPositions},
                               "How a segmentation ended (OK also with zero objects).");
  BindEnum<ObstacleKind>(m, "ObstacleKind", {ObstacleKind::kTable, ObstacleKind::kObject}, "TABLE or OBJECT.");
  py::enum_<PointLabel>(m, "PointLabel", "What each point became (the values of Segmentation.labels).")
      .value("INVALID", PointLabel::kInvalid)
      .value("CROPPED", PointLabel::kCropped)
      .value("TABLE", PointLabel::kTable)
      .value("BELOW_TABLE", PointLabel::kBelowTable)
      .value("ROBOT", PointLabel::kRobot)
      .value("OBJECT", PointLabel::kObject)
      .value("NOISE", PointLabel::kNoise);

  py::class_<PointCloud, CloudPtr>(m, "PointCloud",
                                   "A point cloud: organized (H, W) or not (N), NaN where nothing was seen, with "
                                   "optional colour and labels. np.asarray(cloud) is its points (no copy).")
      .def(py::init([](py::handle points) { return std::make_shared<PointCloud>(CloudFromArray(points)); }),
           py::arg("points"), "From (H, W, 3) or (N, 3) float32/float64 points [m] (copied once; segment() reads an array in place too).")
      .def_property_readonly(
          "points", [](py::object self) {
            const PointCloud& c = self.cast<const PointCloud&>();
            return ViewArray<float>(c.points.empty() ? nullptr : c.points.front().data(), CloudShape(c, 3), self);
          },
          "float32 (H, W, 3) or (N, 3) [m], a view (no copy).")
      .def_property_readonly(
          "rgb", [](py::object self) -> py::object {
            const PointCloud& c = self.cast<const PointCloud&>();
            if (!c.has_rgb()) return py::none();
            return ViewArray<std::uint8_t>(c.rgb.front().data(), CloudShape(c, 3), self);
          },
          "uint8 (H, W, 3) or (N, 3) colours (R, G, B), or None.")
      .def_property_readonly(
          "labels", [](py::object self) -> py::object {
            const PointCloud& c = self.cast<const PointCloud&>();
            if (!c.has_labels()) return py::none();
            return ViewArray<std::uint32_t>(c.labels.data(), CloudShape(c, 1), self);
          },
          "uint32 (H, W) or (N,) per-point 'label' field, or None.")
      .def_readonly("width", &PointCloud::width, "Points per row.")
      .def_readonly("height", &PointCloud::height, "Rows (1 when unorganized).")
      .def_property_readonly("organized", &PointCloud::organized, "True when the image structure is kept.")
      .def_property_readonly("sensor_origin", [](const PointCloud& c) { return VectorArray(c.sensor_origin); },
                             "The viewpoint [m] (PCD VIEWPOINT).")
      .def_property_readonly("num_finite", [](const PointCloud& c) { return CountFinite(c); }, "Points with finite coordinates.")
      .def("__len__", &PointCloud::size)
      .def("__array__", [](py::object self, py::object) { return self.attr("points"); }, py::arg("dtype") = py::none());

  m.def(
      "read_pcd",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return std::make_shared<PointCloud>(LoadPcd(path));
      },
      py::arg("path"),
      "Reads a PCD file (ascii, binary or binary_compressed). Returns a PointCloud: .points float32 (H, W, 3) "
      "when organized, else (N, 3); .rgb and .labels when the file has them.\n"
      "Raises vsrrt.Error naming the file and what is wrong.");
}

// Planes, obstacles and what segment() returns.
void BindSegmentationTypes(py::module_& m) {
  py::class_<Plane>(m, "Plane", "A plane n . p + offset = 0, n a unit vector pointing up.")
      .def_property_readonly("normal", [](const Plane& p) { return VectorArray(p.normal); }, "Unit normal.")
      .def_readonly("offset", &Plane::offset, "[m]")
      .def("signed_distance", [](const Plane& p, py::handle q) { return p.SignedDistance(ToVector3(q, "p")); },
           py::arg("p"), "Signed distance [m] of a point above the plane.");

  py::class_<Obstacle>(m, "Obstacle", "A box obstacle found by segment(), in the cloud's frame.")
      .def_readonly("id", &Obstacle::id, "0 = the table, 1.. = objects by decreasing size.")
      .def_readonly("kind", &Obstacle::kind, "ObstacleKind.TABLE or OBJECT.")
      .def_readonly("name", &Obstacle::name, "'table', 'object_1', ...")
      .def_property_readonly("center", [](const Obstacle& o) { return VectorArray(o.X_FB.translation()); }, "Box centre [m].")
      .def_property_readonly("rotation", [](const Obstacle& o) { return MatrixArray(o.X_FB.rotation()); },
                             "3x3 rotation of the box axes.")
      .def_property_readonly("size", [](const Obstacle& o) { return VectorArray(o.size); }, "Full extents [m].")
      .def_property_readonly("pose", [](const Obstacle& o) { return PoseArray(o.X_FB); }, "4x4 pose of the centre.")
      .def("__repr__", [](const Obstacle& o) {
        return fmt::format("<vsrrt.Obstacle {} at {} size {}>", o.name, ToString(Vector3(o.X_FB.translation())), ToString(o.size));
      });

  py::class_<SegmentationResult, std::shared_ptr<SegmentationResult>>(m, "Segmentation", "What segment() found.")
      .def_readonly("status", &SegmentationResult::status, "SegmentationStatus.")
      .def_readonly("message", &SegmentationResult::message, "Why, when status is not OK.")
      .def_property_readonly("ok", &SegmentationResult::ok, "True when status is OK.")
      .def_readonly("table_plane", &SegmentationResult::table_plane, "The table's plane, oriented up.")
      .def_readonly("table_inliers", &SegmentationResult::table_inliers, "Points labelled TABLE.")
      .def_readonly("obstacles", &SegmentationResult::obstacles, "The table (id 0), then one box per object.")
      .def_property_readonly("timings", [](const SegmentationResult& r) { return ToPython(r.times.ToJson()); },
                             "Wall time of each step [ms] (dict).")
      .def_property_readonly(
          "labels", [](py::object self) {
            const auto& r = self.cast<const SegmentationResult&>();
            return ViewArray<std::uint8_t>(reinterpret_cast<const std::uint8_t*>(r.labels.data()),
                                           {static_cast<py::ssize_t>(r.labels.size())}, self);
          },
          "uint8 per input point: a PointLabel value.")
      .def_property_readonly(
          "cluster", [](py::object self) {
            const auto& r = self.cast<const SegmentationResult&>();
            return ViewArray<int>(r.cluster.data(), {static_cast<py::ssize_t>(r.cluster.size())}, self);
          },
          "int32 per input point: index into the objects, or -1.")
      .def_readonly("num_points", &SegmentationResult::num_points, "Points in the input cloud, NaN ones included.")
      .def_readonly("num_finite", &SegmentationResult::num_finite, "Input points with finite coordinates.")
      .def("to_dict", [](const SegmentationResult& r) { return ToPython(r.ToJson()); },
           "The summary as `vsrrt segment` writes it into segmentation.json (without the parameters).")
      .def(
          "obstacles_dict",
          [](const SegmentationResult& r, const std::string& frame) {
            nlohmann::json j = ObstaclesToJson(r.obstacles, frame);
            j["status"] = to_string(r.status);
            return ToPython(j);
          },
          py::arg("frame") = "camera", "The obstacles as `vsrrt segment` writes obstacles.json (without 'source').");
}

// segment() and its drawing, parameters and C++ timing.
void BindSegmentFunctions(py::module_& m) {
  // For bench/python_overhead.py: the C++ cost of segment() on the same points (a PointCloud, or an array's
  // buffer read in place, so both calls read the same memory), timed in C++ (no Python in the loop): seconds
  // per call, the mean of `repeats` calls.
  m.def(
      "_cpp_segment_seconds",
      [](py::handle points, py::handle params, int repeats) {
        const SegmentationParams p = ToSegmentationParams(params, SegmentationParams::CameraFramePreset());
        py::object keep;
        const PointCloudView cloud = ViewOfPoints(points, &keep);
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < repeats; ++k) {
          Segmenter segmenter(p);
          const SegmentationResult r = segmenter.Segment(cloud);
          if (r.num_points != int(cloud.size())) Throw("segment: {} points of {}", r.num_points, cloud.size());
        }
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / repeats;
      },
      py::arg("points"), py::arg("params") = py::none(), py::arg("repeats") = 10);

  m.def(
      "draw_segmentation",
      [](py::handle points, const SegmentationResult& result) {
        const CloudPtr cloud = ToCloud(points);
        if (result.labels.size() != cloud->size())
          Throw("draw_segmentation: the segmentation has {} points, the cloud {}", result.labels.size(), cloud->size());
        ImageU8 image;
        {
          py::gil_scoped_release release;
          image = DrawSegmentation(*cloud, result);
        }
        return ImageArray(std::move(image));
      },
      py::arg("points"), py::arg("segmentation"),
      "The picture `vsrrt segment` writes as segmentation.png: points coloured by what they became, boxes drawn "
      "(uint8 (H, W, 3)); `points` as given to segment().");

  m.def(
      "segmentation_params",
      [](const std::string& preset) {
        if (preset == "world") return ToPython(SegmentationParams().ToJson());
        if (preset == "camera") return ToPython(SegmentationParams::CameraFramePreset().ToJson());
        Throw("preset: '{}' is not 'world' or 'camera'", preset);
      },
      py::arg("preset") = "world", "Every segmentation parameter of a preset as a dict (edit it, pass it to segment).");

  m.def(
      "segment",
      [](py::handle points, py::handle params, py::handle camera_pose, py::handle robot, py::handle q) {
        // In the cloud's own frame (a camera's) as `vsrrt segment --cloud`; in the world with camera_pose.
        const bool world = !camera_pose.is_none();
        const SegmentationParams p =
            ToSegmentationParams(params, world ? SegmentationParams() : SegmentationParams::CameraFramePreset());
        // The points are read in place (a PointCloud's, or a float32 C-contiguous array's: no copy). Infinite
        // coordinates are an error: the segmenter notes the first one in the pass it makes anyway
        // (first_infinite_point), so there is no pass of our own. With camera_pose it sees the moved copy,
        // where an infinite point may have become NaN: then an infinite point can only be among those
        // labelled INVALID (inside a finite crop box is finite, CROPPED too), and only those are looked at
        // afterwards. A crop box with an infinite bound can hold an infinite point: every point is checked
        // before.
        const bool check_after = !p.crop.enabled || (p.crop.min.allFinite() && p.crop.max.allFinite());
        py::object keep;
        const PointCloudView cloud = ViewOfPoints(points, &keep, !check_after && !py::isinstance<PointCloud>(points));
        std::optional<Pose> X_WC;
        if (world) X_WC = ToPose(camera_pose, "camera_pose");
        if (robot.is_none() != q.is_none()) Throw("give both robot and q (the self-filter), or neither");
        std::shared_ptr<const RobotModel> model;
        VectorX q_full;
        if (!robot.is_none()) {
          model = robot.cast<const RobotHandle&>().description.model;
          q_full = ToVector(q, "q", model->num_movable());
        }
        auto result = std::make_shared<SegmentationResult>();
        std::ptrdiff_t infinite = -1;
        {
          py::gil_scoped_release release;
          Segmenter segmenter(p);
          PointCloud moved;  // only with camera_pose; the caller's points are read in place otherwise
          if (X_WC) moved = TransformCloud(cloud, *X_WC);
          const PointCloudView input = X_WC ? PointCloudView(moved) : cloud;
          *result = model ? segmenter.Segment(input, *model, q_full) : segmenter.Segment(input);
          infinite = segmenter.first_infinite_point();
        }
        if (check_after && !py::isinstance<PointCloud>(points)) {
          // The segmenter looks at no point when it refuses q first: then check here.
          if (X_WC) {
            infinite = -1;
            for (std::size_t i = 0; i < result->labels.size() && infinite < 0; ++i)
              if (result->labels[i] == PointLabel::kInvalid && IsInfinitePoint(cloud.points[i])) infinite = std::ptrdiff_t(i);
          } else if (infinite < 0 && result->status == SegmentationStatus::kInvalidJointPositions) {
            infinite = std::ptrdiff_t(FirstInfinitePoint(cloud.points));
          }
          if (infinite >= 0 && std::size_t(infinite) < cloud.size()) ThrowInfinitePoint(std::size_t(infinite));
        }
        return result;
      },
      py::arg("points"), py::arg("params") = py::none(), py::arg("camera_pose") = py::none(),
      py::arg("robot") = py::none(), py::arg("q") = py::none(),
      "Turns a cloud into box obstacles: crop, RANSAC table plane, self-filter, clusters, boxes.\n"
      "points: a PointCloud or float (H, W, 3) / (N, 3) [m], NaN where nothing was seen.\n"
      "params: None, a dict (see segmentation_params()) or a YAML file. Without camera_pose the points are in "
      "their own (a camera's) frame and the defaults are the camera preset, as `vsrrt segment --cloud`; with "
      "camera_pose (4x4 X_WC) they are moved into the world first and the world defaults apply.\n"
      "robot, q: the self-filter removes the robot's arms at q (full q, world frame).\n"
      "Raises vsrrt.Error on a bad dtype or shape, an infinite coordinate, bad parameters.");
}

}  // namespace

void BindPerception(py::module_& m) {
  BindPointClouds(m);
  BindSegmentationTypes(m);
  BindSegmentFunctions(m);
}

}  // namespace vsrrt::python
