// Fuzz harness: mission parameter files and run.json records through MissionParams::FromFile
// (vsrrt/pipeline/mission.h), as `vsrrt run --config FILE` reads them. Parameters that load must come
// back the same from their own JSON (what run.json records): a run must be repeatable from its record.
#include <yaml-cpp/yaml.h>

#include "fuzz/fuzz_input.h"
#include "vsrrt/pipeline/mission.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "mission.yaml");
  vsrrt::fuzz::ExpectBadInputOnly("mission_config", path, [&] {
    const vsrrt::MissionParams params = vsrrt::MissionParams::FromFile(path);
    const nlohmann::json recorded = params.ToJson();
    try {
      const vsrrt::MissionParams again = vsrrt::MissionParams::FromYaml(YAML::Load(recorded.dump()), "run.json");
      if (again.ToJson() != recorded)
        vsrrt::fuzz::Finding("mission_config", "parameters read back from their JSON differ: " + recorded.dump());
    } catch (const vsrrt::Error& e) {
      vsrrt::fuzz::Finding("mission_config", std::string("parameters that loaded do not load from their JSON: ") +
                                                 e.what() + " in " + recorded.dump());
    }
  });
  return 0;
}
