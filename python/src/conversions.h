#pragma once
// Conversions between numpy / Python values and the stages' plain types, shared by the binding files.
// Every check of Python input throws vsrrt::Error (vsrrt.Error in Python) naming the argument.

#include <cctype>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/pipeline/robot_config.h"
#include "vsrrt/robot/robot_description.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt::python {

namespace py = pybind11;

/// vsrrt.Robot: a description (URDF + SRDF) and, when it came from one, its robot config.
struct RobotHandle {
  RobotDescription description;
  std::optional<RobotConfig> config;
  const RobotModel& model() const { return *description.model; }
};

/// vsrrt.Scene: a scene (as `--scene` / `--seed` resolve it) and the robot config it was made for.
struct SceneHandle {
  Scene scene;
  RobotConfig robot;
  std::optional<std::uint64_t> seed;
  std::string file;  ///< The scene file given, or empty (the robot's default scene).
};

/// A numpy array viewing `data` of an object that `owner` keeps alive (no copy).
template <typename T>
py::array_t<T> ViewArray(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(std::move(shape), data, owner);
}

/// A numpy array over the data of `value`, which is moved into a capsule the array owns (no copy).
/// `data` gives the first element of the moved value.
template <typename T, typename Value, typename Data>
py::array_t<T> OwnedArray(Value&& value, std::vector<py::ssize_t> shape, Data data) {
  auto* owned = new std::decay_t<Value>(std::forward<Value>(value));
  py::capsule capsule(owned, [](void* p) { delete static_cast<std::decay_t<Value>*>(p); });
  return py::array_t<T>(std::move(shape), data(*owned), capsule);
}

/// An image moved into a numpy array (H, W) or (H, W, C) without a copy.
template <typename T>
py::array_t<T> ImageArray(Image<T>&& image) {
  std::vector<py::ssize_t> shape{image.height, image.width};
  if (image.channels != 1) shape.push_back(image.channels);
  return OwnedArray<T>(std::move(image), std::move(shape), [](Image<T>& i) { return i.data.data(); });
}

/// "480, 640, 3": the shape of an array, for messages.
std::string ShapeString(const py::array& array);

/// A real-valued (float or integer) numpy array of `ndim` dimensions from any array-like, as float64.
/// @throws vsrrt::Error naming `what` on another dtype or number of dimensions.
py::array_t<double, py::array::c_style> RealArray(py::handle value, const std::string& what, int ndim);

/// A joint vector [rad] (1-D, finite); `size` >= 0 also checks its length.
/// @throws vsrrt::Error naming `what`, the index or the sizes.
VectorX ToVector(py::handle value, const std::string& what, int size = -1);

/// Joint values by name from a dict {name: value}. @throws vsrrt::Error on a non-finite value.
std::map<std::string, double> ToJointMap(py::handle value, const std::string& what);

/// A 3-vector (finite). @throws vsrrt::Error naming `what`.
Vector3 ToVector3(py::handle value, const std::string& what);

/// A rigid pose from a 4x4 homogeneous matrix (finite, rotation orthonormal, last row 0 0 0 1).
/// @throws vsrrt::Error naming `what` and what is wrong.
Pose ToPose(py::handle value, const std::string& what);

/// The 4x4 homogeneous matrix of a pose.
py::array_t<double> PoseArray(const Pose& X);

/// numpy copies of Eigen values (small: poses, vectors, Jacobians).
py::array_t<double> VectorArray(const VectorX& v);
py::array_t<double> MatrixArray(const Eigen::MatrixXd& M);

/// (K, n) array of configurations of equal size n (n = `columns` when the list is empty).
py::array_t<double> PathArray(const std::vector<VectorX>& path, int columns);

/// Python value (dict, list, numbers, strings, None) of a JSON value, and back.
py::object ToPython(const nlohmann::json& json);
nlohmann::json ToJson(py::handle value, const std::string& what);

/// Camera intrinsics as a dict {width, height, fx, fy, cx, cy, distortion: [k1, k2, p1, p2, k3]} [px], and back
/// (distortion optional). @throws vsrrt::Error naming a missing field.
py::dict IntrinsicsDict(const CameraIntrinsics& intrinsics);
CameraIntrinsics ToIntrinsics(py::handle value);

/// A read-only view of a uint8 image (H, W) or (H, W, 3), C-contiguous (a copy only when it is not).
/// @throws vsrrt::Error naming `what` on another dtype or shape.
struct ImageView {
  py::array_t<std::uint8_t, py::array::c_style> array;  ///< Keeps the data alive.
  int width = 0, height = 0, channels = 1;
  const std::uint8_t* data() const { return array.data(); }
};
ImageView ToImageView(py::handle value, const std::string& what);

/// A Python enum over an `enum class` whose to_string names each value: the members are those names
/// in upper case ("goal_in_collision" -> GOAL_IN_COLLISION); str() gives the C++ name.
template <typename E>
py::enum_<E> BindEnum(py::module_& m, const char* name, const std::vector<E>& values, const char* doc) {
  py::enum_<E> e(m, name, doc);
  for (E v : values) {
    std::string member = to_string(v);
    for (char& c : member) c = std::isalnum(static_cast<unsigned char>(c)) ? std::toupper(c) : '_';
    e.value(member.c_str(), v);
  }
  // Replaces pybind11's __str__ (not an overload of it: def() would chain onto the existing function).
  e.attr("__str__") = py::cpp_function([](E v) { return to_string(v); }, py::is_method(e));
  return e;
}

// The binding files (one per stage), called by the module in this order.
void BindPerception(py::module_& m);
void BindRobot(py::module_& m);
void BindPlanning(py::module_& m);
void BindServo(py::module_& m);
void BindSimulation(py::module_& m);

}  // namespace vsrrt::python
