#pragma once
// The ROS 1 layer's entry points, as the vsrrt subcommands call them (ros-sim, ros-mission,
// ros-perception). No ROS type appears here: the layer is compiled as C++17 (ROS 1's message headers
// need it), the program as C++20, and this header is what they share.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vsrrt/perception/segmentation_params.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt::ros1 {

/// How a node starts: its ROS arguments (name:=value, _param:=value, __name:=...) and how long [s] to
/// wait for the master.
struct NodeStart {
  std::vector<std::string> ros_args;
  double master_timeout = 10;
};

/// `vsrrt ros-sim`: builds the simulator of `scene`, serves it (SimServer, node "vsrrt_sim") until ROS
/// shuts down; `reference_params` say how the servo's reference is taken. Prints a line when it serves
/// and when it stops unless `quiet`.
/// @throws vsrrt::Error on a bad ROS argument or parameter, no master, or a goal out of reach.
void ServeSimulator(const Scene& scene, const ServoSimulationParams& reference_params, const NodeStart& start,
                    bool quiet);

/// What a mission over ROS did: the mission's result and the transport's record (run.json "ros").
struct RosMissionRun {
  MissionResult result;
  nlohmann::json ros;  ///< Counts, rates, the options, the master's URI, wait_for_topics_s.
};

/// `vsrrt ros-mission`: node "vsrrt_mission", the mission over the topics (RunMissionOverRos). With
/// `real_robot` the goal comes from the goal topic and there is no ground truth.
/// @throws vsrrt::Error on a bad ROS argument or parameter or no master.
RosMissionRun RunMissionNode(std::shared_ptr<const RobotModel> nominal, const ArmTask& task, const MissionRobot& robot,
                             const MissionParams& params, bool real_robot, const NodeStart& start,
                             const MissionProgressCallback& display = {});

/// `vsrrt ros-perception`: node "vsrrt_perception" (RunPerceptionNode) until ROS shuts down.
/// @throws vsrrt::Error on a bad ROS argument or parameter or no master.
void RunPerceptionNodeMain(std::shared_ptr<const RobotModel> model, const SegmentationParams& params,
                           const NodeStart& start);

}  // namespace vsrrt::ros1
