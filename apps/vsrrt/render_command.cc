// vsrrt render: pictures of a scene and its ground truth.
#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "apps/vsrrt/sim_outputs.h"
#include "vsrrt/common/file_io.h"

namespace vsrrt::app {
namespace {

const int kRenderRegistered = RegisterCommand({
    "render",
    "Render a scene: overview.png, rgb.png, depth.png, depth_mm.png, wrist.png, ground_truth.json",
    10,
    [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<SceneOptions>();
      AddSceneOptions(sub, options.get());
      sub.footer(
          "Builds the MuJoCo world of the scene (the true robot, with its kinematic error), renders the\n"
          "pedestal RGB-D camera, the left wrist camera and an overview, and writes the ground truth:\n"
          "objects with pose and size, the goal pose, and where the true and the nominal models put the hand.\n"
          "Examples:\n  vsrrt render --out out/render\n  vsrrt render --seed 7 --out out/seed7");
      return [options] {
        const Scene scene = ResolveScene(*options);
        Simulator sim(scene);
        // Everything is computed before the folder is touched: bad input leaves nothing behind.
        const SceneImages images = RenderSceneImages(sim);
        const nlohmann::json truth = GroundTruthJson(sim);
        MakeDirectories(options->out);
        WriteImages(options->out, images);
        WriteJson(options->out + "/ground_truth.json", truth);
        fmt::print("render: scene '{}' ({} objects, target '{}') -> {}\n", scene.name, scene.objects.size(),
                   scene.target, options->out);
        fmt::print("  hand camera: true vs nominal model {:.1f} mm, {:.2f} deg apart\n",
                   truth["hand_camera"]["position_error_mm"].get<double>(),
                   truth["hand_camera"]["orientation_error_deg"].get<double>());
        return int(kExitOk);
      };
    },
});

}  // namespace
}  // namespace vsrrt::app
