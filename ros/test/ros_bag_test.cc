// A rosbag recorded from vsrrt ros-sim (cloud, images, joint states, tf) replays, with the simulator gone,
// into vsrrt ros-perception, and every cloud gives the same obstacles as in-process perception on the
// same frame (the bag's cloud, its tf pose and joints through the library, no ROS in between).
#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "ros/ros_conversions.h"
#include "ros/test/ros_harness.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/pipeline/perception_simulation.h"
#include "vsrrt/pipeline/robot_config.h"
#include "vsrrt/robot/robot_description.h"

namespace vsrrt::ros1::test {
namespace {

const char* kCloud = "/camera/depth_registered/points";

// The obstacles in-process perception finds in every cloud of the bag, by the cloud's stamp.
std::map<ros::Time, std::vector<Obstacle>> ObstaclesOfBag(const std::string& path) {
  const RobotConfig robot = LoadRobotConfig(DefaultRobotConfigPath());
  const MissionParams params = MissionParams::FromYaml(robot.mission, robot.file + ": mission");
  const RobotModel model = LoadRobotModel(RobotBaseScene(robot).robot.Source());
  Segmenter segmenter(params.segmentation);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  // The arm is at rest while recording (nobody commands it): every cloud is segmented with the bag's tf
  // and its first joint state (on replay a joint state may overtake the bigger cloud it followed).
  std::optional<Pose> X_WC;
  std::optional<VectorX> q;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (const auto tf = m.instantiate<tf2_msgs::TFMessage>(); tf && !X_WC)
      for (const auto& t : tf->transforms) X_WC = FromTransformMsg(t.transform, "bag tf");
    if (const auto js = m.instantiate<sensor_msgs::JointState>(); js && !q)
      q = JointPositionsFromState(*js, model.movable_joint_names(), "bag joint states");
  }
  std::map<ros::Time, std::vector<Obstacle>> out;
  if (!X_WC || !q) return out;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    if (const auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
      PedestalFrame frame = ToPedestalFrame(*cloud, CameraIntrinsics{}, *X_WC, *q, "bag cloud");
      const PerceptionSimulationResult r = SegmentPedestalFrame(std::move(frame), segmenter, model);
      EXPECT_TRUE(r.segmentation.ok()) << r.segmentation.message;
      out[cloud->header.stamp] = r.segmentation.obstacles;
    }
  }
  return out;
}

TEST(RosBag, RecordedFromTheSimulatorReplaysIntoTheSameObstaclesAsInProcessPerception) {
  const std::string dir = ScratchDir("bag");
  const std::string bag = dir + "/sim.bag";
  RosMaster master(dir);
  InitTestNode(master, "bag_test");
  ros::NodeHandle node;
  {
    // Record a few frames of the simulator (seed 3) with rosbag's recorder, stopped by Ctrl-C as a user does.
    const auto sim = StartSimulator(master, {"--seed", "3", "--quiet"}, dir + "/ros_sim.log");
    ChildProcess record({VSRRT_ROSBAG_RECORD, "-O", bag, kCloud, "/robot/joint_states", "/tf_static",
                         "/cameras/left_hand_camera/image", "/cameras/left_hand_camera/camera_info"},
                        master.env(), dir + "/record.log");
    std::atomic<int> clouds{0};
    ros::Subscriber counter = node.subscribe<sensor_msgs::PointCloud2>(
        kCloud, 1, [&](const sensor_msgs::PointCloud2ConstPtr&) { ++clouds; });
    ASSERT_TRUE(WaitFor([&] { return clouds >= 10; }, 120)) << sim->Log();
    EXPECT_EQ(record.Stop(), 0) << record.Log();
    ASSERT_TRUE(std::filesystem::exists(bag)) << record.Log();
  }
  const auto expected = ObstaclesOfBag(bag);
  ASSERT_GE(expected.size(), 2u) << "the bag holds too few clouds, or no tf or joint state";

  // Replay with the simulator gone (and its /use_sim_time with it) into the perception node.
  ros::param::del("/use_sim_time");
  std::mutex mutex;
  std::map<ros::Time, visualization_msgs::MarkerArray> received;
  ros::Subscriber obstacles = node.subscribe<visualization_msgs::MarkerArray>(
      "/vsrrt/perception/obstacles", 10, [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!m->markers.empty()) received[m->markers.front().header.stamp] = *m;
      });
  ChildProcess perception(Vsrrt({"ros-perception"}), master.env(), dir + "/ros_perception.log");
  ASSERT_TRUE(WaitFor([&] { return HasSubscriber(kCloud, "/vsrrt_perception"); }, 60)) << perception.Log();
  ChildProcess play({VSRRT_ROSBAG_PLAY, "-d", "1", bag}, master.env(), dir + "/play.log");
  ASSERT_TRUE(play.Wait(120)) << play.Log();
  const auto count = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return received.size();
  };
  WaitFor([&] { return count() >= expected.size(); }, 5);  // a cloud played before the link was up is not seen
  ASSERT_GE(count(), 1u) << perception.Log();

  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [stamp, markers] : received) {
    const auto it = expected.find(stamp);
    ASSERT_NE(it, expected.end()) << "obstacles for a cloud the bag does not hold, stamp " << stamp;
    const std::vector<Obstacle>& in_process = it->second;
    ASSERT_EQ(markers.markers.size(), in_process.size() + 1) << "DELETEALL + one CUBE per obstacle";
    for (std::size_t i = 0; i < in_process.size(); ++i) {
      const visualization_msgs::Marker& m = markers.markers[i + 1];
      EXPECT_EQ(m.text, in_process[i].name);
      EXPECT_TRUE(FromPoseMsg(m.pose, "marker").isApprox(in_process[i].X_FB, 1e-9)) << in_process[i].name;
      EXPECT_NEAR(m.scale.x, in_process[i].size.x(), 1e-9);
      EXPECT_NEAR(m.scale.y, in_process[i].size.y(), 1e-9);
      EXPECT_NEAR(m.scale.z, in_process[i].size.z(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace vsrrt::ros1::test
