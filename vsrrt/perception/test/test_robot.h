#pragma once
// Shared by the perception tests: the nominal Baxter model and joint configurations by name.

#include <map>
#include <string>

#include "vsrrt/common/file_io.h"
#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt::test {

/// models/baxter/baxter.urdf (loaded once).
inline const RobotModel& Baxter() {
  static const RobotModel model = RobotModel::FromUrdfFile(ResolveDataPath("models/baxter/baxter.urdf"));
  return model;
}

/// The self-filter for both of Baxter's arms (as configs/robots/baxter.yaml names them).
inline SelfFilterParams BaxterSelfFilter() {
  SelfFilterParams p;
  p.arms = {{"base", "left_hand"}, {"base", "right_hand"}};
  return p;
}

/// The world-frame defaults with Baxter's arms in the self-filter.
inline SegmentationParams BaxterSegmentation() {
  SegmentationParams p;
  p.self_filter = BaxterSelfFilter();
  return p;
}

/// Joint positions [rad] from a map of joint names (absent joints at 0).
inline VectorX JointPositions(const RobotModel& model, const std::map<std::string, double>& values) {
  VectorX q = VectorX::Zero(Eigen::Index(model.movable_joints().size()));
  for (std::size_t k = 0; k < model.movable_joints().size(); ++k)
    if (auto it = values.find(model.joints()[model.movable_joints()[k]].name); it != values.end())
      q[Eigen::Index(k)] = it->second;
  return q;
}

/// Both arms reaching forward over the table, hands about 10 cm above it.
inline VectorX ReachingOverTable(const RobotModel& model) {
  return JointPositions(model, {{"left_s0", -0.2}, {"left_s1", -0.1}, {"left_e1", 0.7}, {"left_w1", 0.8},
                                {"right_s0", 0.5}, {"right_s1", -0.05}, {"right_e1", 0.6}, {"right_w1", 0.9}});
}

}  // namespace vsrrt::test
