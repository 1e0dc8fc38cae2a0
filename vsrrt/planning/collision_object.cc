#include "vsrrt/planning/collision_object.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt {

std::string ShapeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox: return "box";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kMesh: return "mesh";
  }
  return "unknown";
}

CollisionObject MakeBox(const std::string& name, const Vector3& size, const Pose& X_WO, double padding) {
  return CollisionObject{name, ShapeType::kBox, size, X_WO, padding};
}

CollisionObject MakeCylinder(const std::string& name, double radius, double length, const Pose& X_WO, double padding) {
  return CollisionObject{name, ShapeType::kCylinder, Vector3(radius, length, 0), X_WO, padding};
}

CollisionObject MakeSphere(const std::string& name, double radius, const Vector3& p_WO, double padding) {
  Pose X_WO = Pose::Identity();
  X_WO.translation() = p_WO;
  return CollisionObject{name, ShapeType::kSphere, Vector3(radius, 0, 0), X_WO, padding};
}

CollisionObject MakeMesh(const std::string& name, std::shared_ptr<const TriangleMesh> mesh, const Pose& X_WO,
                         double padding) {
  if (!mesh || mesh->triangles.empty()) Throw("mesh obstacle '{}' has no triangles", name);
  CollisionObject o{name, ShapeType::kMesh, mesh->max() - mesh->min(), X_WO, padding};
  o.bvh = std::make_shared<const TriangleBvh>(*mesh);
  o.mesh = std::move(mesh);
  return o;
}

CollisionObject MakeConvexMesh(const std::string& name, const TriangleMesh& mesh, const Pose& X_WO, double padding) {
  const std::string what = fmt::format("convex obstacle '{}'", name);
  auto hull = std::make_shared<const TriangleMesh>(ConvexHullMesh(mesh.vertices, what));
  auto planes = std::make_shared<const std::vector<HalfSpace>>(ConvexHullHalfSpaces(hull->vertices, what));
  CollisionObject o = MakeMesh(name, std::move(hull), X_WO, padding);
  o.convex = std::move(planes);
  return o;
}

bool InsideHalfSpaces(const std::vector<HalfSpace>& planes, const Vector3& p) {
  for (const HalfSpace& h : planes)
    if (h.normal.dot(p) > h.offset) return false;
  return true;
}

bool CollisionObject::ConvexContains(const Vector3& p_O) const { return convex && InsideHalfSpaces(*convex, p_O); }

void ValidateCollisionObject(const CollisionObject& o, const std::string& context) {
  if (o.type == ShapeType::kMesh) {
    if (!o.mesh || o.mesh->triangles.empty() || !o.bvh)
      Throw("{}: obstacle '{}' (mesh) has no triangles (make meshes with MakeMesh)", context, o.name);
  }
  const int used = o.type == ShapeType::kBox ? 3 : o.type == ShapeType::kCylinder ? 2 : o.type == ShapeType::kSphere ? 1 : 0;
  static const char* kNames[3][3] = {{"size x", "size y", "size z"}, {"radius", "length", ""}, {"radius", "", ""}};
  const int row = static_cast<int>(o.type);
  for (int i = 0; i < used; ++i) {
    if (!std::isfinite(o.size[i]) || o.size[i] <= 0)
      Throw("{}: obstacle '{}' ({}): {} = {} must be a finite positive length [m]", context, o.name,
            ShapeName(o.type), kNames[row][i], o.size[i]);
  }
  if (!IsValidPose(o.X_WO))
    Throw("{}: obstacle '{}' has an invalid pose (non-finite or non-orthonormal rotation): {}", context, o.name,
          ToString(o.X_WO));
  if (!std::isfinite(o.padding) || o.padding < 0)
    Throw("{}: obstacle '{}': padding = {} must be finite and >= 0 [m]", context, o.name, o.padding);
}

double DistanceToCollisionObject(const CollisionObject& o, const Vector3& p_W) {
  const Vector3 p_O = o.X_WO.inverse() * p_W;
  switch (o.type) {
    case ShapeType::kBox: {
      const Vector3 d = (p_O.cwiseAbs() - o.size / 2).cwiseMax(0.0);
      return d.norm();
    }
    case ShapeType::kCylinder: {
      const double radial = std::max(std::hypot(p_O.x(), p_O.y()) - o.size[0], 0.0);
      const double axial = std::max(std::abs(p_O.z()) - o.size[1] / 2, 0.0);
      return std::hypot(radial, axial);
    }
    case ShapeType::kSphere: return std::max(p_O.norm() - o.size[0], 0.0);
    case ShapeType::kMesh: return o.ConvexContains(p_O) ? 0.0 : std::sqrt(o.bvh->SquaredDistance(p_O));
  }
  return 0;
}

