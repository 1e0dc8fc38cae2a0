#include "ros/mission_node.h"

#include <chrono>

#include <ros/ros.h>
#include <vsrrt_msgs/MissionStatus.h>

#include "ros/ros_conversions.h"
#include "ros/ros_params.h"
#include "vsrrt/common/elapsed.h"
#include "vsrrt/common/error.h"
#include "vsrrt/pipeline/path_drawing.h"

namespace vsrrt::ros1 {
namespace {

using WallClock = std::chrono::steady_clock;

// Publishes the status and the markers as the mission goes.
class MissionPublisher {
 public:
  MissionPublisher(const MissionNodeOptions& options, const RobotModel& model, const ArmTask& task,
                   double path_rate_hz)
      : options_(options), model_(model), task_(task), path_rate_hz_(path_rate_hz) {
    status_pub_ = node_.advertise<vsrrt_msgs::MissionStatus>(options.status_topic, 100, /*latch=*/true);
    markers_pub_ = node_.advertise<visualization_msgs::MarkerArray>(options.markers_topic, 2, /*latch=*/true);
  }

  void Status(const std::string& stage, const std::string& state, const std::string& status,
              const std::string& message, double elapsed, int iteration = 0, double error_px = 0) {
    vsrrt_msgs::MissionStatus msg;
    msg.header.stamp = ros::Time::now();
    msg.stage = stage;
    msg.state = state;
    msg.status = status;
    msg.message = message;
    msg.servo_iteration = iteration;
    msg.servo_error_px = error_px;
    msg.elapsed = elapsed;
    status_pub_.publish(msg);
  }

  void operator()(const MissionProgress& p) {
    const std::string stage = to_string(p.stage);
    const std::string status = p.result && p.result->failed_stage ? p.result->status : "running";
    if (p.servo) {
      Status(stage, "image", status, "", p.elapsed_s, p.servo->iteration, p.servo->mean_error_px);
      return;
    }
    Status(stage, p.stage_done ? (p.ok ? "ok" : "failed") : "started", status, p.message, p.elapsed_s);
    if (!p.stage_done || !p.ok || !p.result) return;
    if (p.stage == MissionStage::kPerception && p.result->perception) {
      obstacles_ = p.result->perception->segmentation.obstacles;
      PublishMarkers({});
    }
    if (p.stage == MissionStage::kPlanning)
      PublishMarkers(PlannedTipPath(model_, task_.camera_link, p.result->trajectory, path_rate_hz_));
  }

 private:
  void PublishMarkers(const std::vector<Vector3>& path) {
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = options_.robot.world_frame;
    visualization_msgs::MarkerArray markers = ObstacleMarkers(obstacles_, header);
    if (!path.empty()) markers.markers.push_back(PathMarker(path, header));
    markers_pub_.publish(markers);
  }

  const MissionNodeOptions& options_;
  const RobotModel& model_;
  const ArmTask& task_;
  double path_rate_hz_;
  ros::NodeHandle node_;
  ros::Publisher status_pub_, markers_pub_;
  std::vector<Obstacle> obstacles_;
};

}  // namespace

MissionNodeOptions MissionNodeOptions::FromParams(const ros::NodeHandle& private_node) {
  MissionNodeOptions o;
  o.robot = TopicRobotOptions::FromParams(private_node);
  ReadParam(private_node, "status_topic", &o.status_topic);
  ReadParam(private_node, "markers_topic", &o.markers_topic);
  return o;
}

RosMissionRun RunMissionOverRos(std::shared_ptr<const RobotModel> nominal, const ArmTask& task,
                                const MissionRobot& robot, const MissionParams& params,
                                const MissionNodeOptions& options, const MissionProgressCallback& display) {
  params.Validate();
  const auto t0 = WallClock::now();
  TopicRobot topics(nominal, task, options.robot);
  MissionPublisher publisher(options, *nominal, topics.task(), params.timing.control_rate_hz);
  publisher.Status("", "waiting", "running", "waiting for the topics", 0);
  const std::string missing = topics.WaitForTopics();
  const double waited = SecondsSince(t0);
  RosMissionRun run;
  if (!missing.empty()) {
    run.result.status = std::string(kWaitingForTopics) + ": " + missing;
    run.result.ground_truth = false;  // nothing was scored
    run.result.wall_time_s = waited;
  } else {
    run.result = RunMission(topics, robot, params, [&](const MissionProgress& p) {
      publisher(p);
      if (display) display(p);
    });
  }
  publisher.Status("", "done", run.result.status, run.result.success ? "the mission succeeded" : run.result.status,
                   SecondsSince(t0));
  run.ros = topics.StatsJson();
  run.ros["wait_for_topics_s"] = waited;
  return run;
}

}  // namespace vsrrt::ros1
