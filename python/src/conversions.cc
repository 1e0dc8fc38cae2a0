#include "python/src/conversions.h"

#include <cmath>

#include <fmt/ranges.h>

namespace vsrrt::python {

std::string ShapeString(const py::array& array) {
  return fmt::format("{}", fmt::join(array.shape(), array.shape() + array.ndim(), ", "));
}

py::array_t<double, py::array::c_style> RealArray(py::handle value, const std::string& what, int ndim) {
  if (value.is_none()) Throw("{}: expected an array of numbers, got None", what);
  py::array array = py::array::ensure(value);
  if (!array) Throw("{}: expected an array of numbers, got {}", what, std::string(py::str(py::type::of(value))));
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    Throw("{}: expected real numbers, got dtype {}", what, std::string(py::str(array.dtype())));
  if (array.ndim() != ndim)
    Throw("{}: expected {} dimension{}, got shape ({})", what, ndim, ndim == 1 ? "" : "s", ShapeString(array));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
}

VectorX ToVector(py::handle value, const std::string& what, int size) {
  const auto a = RealArray(value, what, 1);
  if (size >= 0 && a.shape(0) != size) Throw("{}: expected {} values, got {}", what, size, a.shape(0));
  VectorX v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    v[i] = a.at(i);
    if (!std::isfinite(v[i])) Throw("{}: value {} is {}", what, i, v[i]);
  }
  return v;
}

std::map<std::string, double> ToJointMap(py::handle value, const std::string& what) {
  if (!py::isinstance<py::dict>(value)) Throw("{}: expected a dict {{joint name: value}}", what);
  std::map<std::string, double> out;
  for (const auto& [key, v] : py::reinterpret_borrow<py::dict>(value)) {
    const std::string name = py::str(key);
    double x = 0;
    try {
      x = v.cast<double>();
    } catch (const py::cast_error&) {
      Throw("{}: joint '{}': expected a number, got {}", what, name, std::string(py::repr(v)));
    }
    if (!std::isfinite(x)) Throw("{}: joint '{}' = {} is not finite", what, name, x);
    out[name] = x;
  }
  return out;
}

Vector3 ToVector3(py::handle value, const std::string& what) { return ToVector(value, what, 3); }

Pose ToPose(py::handle value, const std::string& what) {
  const auto a = RealArray(value, what, 2);
  if (a.shape(0) != 4 || a.shape(1) != 4)
    Throw("{}: expected a 4x4 homogeneous matrix, got shape ({}, {})", what, a.shape(0), a.shape(1));
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      M(r, c) = a.at(r, c);
      if (!std::isfinite(M(r, c))) Throw("{}: element ({}, {}) is {}", what, r, c, M(r, c));
    }
  if (M.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) Throw("{}: the last row must be 0 0 0 1", what);
  Pose X;
  X.matrix() = M;
  if (!IsValidPose(X)) Throw("{}: the rotation block is not orthonormal with determinant 1", what);
  return X;
}

py::array_t<double> PoseArray(const Pose& X) { return MatrixArray(X.matrix()); }

py::array_t<double> VectorArray(const VectorX& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> MatrixArray(const Eigen::MatrixXd& M) {
  py::array_t<double> a({M.rows(), M.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) w(r, c) = M(r, c);
  return a;
}

py::array_t<double> PathArray(const std::vector<VectorX>& path, int columns) {
  const py::ssize_t n = path.empty() ? columns : path.front().size();
  py::array_t<double> a({static_cast<py::ssize_t>(path.size()), n});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < path.size(); ++k)
    for (py::ssize_t j = 0; j < n; ++j) w(k, j) = path[k][j];
  return a;
}

py::object ToPython(const nlohmann::json& json) {
  return py::module_::import("json").attr("loads")(json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

nlohmann::json ToJson(py::handle value, const std::string& what) {
  std::string text;
  try {
    text = py::str(py::module_::import("json").attr("dumps")(value));
  } catch (const py::error_already_set& e) {
    Throw("{}: not representable as JSON: {}", what, e.what());
  }
  return nlohmann::json::parse(text);
}

ImageView ToImageView(py::handle value, const std::string& what) {
  py::array array = py::array::ensure(value);
  if (!array) Throw("{}: expected a numpy uint8 image, got {}", what, std::string(py::str(py::type::of(value))));
  if (!array.dtype().is(py::dtype::of<std::uint8_t>()))
    Throw("{}: expected dtype uint8, got {}", what, std::string(py::str(array.dtype())));
  if (!(array.ndim() == 2 || (array.ndim() == 3 && array.shape(2) == 3)))
    Throw("{}: expected shape (H, W) or (H, W, 3), got {} dimensions{}", what, array.ndim(),
          array.ndim() == 3 ? fmt::format(" with {} channels", array.shape(2)) : "");
  if (array.shape(0) == 0 || array.shape(1) == 0) Throw("{}: the image is empty", what);
  ImageView view;
  view.array = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
  view.height = static_cast<int>(array.shape(0));
  view.width = static_cast<int>(array.shape(1));
  view.channels = array.ndim() == 3 ? 3 : 1;
  return view;
}

py::dict IntrinsicsDict(const CameraIntrinsics& k) {
  py::dict d;
  d["width"] = k.width;
  d["height"] = k.height;
  d["fx"] = k.fx;
  d["fy"] = k.fy;
  d["cx"] = k.cx;
  d["cy"] = k.cy;
  d["distortion"] = std::vector<double>{k.k1, k.k2, k.p1, k.p2, k.k3};
  return d;
}

CameraIntrinsics ToIntrinsics(py::handle value) {
  if (!py::isinstance<py::dict>(value)) Throw("intrinsics: expected a dict {{width, height, fx, fy, cx, cy}}");
  const py::dict d = py::reinterpret_borrow<py::dict>(value);
  CameraIntrinsics k;
  for (const char* key : {"width", "height", "fx", "fy", "cx", "cy"})
    if (!d.contains(key)) Throw("intrinsics: missing '{}'", key);
  k.width = d["width"].cast<int>();
  k.height = d["height"].cast<int>();
  k.fx = d["fx"].cast<double>();
  k.fy = d["fy"].cast<double>();
  k.cx = d["cx"].cast<double>();
  k.cy = d["cy"].cast<double>();
  if (d.contains("distortion")) {
    const VectorX dist = ToVector(d["distortion"], "intrinsics: distortion", 5);
    k.k1 = dist[0], k.k2 = dist[1], k.p1 = dist[2], k.p2 = dist[3], k.k3 = dist[4];
  }
  return k;
}

}  // namespace vsrrt::python
