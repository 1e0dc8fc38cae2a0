// Fuzz harness: SRDF text through ParseSrdf (vsrrt/robot/srdf.h) against the repository's Baxter model,
// as a robot config's `srdf` is read. Every group of an SRDF that loads resolves to joints and links, or
// is refused with an error naming the SRDF.
#include "fuzz/fuzz_input.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/srdf.h"

namespace {

const vsrrt::RobotModel& Model() {
  static const vsrrt::RobotModel model = vsrrt::RobotModel::FromUrdfFile(vsrrt::DataDir() + "/models/baxter/baxter.urdf");
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const vsrrt::RobotModel& model = Model();
  vsrrt::fuzz::ExpectBadInputOnly("srdf", "fuzz.srdf", [&] {
    const vsrrt::Srdf srdf = vsrrt::ParseSrdf(xml, "fuzz.srdf", model);
    for (const vsrrt::SrdfGroup& group : srdf.groups)
      vsrrt::fuzz::ExpectBadInputOnly("srdf", "fuzz.srdf", [&] {
        (void)vsrrt::ResolveGroupJoints(srdf, model, group.name);
        (void)vsrrt::ResolveGroupLinks(srdf, model, group.name);
      });
  });
  return 0;
}
