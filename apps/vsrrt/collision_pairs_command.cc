// vsrrt collision-pairs: the link pairs to disable for self-collision, found the way MoveIt's setup
// assistant finds them (adjacent links, pairs touching at the home pose, pairs colliding in almost every
// random configuration), written as SRDF <disable_collisions> elements to paste into a robot's SRDF.
#include <memory>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/common/xml_escape.h"
#include "vsrrt/planning/robot_collision_model.h"

namespace vsrrt::app {
namespace {

struct CollisionPairsOptions {
  SceneOptions robot;  ///< --robot, --package-path
  std::string urdf, srdf, config, out;
  int samples = 2000;
  bool never = false;
};

int RunCollisionPairs(const CollisionPairsOptions& o) {
  // The URDF only: the SRDF's own pairs are what this recomputes.
  RobotDescriptionSource source;
  if (!o.urdf.empty()) {
    if (!o.robot.robot.empty()) Throw("give either --robot or --urdf, not both");
    source.urdf = o.urdf;
    source.package_path.paths = o.robot.package_paths;
  } else {
    source = ResolveRobotConfig(o.robot).description;
    source.srdf.clear();
  }
  CollisionModelParams params;
  if (!o.config.empty()) params = ParseCollisionModelParams(LoadYamlFile(o.config)["collision"], o.config + ": collision");
  if (o.samples < 0) Throw("--samples {} must be >= 0", o.samples);
  params.acm_samples = o.samples;
  params.acm_prune_never = o.never;
  const RobotDescription description = LoadRobotDescription(source);
  const RobotCollisionModel model(DescriptionOf(description.model), params);
  const std::vector<SrdfDisabledCollision> pairs = DisabledCollisionPairs(model);

  std::string xml = fmt::format(
      "<!-- Disabled collision pairs of '{}' ({}), by `vsrrt collision-pairs` ({} samples, seed {}, self padding "
      "{} m): paste into the robot's SRDF. -->\n",
      EscapeXml(description.model->name()), EscapeXml(description.urdf_path), params.acm_samples, params.acm_seed,
      params.self_padding);
  std::map<std::string, int> counts;
  for (const SrdfDisabledCollision& p : pairs) {
    xml += fmt::format("  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>\n", EscapeXml(p.link1),
                       EscapeXml(p.link2), p.reason);
    ++counts[p.reason];
  }
  WriteFileAtomic(o.out, xml);
  std::string summary;
  for (const auto& [reason, n] : counts) summary += fmt::format("{}{} {}", summary.empty() ? "" : ", ", n, reason);
  fmt::print("collision-pairs: {} pairs ({}) of {} checked body pairs -> {}\n", pairs.size(),
             summary.empty() ? "none" : summary, model.num_checked_pairs(), o.out);
  return kExitOk;
}

const int kCollisionPairsRegistered = RegisterCommand({
    "collision-pairs",
    "The self-collision pairs to disable (as MoveIt's setup assistant finds them), as SRDF elements",
    60,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<CollisionPairsOptions>();
      AddRobotOptions(sub, &o->robot);
      sub.add_option("--urdf", o->urdf, "A robot from its URDF (instead of --robot)")->check(CLI::ExistingFile);
      sub.add_option("--samples", o->samples, "Random configurations drawn")->capture_default_str();
      sub.add_flag("--never", o->never, "Also disable pairs that never collided in the samples (MoveIt's 'Never')");
      sub.add_option("--config", o->config, "YAML with a collision: section (paddings, sphere sizes, acm_seed)")
          ->check(CLI::ExistingFile);
      sub.add_option("--out", o->out, "The file to write (an SRDF fragment)")->required();
      sub.footer(
          "Pairs: links on bodies joined by a joint ('Adjacent'), bodies touching at the home pose (every joint\n"
          "at 0, clamped into its limits: 'Default'), bodies colliding in at least 95% of the random\n"
          "configurations ('Always'), and with --never those never colliding ('Never'). The checker is this\n"
          "project's sphere model (with the config's paddings), so the pairs are what its planner needs.\n"
          "Example: vsrrt collision-pairs --urdf my_arm.urdf --package-path ~/ws/src --out pairs.srdf");
      return [o] { return RunCollisionPairs(*o); };
    },
});

}  // namespace
}  // namespace vsrrt::app
