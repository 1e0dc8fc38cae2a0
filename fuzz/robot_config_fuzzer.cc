// Fuzz harness: robot configs (configs/robots/*.yaml) through LoadRobotConfig
// (vsrrt/pipeline/robot_config.h), as `--robot FILE` reads them. A config that loads has a URDF, a
// planning group and a wrist camera of positive size.
#include "fuzz/fuzz_input.h"
#include "vsrrt/pipeline/robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "robot.yaml");
  vsrrt::fuzz::ExpectBadInputOnly("robot_config", path, [&] {
    const vsrrt::RobotConfig config = vsrrt::LoadRobotConfig(path);
    if (config.description.urdf.empty() || config.planning_group.empty())
      vsrrt::fuzz::Finding("robot_config", "a config loaded without a URDF or a planning group");
    (void)vsrrt::ToJson(config);
  });
  return 0;
}
