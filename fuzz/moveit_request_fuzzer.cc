// Fuzz harness: MoveIt MotionPlanRequest YAML through LoadMoveItRequest (vsrrt/planning/moveit_io.h), as
// `vsrrt plan --moveit-request FILE` reads it. A request that loads has a group and finite joint goals.
#include <cmath>

#include "fuzz/fuzz_input.h"
#include "vsrrt/planning/moveit_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = vsrrt::fuzz::WriteScratchFile(data, size, "request.yaml");
  vsrrt::fuzz::ExpectBadInputOnly("moveit_request", path, [&] {
    const vsrrt::MoveItRequest request = vsrrt::LoadMoveItRequest(path);
    if (request.group.empty() || request.goal.empty()) vsrrt::fuzz::Finding("moveit_request", "no group or no goal");
    for (const auto& [name, value] : request.goal)
      if (!std::isfinite(value)) vsrrt::fuzz::Finding("moveit_request", "goal of '" + name + "' is not finite");
  });
  return 0;
}
