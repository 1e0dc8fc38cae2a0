// vsrrt demo: the main job on the built-in default scene. Until the pipeline lands it shows the
// scene and the problem the pipeline solves: the open-loop error of the nominal model.
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "apps/vsrrt/sim_outputs.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt::app {
namespace {

// Joint positions (full model order) that put `chain`'s tip at X_goal, starting from `q_full`.
std::optional<VectorX> ReachGoal(const KinematicChain& chain, const Pose& X_goal, const VectorX& q_full) {
  const IkResult ik = SolveIk(chain, X_goal, chain.FromModelPositions(q_full));
  if (!ik.ok()) return std::nullopt;
  VectorX q = q_full;
  for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = ik.q[i];
  return q;
}

const int kRegistered = RegisterCommand({
    "demo",
    "Run the main job on the built-in default scene (scenes/tabletop.yaml) and write what it shows",
    1,
    [](CLI::App& sub) -> std::function<int()> {
      auto options = std::make_shared<SceneOptions>();
      AddSceneOptions(sub, options.get(), /*out_required=*/false);
      options->out = "out/demo";
      sub.footer(
          "Renders the scene (overview, pedestal RGB-D, wrist camera), then shows the problem visual\n"
          "servoing solves: the TRUE robot placed at the goal takes the reference image\n"
          "(wrist_goal.png); the nominal model's IK solution for the same goal puts the true hand off\n"
          "target (wrist_open_loop.png, errors in demo.json).");
      return [options] {
        const Scene scene = ResolveScene(*options);
        Simulator sim(scene);
        SceneImages images = RenderSceneImages(sim);
        const nlohmann::json truth = GroundTruthJson(sim);

        const KinematicChain nominal(sim.nominal_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
        const KinematicChain real(sim.true_robot(), scene.robot.arm_chain_base, scene.robot.arm_chain_tip);
        const VectorX q0 = sim.JointPositions();
        nlohmann::json demo = {{"scene", scene.name}, {"target", scene.target},
                               {"goal_camera_pose", ToJson(scene.goal_X_WC)}};
        int code = kExitOk;
        // Calibration phase: the true robot at the goal takes the reference image.
        const auto q_true_goal = ReachGoal(real, scene.goal_X_WC, q0);
        const auto q_nominal_goal = ReachGoal(nominal, scene.goal_X_WC, q0);
        if (!q_true_goal || !q_nominal_goal) {
          demo["status"] = "goal unreachable";
          code = kExitFailure;
        } else {
          sim.SetJointPositions(*q_true_goal);
          sim.Step(10);
          images.rgb["wrist_goal.png"] = sim.RenderRgb(SimCamera::kWrist);
          const Pose X_reference = sim.TrueEndEffectorPose();
          // Open loop: command the nominal solution, let the servo settle, look again.
          sim.SetJointPositions(q0);
          const SettleResult settle = sim.SettleAt(*q_nominal_goal, 5.0);
          images.rgb["wrist_open_loop.png"] = sim.RenderRgb(SimCamera::kWrist);
          const Pose X_reached = sim.TrueEndEffectorPose();
          demo["status"] = "ok";
          demo["reference_pose_error_mm"] = 1e3 * PositionError(X_reference, scene.goal_X_WC);
          demo["open_loop_position_error_mm"] = 1e3 * PositionError(X_reached, scene.goal_X_WC);
          demo["open_loop_orientation_error_deg"] = OrientationError(X_reached, scene.goal_X_WC) * 180 / M_PI;
          demo["settled"] = settle.settled;
          demo["settle_time_s"] = settle.elapsed;
          demo["tracking_error_rad"] = settle.max_error;
          demo["note"] = "teleports, no path planning yet: the pipeline issue adds sense -> plan -> servo";
        }
        MakeDirectories(options->out);
        WriteImages(options->out, images);
        WriteJson(options->out + "/ground_truth.json", truth);
        WriteJson(options->out + "/demo.json", demo);
        fmt::print("demo: scene '{}' rendered with the {} backend -> {}\n", scene.name, sim.gl_backend(), options->out);
        if (code == kExitOk)
          fmt::print("  open loop: the nominal model's goal solution leaves the true wrist camera {:.1f} mm and "
                     "{:.2f} deg off the goal\n  (see wrist_goal.png vs wrist_open_loop.png)\n",
                     demo["open_loop_position_error_mm"].get<double>(),
                     demo["open_loop_orientation_error_deg"].get<double>());
        else
          fmt::print("  the goal is not reachable: {}\n", demo["status"].get<std::string>());
        return code;
      };
    },
});

}  // namespace
}  // namespace vsrrt::app
