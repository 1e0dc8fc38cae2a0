// Fuzz harness: obstacles.json through LoadCollisionObjectsJson (vsrrt/planning/collision_object.h), as
// `vsrrt plan --obstacles FILE` reads it. Obstacles that load must come back from their own JSON (what
// perception writes) with the same names, shapes and sizes, and poses to rounding.
#include "fuzz/fuzz_input.h"
#include "vsrrt/planning/collision_object.h"

namespace {

bool SameObstacle(const vsrrt::CollisionObject& a, const vsrrt::CollisionObject& b) {
  return a.name == b.name && a.type == b.type && a.size == b.size && a.padding == b.padding &&
         a.X_WO.isApprox(b.X_WO, 1e-9);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "obstacles.json");
  vsrrt::fuzz::ExpectBadInputOnly("obstacles", path, [&] {
    const std::vector<vsrrt::CollisionObject> obstacles = vsrrt::LoadCollisionObjectsJson(path, 0.02);
    const nlohmann::json written = vsrrt::CollisionObjectsToJson(obstacles);
    try {
      const std::vector<vsrrt::CollisionObject> again = vsrrt::CollisionObjectsFromJson(written, "written");
      bool same = again.size() == obstacles.size();
      for (std::size_t i = 0; same && i < again.size(); ++i) same = SameObstacle(again[i], obstacles[i]);
      if (!same) vsrrt::fuzz::Finding("obstacles", "obstacles read back from their JSON differ: " + written.dump());
    } catch (const vsrrt::Error& e) {
      vsrrt::fuzz::Finding("obstacles", std::string("obstacles that loaded do not load from their JSON: ") + e.what());
    }
  });
  return 0;
}
