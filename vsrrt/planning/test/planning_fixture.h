#pragma once
// Helpers shared by the planning tests: the Baxter description (URDF + SRDF), the neutral start, a
// tabletop scene, seeded random configurations.

#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "vsrrt/common/geometry.h"
#include "vsrrt/planning/planning_group.h"
#include "vsrrt/planning/planning_scene.h"
#include "vsrrt/robot/robot_description.h"
#include "vsrrt/robot/robot_model.h"
#include "vsrrt/robot/test/shared_data.h"

namespace vsrrt::test {

/// models/baxter/baxter.urdf with models/baxter/baxter.srdf, loaded once.
inline const RobotDescription& BaxterDescription() {
  static const RobotDescription description = LoadRobotDescription(
      {std::string(VSRRT_SOURCE_DIR) + "/models/baxter/baxter.urdf", std::string(VSRRT_SOURCE_DIR) + "/models/baxter/baxter.srdf", {}, {}});
  return description;
}

/// The Baxter model.
inline std::shared_ptr<const RobotModel> Baxter() { return BaxterDescription().model; }

/// Baxter's SRDF (groups left_arm, right_arm, both_arms; its disabled collision pairs).
inline const Srdf& BaxterSrdf() { return BaxterDescription().srdf; }

/// The default collision model of the description (built once).
inline std::shared_ptr<const RobotCollisionModel> BaxterCollision() {
  static const auto model = std::make_shared<const RobotCollisionModel>(BaxterDescription());
  return model;
}

/// MoveIt's test Panda (URDF, SRDF, collision meshes through package://) from the recorded data, loaded
/// once; null when the shared data is missing.
inline const RobotDescription* PandaDescription() {
  static const std::optional<RobotDescription> description = []() -> std::optional<RobotDescription> {
    if (SharedData("panda").empty()) return std::nullopt;
    RobotDescriptionSource s;
    s.urdf = "package://moveit_resources_panda_description/panda.urdf";
    s.srdf = "package://moveit_resources_panda_description/panda.srdf";
    s.package_path.paths = {PandaPackagePath()};
    return LoadRobotDescription(s);
  }();
  return description ? &*description : nullptr;
}

/// The MotionBenchMaker data folder, or "" when the shared data is missing.
inline std::string MbmDir() {
  const std::string dir = std::string(VSRRT_SHARED_DATA_DIR) + "/mbm-baxter";
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

/// Baxter's untucked neutral pose (both arms), as in scenes/tabletop.yaml [rad].
inline VectorX Neutral(const RobotModel& model = *Baxter()) {
  return model.PositionsFromMap({{"left_s1", -0.55}, {"left_e1", 0.75}, {"left_w1", 1.26},
                                 {"right_s1", -0.55}, {"right_e1", 0.75}, {"right_w1", 1.26}});
}

/// The default table (top at z = -0.19, 0.8 x 1.4 x 0.04 at x = 0.8) and three objects on it.
inline std::vector<CollisionObject> Tabletop() {
  return {MakeBox("table", Vector3(0.8, 1.4, 0.04), MakePose(Vector3(0.8, 0, -0.21))),
          MakeBox("target_box", Vector3(0.12, 0.16, 0.08), MakePose(Vector3(0.66, 0.20, -0.15), Vector3(0, 0, -0.26))),
          MakeCylinder("tall_can", 0.05, 0.24, MakePose(Vector3(0.92, 0.05, -0.07))),
          MakeBox("cereal_box", Vector3(0.07, 0.19, 0.27), MakePose(Vector3(0.86, 0.30, -0.055), Vector3(0, 0, 0.17)))};
}

/// A camera pose looking straight down at (x, y, z) (optical z = -z_W).
inline Pose LookingDown(double x, double y, double z) {
  Pose X = Pose::Identity();
  X.linear() << 0, 1, 0,  //
      1, 0, 0,            //
      0, 0, -1;
  X.translation() = Vector3(x, y, z);
  return X;
}

/// A uniformly random full configuration within the limits.
inline VectorX RandomConfiguration(const RobotModel& model, std::mt19937_64& rng) {
  VectorX q(model.num_movable());
  for (int k = 0; k < model.num_movable(); ++k) {
    const Joint& j = model.joints()[model.movable_joints()[k]];
    q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
  }
  return q;
}

/// Index of a movable joint in the full q.
inline int Q(const RobotModel& model, const std::string& joint) {
  const auto names = model.movable_joint_names();
  return static_cast<int>(std::find(names.begin(), names.end(), joint) - names.begin());
}

}  // namespace vsrrt::test
