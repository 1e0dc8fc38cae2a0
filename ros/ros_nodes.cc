#include "ros/ros_nodes.h"

#include <fmt/format.h>
#include <ros/ros.h>

#include "ros/mission_node.h"
#include "ros/node_init.h"
#include "ros/perception_node.h"
#include "ros/sim_server.h"

namespace vsrrt::ros1 {

void ServeSimulator(const Scene& scene, const ServoSimulationParams& reference_params, const NodeStart& start,
                    bool quiet) {
  InitRosNode(start.ros_args, "vsrrt_sim", start.master_timeout);
  // First, before the scene loads: a node that starts now (the mission) reads it at its start and
  // follows /clock.
  if (!ros::param::has("/use_sim_time")) ros::param::set("/use_sim_time", true);
  const SimServerOptions options = SimServerOptions::FromParams(ros::NodeHandle("~"));
  Simulator sim(scene);
  SimServer server(sim, reference_params, options);
  if (!quiet)
    fmt::print(stderr, "vsrrt ros-sim: scene '{}' ({}) served as {} at {} (x{} real time)\n", scene.name, scene.source,
               ros::this_node::getName(), ros::master::getURI(), options.real_time_factor);
  server.Run();
  if (!quiet)
    fmt::print(stderr, "vsrrt ros-sim: stopped at {:.3f} s simulated; {} joint commands applied, {} rejected\n",
               sim.time(), server.commands_applied(), server.commands_rejected());
}

RosMissionRun RunMissionNode(std::shared_ptr<const RobotModel> nominal, const ArmTask& task, const MissionRobot& robot,
                             const MissionParams& params, bool real_robot, const NodeStart& start,
                             const MissionProgressCallback& display) {
  InitRosNode(start.ros_args, "vsrrt_mission", start.master_timeout);
  MissionNodeOptions options = MissionNodeOptions::FromParams(ros::NodeHandle("~"));
  options.robot.ground_truth = !real_robot;
  options.robot.goal_from_topic = real_robot;
  RosMissionRun run = RunMissionOverRos(std::move(nominal), task, robot, params, options, display);
  run.ros["real_robot"] = real_robot;
  run.ros["master_uri"] = ros::master::getURI();
  run.ros["node"] = ros::this_node::getName();
  return run;
}

void RunPerceptionNodeMain(std::shared_ptr<const RobotModel> model, const SegmentationParams& params,
                           const NodeStart& start) {
  InitRosNode(start.ros_args, "vsrrt_perception", start.master_timeout);
  RunPerceptionNode(std::move(model), params, PerceptionNodeOptions::FromParams(ros::NodeHandle("~")));
}

}  // namespace vsrrt::ros1
