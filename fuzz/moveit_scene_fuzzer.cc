// Fuzz harness: MoveIt PlanningScene YAML through LoadMoveItScene (vsrrt/planning/moveit_io.h), as
// `vsrrt plan --moveit-scene FILE` reads it. Every obstacle that loads must pass ValidateCollisionObject.
#include "fuzz/fuzz_input.h"
#include "vsrrt/planning/moveit_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "scene.yaml");
  vsrrt::fuzz::ExpectBadInputOnly("moveit_scene", path, [&] {
    const vsrrt::MoveItScene scene = vsrrt::LoadMoveItScene(path, 0.01);
    for (const vsrrt::CollisionObject& o : scene.obstacles) {
      try {
        vsrrt::ValidateCollisionObject(o);
      } catch (const vsrrt::Error& e) {
        vsrrt::fuzz::Finding("moveit_scene", std::string("an obstacle that loaded is invalid: ") + e.what());
      }
    }
  });
  return 0;
}
