#include "vsrrt/robot/triangle_mesh.h"

#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/collada_limits.h"

namespace vsrrt {

Vector3 TriangleMesh::min() const {
  if (vertices.empty()) return Vector3::Zero();
  Vector3 lo = vertices.front();
  for (const Vector3& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Vector3 TriangleMesh::max() const {
  if (vertices.empty()) return Vector3::Zero();
  Vector3 hi = vertices.front();
  for (const Vector3& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

double TriangleMesh::Area() const {
  double area = 0;
  for (const auto& t : triangles)
    area += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return area;
}

namespace {

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d M;
  M << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return M;
}

// Appends the triangles of `node` and its children, posed by the accumulated node transforms; vertices at
// the same position are one (STL repeats them per face, with the face's normal).
void CollectNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_parent, const Vector3& scale,
                 std::map<std::array<double, 3>, int>* index, TriangleMesh* out) {
  const Eigen::Matrix4d X = X_parent * ToEigen(node.mTransformation);
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    std::vector<int> ids(mesh.mNumVertices);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Vector3 q = (X * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>().cwiseProduct(scale);
      const auto [it, added] = index->try_emplace({q.x(), q.y(), q.z()}, static_cast<int>(out->vertices.size()));
      if (added) out->vertices.push_back(q);
      ids[v] = it->second;
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      const std::array<int, 3> t{ids[face.mIndices[0]], ids[face.mIndices[1]], ids[face.mIndices[2]]};
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate
      out->triangles.push_back(t);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) CollectNode(scene, *node.mChildren[c], X, scale, index, out);
}

}  // namespace

TriangleMesh LoadTriangleMesh(const std::string& path, const Vector3& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) Throw("mesh file '{}' does not exist", path);
  if (!scale.allFinite() || (scale.array() == 0).any()) Throw("mesh '{}': scale {} must be finite and non-zero", path, ToString(scale));
  // assimp 5.2 does not bound what a malformed COLLADA file makes it allocate (collada_limits.h).
  if (const std::string text = ReadTextFile(path); LooksLikeCollada(path, text)) CheckColladaLimits(text, path);
  Assimp::Importer importer;
  // As ROS's geometric_shapes loads meshes: a COLLADA file's up axis is not applied (URDF frames are the
  // mesh's own coordinates).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    Throw("mesh file '{}' could not be read: {}", path, importer.GetErrorString());
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index;
  CollectNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), scale, &index, &mesh);
  if (mesh.triangles.empty()) Throw("mesh file '{}' holds no triangles", path);
  for (const Vector3& v : mesh.vertices)
    if (!v.allFinite()) Throw("mesh file '{}' has a vertex that is not finite", path);
  return mesh;
}

namespace {

// Runs qhull on `vertices` with `options` and calls visit(qh) on the hull before it is freed.
// @throws vsrrt::Error (naming `what`) when qhull fails or finds fewer than four facets.
template <typename Visit>
void RunQhull(const std::vector<Vector3>& vertices, const char* options_text, const std::string& what, Visit visit) {
  if (vertices.size() < 4) Throw("{}: {} vertices cannot make a solid convex hull (at least 4 needed)", what, vertices.size());
  std::vector<coordT> points;
  points.reserve(3 * vertices.size());
  for (const Vector3& v : vertices) points.insert(points.end(), {v.x(), v.y(), v.z()});

  // qhull writes its diagnostics to a stream: keep them for the message.
  char* buffer = nullptr;
  std::size_t buffer_size = 0;
  FILE* errors = open_memstream(&buffer, &buffer_size);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  QHULL_LIB_CHECK
  qh_zero(qh, errors);
  std::string options(options_text);
  const int code = qh_new_qhull(qh, 3, static_cast<int>(vertices.size()), points.data(), False, options.data(), nullptr, errors);
  int facets = 0;
  if (code == 0) {
    facets = qh->num_facets;
    if (facets >= 4) visit(qh);
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(errors);
  const std::string message(buffer ? buffer : "", buffer_size);
  std::free(buffer);
  if (code != 0 || facets < 4) {
    const std::string first_line = message.substr(0, message.find('\n'));
    Throw("{}: its vertices have no solid convex hull (flat or degenerate){}", what,
          first_line.empty() ? "" : ": qhull: " + first_line);
  }
}

}  // namespace

std::vector<HalfSpace> ConvexHullHalfSpaces(const std::vector<Vector3>& vertices, const std::string& what) {
  std::vector<HalfSpace> planes;
  RunQhull(vertices, "qhull", what, [&](qhT* qh) {
    facetT* facet;
    FORALLfacets {
      HalfSpace h;
      h.normal = Vector3(facet->normal[0], facet->normal[1], facet->normal[2]);
      h.offset = -facet->offset;  // qhull: normal . p + offset <= 0 inside
      planes.push_back(h);
    }
  });
  // Each plane through its farthest vertex: qhull's merged facets may leave a vertex outside by rounding,
  // and the hull must contain them all.
  for (HalfSpace& h : planes) {
    h.normal.normalize();
    h.offset = -std::numeric_limits<double>::infinity();
    for (const Vector3& v : vertices) h.offset = std::max(h.offset, h.normal.dot(v));
  }
  return planes;
}

TriangleMesh ConvexHullMesh(const std::vector<Vector3>& points, const std::string& what) {
  TriangleMesh mesh;
  RunQhull(points, "qhull Qt", what, [&](qhT* qh) {
    // Hull vertices renumbered compactly; each (triangulated) facet wound counter-clockwise from outside.
    std::map<int, int> index;
    const auto vertex_index = [&](vertexT* vertex) {
      const int id = qh_pointid(qh, vertex->point);
      const auto [it, added] = index.emplace(id, static_cast<int>(mesh.vertices.size()));
      if (added) mesh.vertices.push_back(points[id]);
      return it->second;
    };
    facetT* facet;
    FORALLfacets {
      std::array<int, 3> t{};
      int n = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (n < 3) t[n] = vertex_index(vertex);
        ++n;
      }
      if (n != 3) continue;
      const Vector3& a = mesh.vertices[t[0]];
      const Vector3 normal = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
      if (normal.dot(Vector3(facet->normal[0], facet->normal[1], facet->normal[2])) < 0) std::swap(t[1], t[2]);
      mesh.triangles.push_back(t);
    }
  });
  return mesh;
}

}  // namespace vsrrt