nlohmann::json ToJson(const CollisionObject& o) {
  nlohmann::json j;
  j["name"] = o.name;
  j["type"] = ShapeName(o.type);
  switch (o.type) {
    case ShapeType::kBox: j["size"] = ToJson(o.size); break;
    case ShapeType::kCylinder:
      j["radius"] = o.size[0];
      j["length"] = o.size[1];
      break;
    case ShapeType::kSphere: j["radius"] = o.size[0]; break;
    case ShapeType::kMesh:
      j["triangles"] = o.mesh ? o.mesh->triangles.size() : 0;
      j["convex"] = o.convex != nullptr;
      break;
  }
  j["pose"] = ToJson(o.X_WO);
  j["padding"] = o.padding;
  return j;
}

nlohmann::json CollisionObjectsToJson(const std::vector<CollisionObject>& obstacles) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& o : obstacles) list.push_back(ToJson(o));
  return {{"obstacles", list}};
}

namespace {

double JsonNumber(const nlohmann::json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) Throw("{}: missing field '{}'", where, key);
  if (!j[key].is_number()) Throw("{}: field '{}' must be a number, got {}", where, key, j[key].dump());
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) Throw("{}: field '{}' is not finite", where, key);
  return v;
}

Eigen::VectorXd JsonNumbers(const nlohmann::json& j, const std::string& key, int n, const std::string& where) {
  if (!j.contains(key)) Throw("{}: missing field '{}'", where, key);
  const auto& a = j[key];
  if (!a.is_array() || static_cast<int>(a.size()) != n)
    Throw("{}: field '{}' must be a list of {} numbers, got {}", where, key, n, a.dump());
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    if (!a[i].is_number()) Throw("{}: field '{}' must be a list of {} numbers, got {}", where, key, n, a.dump());
    v[i] = a[i].get<double>();
    // JSON has no NaN literal; nlohmann parses none, but a null would fail above.
    if (!std::isfinite(v[i])) Throw("{}: field '{}' has a non-finite value", where, key);
  }
  return v;
}

}  // namespace

std::vector<CollisionObject> CollisionObjectsFromJson(const nlohmann::json& json, const std::string& context,
                                        double default_padding) {
  const nlohmann::json* list = &json;
  if (json.is_object()) {
    if (!json.contains("obstacles"))
      Throw("{}: not an obstacle file: expected a list or an object with an 'obstacles' list", context);
    list = &json["obstacles"];
    if (json.contains("frame") && json["frame"].is_string()) {
      const std::string frame = json["frame"].get<std::string>();
      if (frame != "world" && frame != "base")
        Throw("{}: obstacles are in frame '{}'; planning needs them in 'world' (the robot's root frame)", context, frame);
    }
  }
  if (!list->is_array()) Throw("{}: 'obstacles' must be a list, got {}", context, list->dump());
  std::vector<CollisionObject> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const auto& e = (*list)[i];
    std::string where = fmt::format("{}: obstacles[{}]", context, i);
    if (!e.is_object()) Throw("{} must be an object, got {}", where, e.dump());
    CollisionObject o;
    o.name = e.contains("name") && e["name"].is_string() ? e["name"].get<std::string>() : fmt::format("obstacle_{}", i);
    where += " ('" + o.name + "')";
    if (!names.insert(o.name).second) Throw("{}: duplicate obstacle name '{}'", context, o.name);
    // "type", or "shape" as perception's obstacles.json spells it.
    const char* type_key = e.contains("type") ? "type" : "shape";
    if (!e.contains(type_key) || !e[type_key].is_string())
      Throw("{}: missing field 'type' (box, cylinder or sphere)", where);
    const std::string type = e[type_key].get<std::string>();
    if (type == "box") {
      o.type = ShapeType::kBox;
      o.size = JsonNumbers(e, "size", 3, where);
    } else if (type == "cylinder") {
      o.type = ShapeType::kCylinder;
      o.size = Vector3(JsonNumber(e, "radius", where), JsonNumber(e, "length", where), 0);
    } else if (type == "sphere") {
      o.type = ShapeType::kSphere;
      o.size = Vector3(JsonNumber(e, "radius", where), 0, 0);
    } else {
      Throw("{}: unknown type '{}' (expected box, cylinder or sphere)", where, type);
    }
    if (e.contains("pose")) {
      const auto& p = e["pose"];
      if (!p.is_object()) Throw("{}: field 'pose' must be an object", where);
      const std::string pw = where + ".pose";
      o.X_WO.translation() = JsonNumbers(p, "position", 3, pw);
      if (p.contains("quaternion_wxyz")) {
        const Eigen::VectorXd q = JsonNumbers(p, "quaternion_wxyz", 4, pw);
        if (q.norm() < 1e-9) Throw("{}: 'quaternion_wxyz' has zero norm", pw);
        o.X_WO.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
      } else if (p.contains("rpy")) {
        o.X_WO.linear() = RotationFromRpy(JsonNumbers(p, "rpy", 3, pw));
      }
    }
    o.padding = e.contains("padding") ? JsonNumber(e, "padding", where) : default_padding;
    ValidateCollisionObject(o, context);
    out.push_back(o);
  }
  return out;
}

std::vector<CollisionObject> LoadCollisionObjectsJson(const std::string& path, double default_padding) {
  return CollisionObjectsFromJson(LoadJsonFile(path), path, default_padding);
}

}  // namespace vsrrt
