#include "vsrrt/robot/collada_limits.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/scratch_dir.h"
#include "vsrrt/robot/triangle_mesh.h"

namespace vsrrt {
namespace {

// One triangle, as an exporter writes it; `primitive` replaces its <triangles> element.
std::string Dae(const std::string& primitive = R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>)") {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
    )" + primitive + R"(
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n"><instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

std::string ErrorOf(const std::string& text) {
  try {
    CheckColladaLimits(text, "link.dae");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(ColladaLimits, AWellFormedMeshPasses) {
  EXPECT_EQ(ErrorOf(Dae()), "");
  EXPECT_EQ(ErrorOf(Dae(R"(<polylist count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><vcount>3</vcount><p>0 1 2</p></polylist>)")), "");
  EXPECT_EQ(ErrorOf(Dae(R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>-0 +1
    2</p></triangles>)")), "");
}

TEST(ColladaLimits, AnIndexListOfOtherThanIntegersIsRefused) {
  // The fuzz finding fuzz/findings/mesh/dae_index_list_not_integers: assimp's <p> loop stalls on the
  // first byte that is not a digit, a sign or a space, appending zeros until memory runs out.
  const std::string e = ErrorOf(Dae(R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 2 1 )"
                                    "\xCD\xDF" R"( 3</p></triangles>)"));
  EXPECT_NE(e.find("mesh file 'link.dae' line 8: <p> must hold integers separated by spaces, not '\\xCD'"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(Dae(R"(<polylist count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><vcount>3x</vcount><p>0 1 2</p></polylist>)"))
                .find("<vcount> must hold integers separated by spaces, not 'x'"),
            std::string::npos);
}

TEST(ColladaLimits, SizesTheFileCannotHoldAreRefused) {
  std::string e = ErrorOf(Dae(R"(<triangles count="4000000000"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>)"));
  EXPECT_NE(e.find("<triangles count=\"4000000000\"> is more than a file of"), std::string::npos) << e;
  e = ErrorOf(Dae(R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="-1"/><p>0 1 2</p></triangles>)"));
  EXPECT_NE(e.find("<input offset=\"-1\"> is not a non-negative integer"), std::string::npos) << e;
  // Each size within the file's, the product not: 300 triangles x 3 x 300 inputs.
  e = ErrorOf(Dae(R"(<triangles count="300"><input semantic="VERTEX" source="#tri-vtx" offset="299"/><p>0 1 2</p></triangles>)"));
  EXPECT_NE(e.find("line 8: <triangles> declares 900 indices for each of 300 interleaved inputs, more than a file of"),
            std::string::npos)
      << e;
  e = ErrorOf(Dae(R"(<polylist count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><vcount>99999999999999999999</vcount><p>0 1 2</p></polylist>)"));
  EXPECT_NE(e.find("<polylist> declares"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("<COLLADA><library_geometries>").find("mesh file 'link.dae' is not well-formed XML (line 1)"),
            std::string::npos);
}

TEST(ColladaLimits, AnAccessorReadingPastItsArrayIsRefused) {
  // The fuzz finding fuzz/findings/mesh/dae_array_without_count: a float_array without `count` is empty to
  // assimp, which then reads its accessor's 4 points from a null pointer.
  std::string text = Dae();
  text.replace(text.find("count=\"9\""), 9, "cokunt=\"9\"");
  std::string e = ErrorOf(text);
  EXPECT_NE(e.find("line 5: <accessor source=\"#tri-pos-array\" count=\"3\"> reads 9 values of an array of 0"),
            std::string::npos)
      << e;
  text = Dae();
  text.replace(text.find("count=\"3\" stride"), 9, "count=\"4\"");
  e = ErrorOf(text);
  EXPECT_NE(e.find("reads 12 values of an array of 9"), std::string::npos) << e;
  // An accessor of an array in another file is assimp's to resolve (or refuse).
  text = Dae();
  text.replace(text.find("source=\"#tri-pos-array\""), 23, "source=\"other.dae#pos\"");
  EXPECT_EQ(ErrorOf(text), "");
}

TEST(ColladaLimits, PrimitivesOtherThanTheirCountAreRefused) {
  // The fuzz finding fuzz/findings/mesh/dae_triangles_without_indices: assimp asserts that the <p> lists
  // hold `count` primitives and aborts the process.
  std::string e = ErrorOf(Dae(R"(<triangles count="4"><input semantic="VERTEX" source="#tri-vtx" offset="0"/></triangles>)"));
  EXPECT_NE(e.find("line 8: <triangles count=\"4\"> has 0 <p> lists of indices: 0 primitives"), std::string::npos) << e;
  e = ErrorOf(Dae(R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p><p>0 2 1</p></triangles>)"));
  EXPECT_NE(e.find("has 2 <p> lists of indices: 2 primitives"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(Dae(R"(<polygons count="2"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></polygons>)"))
                .find("<polygons count=\"2\"> has 1 <p> lists"),
            std::string::npos);
  // One polygon per <p>; an empty <p> is skipped by assimp and here; no primitives, no indices needed.
  EXPECT_EQ(ErrorOf(Dae(R"(<polygons count="2"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p><p/><p>0 2 1</p></polygons>)")), "");
  EXPECT_EQ(ErrorOf(Dae(R"(<triangles count="0"><input semantic="VERTEX" source="#tri-vtx" offset="0"/></triangles>)")), "");
}

TEST(ColladaLimits, LoadTriangleMeshChecksColladaFilesBeforeAssimp) {
  const std::string dir = test::ScratchDir().string();
  std::ofstream(dir + "/tri.dae") << Dae();
  EXPECT_EQ(LoadTriangleMesh(dir + "/tri.dae").triangles.size(), 1u);
  // Named otherwise, it is still COLLADA to assimp, and to the check.
  std::ofstream(dir + "/bad.mesh") << Dae(R"(<triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 ? 2</p></triangles>)");
  EXPECT_TRUE(LooksLikeCollada(dir + "/bad.mesh", Dae()));
  EXPECT_TRUE(LooksLikeCollada("LINK.DAE", ""));
  EXPECT_FALSE(LooksLikeCollada("link.stl", "solid box\n"));
  try {
    LoadTriangleMesh(dir + "/bad.mesh");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.mesh' line 8: <p> must hold integers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
