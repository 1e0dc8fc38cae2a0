// Fuzz harness: scene files through LoadScene (vsrrt/sim/scene.h), as `--scene FILE` reads them.
// A scene that loads must have finite, positive object sizes and a valid goal pose.
#include "fuzz/fuzz_input.h"
#include "vsrrt/sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "scene.yaml");
  vsrrt::fuzz::ExpectBadInputOnly("scene", path, [&] {
    const vsrrt::Scene scene = vsrrt::LoadScene(path);
    for (const vsrrt::SceneObject& o : scene.objects)
      if (!o.size.allFinite() || (o.size.array() <= 0).any() || !vsrrt::IsValidPose(o.X_WO))
        vsrrt::fuzz::Finding("scene", "object '" + o.name + "' has a bad size or pose");
    if (!vsrrt::IsValidPose(scene.goal_X_WC)) vsrrt::fuzz::Finding("scene", "the goal pose is not a valid pose");
  });
  return 0;
}
