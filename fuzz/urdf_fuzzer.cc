// Fuzz harness: URDF text through RobotModel::FromUrdfString (vsrrt/robot/robot_model.h), as a scene's
// `robot.urdf` is read. A model that loads must load again from its own ToUrdf() (the simulator builds the
// true robot from it) with the same links and joints.
#include "fuzz/fuzz_input.h"
#include "vsrrt/robot/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  vsrrt::fuzz::ExpectBadInputOnly("urdf", "fuzz.urdf", [&] {
    const vsrrt::RobotModel model = vsrrt::RobotModel::FromUrdfString(xml, "fuzz.urdf");
    try {
      const vsrrt::RobotModel again = vsrrt::RobotModel::FromUrdfString(model.ToUrdf(), "ToUrdf");
      if (again.links().size() != model.links().size() || again.joints().size() != model.joints().size() ||
          again.num_movable() != model.num_movable())
        vsrrt::fuzz::Finding("urdf", "the model read back from ToUrdf() has other links or joints");
    } catch (const vsrrt::Error& e) {
      vsrrt::fuzz::Finding("urdf", std::string("a model that loaded does not load from its ToUrdf(): ") + e.what());
    }
  });
  return 0;
}
