#include "apps/vsrrt/scene_options.h"

#include "vsrrt/sim/scene_generator.h"

namespace vsrrt::app {

void AddSceneOptions(CLI::App& sub, SceneOptions* options, bool out_required) {
  sub.add_option("--scene", options->scene_file,
                 "Scene file (YAML, see scenes/tabletop.yaml); default: the built-in tabletop scene");
  sub.add_option("--seed", options->seed,
                 "Draw a random cluttered tabletop from this seed (objects, target, goal, kinematic error), "
                 "on top of --scene's robot, table and cameras")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            // Without this CLI11 wraps "-3" around into a huge unsigned seed.
            if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
              return "a seed is a whole number >= 0, got '" + text + "'";
            return "";
          },
          "SEED"));
  auto* out = sub.add_option("--out", options->out, "Output folder (created if missing)");
  if (out_required) out->required();
}

Scene ResolveScene(const SceneOptions& options) {
  const Scene base = LoadScene(options.scene_file.empty() ? DefaultScenePath() : options.scene_file);
  return options.seed ? GenerateScene(*options.seed, base) : base;
}

}  // namespace vsrrt::app
