#include "apps/vsrrt/sim_outputs.h"

#include <cmath>

#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt::app {
namespace {

nlohmann::json ToJson(const CameraIntrinsics& k) {
  return {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy},
          {"distortion", {k.k1, k.k2, k.p1, k.p2, k.k3}}, {"hfov_deg", k.horizontal_fov() * 180 / M_PI}};
}

nlohmann::json ToJson(const ObjectTruth& o) {
  return {{"name", o.name},
          {"shape", o.shape == ObjectShape::kBox ? "box" : "cylinder"},
          {"size", vsrrt::ToJson(o.size)},
          {"pose", vsrrt::ToJson(o.X_WO)},
          {"box_min", vsrrt::ToJson(o.box_min_W)},
          {"box_max", vsrrt::ToJson(o.box_max_W)}};
}

}  // namespace

SceneImages RenderSceneImages(Simulator& sim) {
  SceneImages images;
  images.rgb["overview.png"] = sim.RenderOverview(1280, 960);
  const RgbdImage rgbd = sim.RenderRgbd(SimCamera::kDepth);
  images.rgb["rgb.png"] = rgbd.rgb;
  images.rgb["depth.png"] = ColorizeDepth(rgbd.depth);
  images.u16["depth_mm.png"] = DepthToMillimetres(rgbd.depth);
  images.rgb["wrist.png"] = sim.RenderRgb(SimCamera::kWrist);
  return images;
}

nlohmann::json GroundTruthJson(const Simulator& sim) {
  const Scene& scene = sim.scene();
  nlohmann::json objects = nlohmann::json::array();
  for (const auto& o : sim.Objects()) objects.push_back(ToJson(o));

  // Where the nominal model believes the hand camera is, at the joint positions the encoders read.
  const KinematicChain chain(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
  const Pose X_nominal = chain.ForwardKinematics(chain.FromModelPositions(sim.JointPositions()));
  const Pose X_true = sim.TrueEndEffectorPose();

  nlohmann::json joints = nlohmann::json::object();
  for (const auto& [name, value] : sim.JointPositionMap()) joints[name] = value;

  return {
      {"scene", {{"name", scene.name}, {"source", scene.source}, {"seed", scene.seed}}},
      {"frame", "world = Baxter base frame (x forward, y left, z up) [m]; poses of optical frames for cameras"},
      {"objects", objects},
      {"table", ToJson(sim.Table())},
      {"target", scene.target},
      {"goal_camera_pose", vsrrt::ToJson(scene.goal_X_WC)},
      {"hand_camera",
       {{"link", scene.robot.arm_chain_tip},
        {"true_pose", vsrrt::ToJson(X_true)},
        {"nominal_pose", vsrrt::ToJson(X_nominal)},
        {"position_error_mm", 1e3 * PositionError(X_true, X_nominal)},
        {"orientation_error_deg", OrientationError(X_true, X_nominal) * 180 / M_PI}}},
      {"cameras",
       {{"depth",
         {{"intrinsics", ToJson(sim.Intrinsics(SimCamera::kDepth))},
          {"true_pose", vsrrt::ToJson(sim.TrueCameraPose(SimCamera::kDepth))},
          {"reported_pose", vsrrt::ToJson(sim.ReportedCameraPose(SimCamera::kDepth))},
          {"z_near", sim.ClippingPlanes(SimCamera::kDepth).first},
          {"z_far", sim.ClippingPlanes(SimCamera::kDepth).second}}},
        {"wrist",
         {{"intrinsics", ToJson(sim.Intrinsics(SimCamera::kWrist))},
          {"link", scene.wrist_camera.link},
          {"true_pose", vsrrt::ToJson(sim.TrueCameraPose(SimCamera::kWrist))}}}}},
      {"joint_positions_rad", joints},
      {"kinematic_error", vsrrt::ToJson(scene.robot.kinematic_error)},
      {"collisions", sim.collision_monitor().num_contacts()},
  };
}

void WriteImages(const std::string& dir, const SceneImages& images) {
  for (const auto& [name, image] : images.rgb) WritePng(dir + "/" + name, image);
  for (const auto& [name, image] : images.u16) WritePng(dir + "/" + name, image);
}

}  // namespace vsrrt::app
