// vsrrt run: the paper's pipeline end to end on one scene (see vsrrt/pipeline/mission.h).
#include <memory>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/mission_run.h"

namespace vsrrt::app {
namespace {

const int kRunRegistered = RegisterCommand({
    "run",
    "The whole mission on one scene: sense, plan, execute open-loop, servo, score against ground truth",
    15,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<MissionRunOptions>();
      AddMissionRunOptions(sub, o.get(), /*out_required=*/true);
      sub.footer(
          "Stages: calibration (the TRUE robot at the goal takes the reference wrist image), perception\n"
          "(pedestal depth camera -> RANSAC table -> self-filter -> clusters -> boxes), planning (the boxes\n"
          "replace the planning scene's obstacles; goal pose -> IK -> OMPL -> simplified, timed path),\n"
          "execution (open loop on the miscalibrated robot: it lands 1-3 cm off), servo (IBVS onto the\n"
          "reference; each step checked against the planning scene), scoring (true wrist camera vs goal;\n"
          "success = converged within 2 mm and 0.5 deg with no robot contact). The simulator's collision\n"
          "monitor runs the whole time.\n"
          "Writes into --out: run.json (status, every figure, every parameter), report.html (open it in a\n"
          "browser), and the images it shows (overview, segmentation, path, frames, error curves).\n"
          "Exit 0 on success, 1 when a stage failed (run.json says which and why), 2 on bad input.\n"
          "Example: vsrrt run --seed 3 --planner RRTstar --out out/run3\n"
          "Repeat a run exactly: vsrrt run --seed 3 --config out/run3/run.json --out out/run3_again");
      return [o] { return RunMissionAndWrite(*o, "run"); };
    },
});

}  // namespace
}  // namespace vsrrt::app
