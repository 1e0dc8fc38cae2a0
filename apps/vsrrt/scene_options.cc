#include "apps/vsrrt/scene_options.h"

#include "vsrrt/sim/scene_generator.h"

namespace vsrrt::app {

void AddRobotOptions(CLI::App& sub, SceneOptions* options) {
  sub.add_option("--robot", options->robot,
                 "Robot config (YAML: URDF, SRDF, planning group, wrist camera, default scene; see "
                 "configs/robots/); default: configs/robots/baxter.yaml")
      ->check(CLI::ExistingFile);
  sub.add_option("--package-path", options->package_paths,
                 "A folder where package://NAME/... is NAME/... (repeatable; searched before the config's "
                 "package_paths and $ROS_PACKAGE_PATH)");
}

void AddSceneOptions(CLI::App& sub, SceneOptions* options, bool out_required) {
  AddRobotOptions(sub, options);
  sub.add_option("--scene", options->scene_file,
                 "Scene file (YAML, see scenes/tabletop.yaml); default: the robot's default scene");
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

RobotConfig ResolveRobotConfig(const SceneOptions& options) {
  return LoadRobotConfig(options.robot.empty() ? DefaultRobotConfigPath() : options.robot, options.package_paths);
}

Scene ResolveScene(const SceneOptions& options, const RobotConfig& robot) {
  const Scene base = options.scene_file.empty() ? RobotDefaultScene(robot) : LoadScene(options.scene_file, RobotBaseScene(robot));
  return options.seed ? GenerateScene(*options.seed, base, robot.scene_generator) : base;
}

Scene ResolveScene(const SceneOptions& options) { return ResolveScene(options, ResolveRobotConfig(options)); }

}  // namespace vsrrt::app
