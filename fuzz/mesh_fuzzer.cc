// Fuzz harness: collision meshes (a URDF's <mesh filename=...>) through LoadTriangleMesh
// (vsrrt/robot/triangle_mesh.h, assimp) and ConvexHullHalfSpaces (qhull), as the planner's mesh covers
// read them. The first byte picks the file's extension (STL, DAE, OBJ); the rest is the file. A mesh that
// loads has finite vertices and triangles that index them.
#include "fuzz/fuzz_input.h"
#include "vsrrt/robot/triangle_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"mesh.stl", "mesh.dae", "mesh.obj"};
  const std::string path = vsrrt::fuzz::WriteScratchFile(data + 1, size - 1, kNames[data[0] % 3]);
  vsrrt::fuzz::ExpectBadInputOnly("mesh", path, [&] {
    const vsrrt::TriangleMesh mesh = vsrrt::LoadTriangleMesh(path);
    const int n = static_cast<int>(mesh.vertices.size());
    for (const vsrrt::Vector3& v : mesh.vertices)
      if (!v.allFinite()) vsrrt::fuzz::Finding("mesh", "a vertex is not finite");
    for (const auto& t : mesh.triangles)
      for (int i : t)
        if (i < 0 || i >= n) vsrrt::fuzz::Finding("mesh", "a triangle indexes past the vertices");
    vsrrt::fuzz::ExpectBadInputOnly("mesh", "mesh", [&] { (void)vsrrt::ConvexHullHalfSpaces(mesh.vertices, "mesh"); });
  });
  return 0;
}
