// vsrrt demo: the main job on the built-in default scene: `vsrrt run` with every default.
#include <memory>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/mission_run.h"

namespace vsrrt::app {
namespace {

const int kDemoRegistered = RegisterCommand({
    "demo",
    "The whole mission on the built-in default scene (scenes/tabletop.yaml): vsrrt run with its defaults",
    1,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<MissionRunOptions>();
      AddMissionRunOptions(sub, o.get(), /*out_required=*/false);
      o->scene.out = "out/demo";
      sub.footer(
          "Senses the table with the pedestal depth camera, plans around the boxes it found with\n"
          "RRT-Connect, follows the path open-loop on the miscalibrated robot (it lands about 8 mm\n"
          "off), then servos the wrist camera onto the reference image until it is within 2 mm and\n"
          "0.5 deg. Writes out/demo/report.html (open it in a browser), run.json and the images.\n"
          "Takes a few seconds. Same options as 'vsrrt run' (see vsrrt run --help).");
      return [o] { return RunMissionAndWrite(*o, "demo"); };
    },
});

}  // namespace
}  // namespace vsrrt::app
