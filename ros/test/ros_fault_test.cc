// Faults over ROS, each against a roscore of the test's own: a silent camera ends in waiting_for_topics;
// images that stop mid-servo end in camera_lost with the arm held; a mission killed mid-trajectory leaves
// the simulated arm at its last command; a malformed JointCommand is rejected with a ROS error and not
// applied.
#include <cmath>
#include <filesystem>
#include <atomic>
#include <mutex>
#include <string>

#include <baxter_core_msgs/JointCommand.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <vsrrt_msgs/MissionStatus.h>

#include "ros/test/ros_harness.h"

namespace vsrrt::ros1::test {
namespace {

// The latest message of a topic, and how many came.
template <typename Msg>
class Latest {
 public:
  explicit Latest(const std::string& topic) {
    ros::NodeHandle node;
    sub_ = node.subscribe<Msg>(topic, 100, [this](const boost::shared_ptr<const Msg>& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = m;
      ++count_;
      if (on_message_) on_message_(*m);
    });
  }
  boost::shared_ptr<const Msg> get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  int count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  void OnMessage(std::function<void(const Msg&)> f) {
    std::lock_guard<std::mutex> lock(mutex_);
    on_message_ = std::move(f);
  }

 private:
  mutable std::mutex mutex_;
  boost::shared_ptr<const Msg> latest_;
  int count_ = 0;
  std::function<void(const Msg&)> on_message_;
  ros::Subscriber sub_;
};

// The largest joint change between two joint states of the same joints [rad].
double MaxChange(const sensor_msgs::JointState& a, const sensor_msgs::JointState& b) {
  double change = 0;
  for (std::size_t i = 0; i < a.position.size() && i < b.position.size(); ++i)
    change = std::max(change, std::abs(a.position[i] - b.position[i]));
  return change;
}

// Waits until the joint states' stamp (simulated time) passed `t` [s]; returns that joint state.
sensor_msgs::JointState JointStateAfter(const Latest<sensor_msgs::JointState>& joints, double t) {
  EXPECT_TRUE(WaitFor([&] { return joints.get() && joints.get()->header.stamp.toSec() >= t; }, 60))
      << "no joint state after t = " << t;
  return *joints.get();
}

double Position(const sensor_msgs::JointState& js, const std::string& name) {
  for (std::size_t i = 0; i < js.name.size(); ++i)
    if (js.name[i] == name) return js.position[i];
  ADD_FAILURE() << "no joint " << name;
  return NAN;
}

TEST(RosFaults, BadParametersAndArgumentsExit2NamingThemWithNothingWritten) {
  const std::string dir = ScratchDir("fault_bad_parameter");
  RosMaster master(dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"_camera_timeout:=-1", "~camera_timeout = -1 must be > 0"},
      {"_topic_timeout:=soon", "topic_timeout has the wrong type"},
      {"camera_timeout", "unknown argument 'camera_timeout'"}};
  for (const auto& [argument, message] : cases) {
    ChildProcess mission(Vsrrt({"ros-mission", "--seed", "0", "--out", dir + "/ros", argument}), master.env(),
                         dir + "/ros_mission.log");
    const std::optional<int> code = mission.Wait(120);
    ASSERT_TRUE(code) << argument;
    EXPECT_EQ(*code, 2) << argument << ": " << mission.Log();
    EXPECT_NE(mission.Log().find(message), std::string::npos) << argument << ": " << mission.Log();
    EXPECT_FALSE(std::filesystem::exists(dir + "/ros/run.json")) << argument;
  }
}

TEST(RosFaults, SimulatorPublishesClockAtClockRateAndABadRateExits2) {
  const std::string dir = ScratchDir("fault_clock_rate");
  RosMaster master(dir);
  ChildProcess bad(Vsrrt({"ros-sim", "--seed", "0", "_clock_rate:=0"}), master.env(), dir + "/ros_sim_bad.log");
  const std::optional<int> code = bad.Wait(120);
  ASSERT_TRUE(code);
  EXPECT_EQ(*code, 2) << bad.Log();
  EXPECT_NE(bad.Log().find("~clock_rate = 0 must be > 0"), std::string::npos) << bad.Log();

  InitTestNode(master, "fault_test");
  const auto sim = StartSimulator(master, {"--seed", "0", "--quiet", "_clock_rate:=50"}, dir + "/ros_sim.log");
  std::mutex mutex;
  std::vector<double> stamps;
  Latest<rosgraph_msgs::Clock> clock("/clock");
  clock.OnMessage([&](const rosgraph_msgs::Clock& m) {
    std::lock_guard<std::mutex> lock(mutex);
    stamps.push_back(m.clock.toSec());
  });
  ASSERT_TRUE(WaitFor([&] { return clock.count() >= 30; }, 60)) << sim->Log();
  std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t i = 1; i < stamps.size(); ++i)
    EXPECT_NEAR(stamps[i] - stamps[i - 1], 0.02, 1e-6) << "between /clock messages " << i - 1 << " and " << i;
}

TEST(RosFaults, NoCameraMessagesEndInWaitingForTopics) {
  const std::string dir = ScratchDir("fault_no_camera");
  RosMaster master(dir);
  InitTestNode(master, "fault_test");
  // The simulator's wrist images go elsewhere: the mission's camera topic stays silent.
  const auto sim = StartSimulator(master, {"--seed", "0", "--quiet", "/cameras/left_hand_camera/image:=/elsewhere/image"}, dir + "/ros_sim.log");
  ChildProcess mission(Vsrrt({"ros-mission", "--seed", "0", "--out", dir + "/ros", "--quiet", "_topic_timeout:=2"}),
                       master.env(), dir + "/ros_mission.log");
  const std::optional<int> code = mission.Wait(120);
  ASSERT_TRUE(code) << "the mission hung";
  EXPECT_EQ(*code, 1) << mission.Log();
  const nlohmann::json run = ReadJson(dir + "/ros/run.json");
  const std::string status = run["status"];
  EXPECT_EQ(status.rfind("waiting_for_topics: ", 0), 0u) << status;
  EXPECT_NE(status.find("/cameras/left_hand_camera/image"), std::string::npos) << status;
}

TEST(RosFaults, ImagesStopMidServoTheArmHoldsAndTheStatusSaysCameraLost) {
  const std::string dir = ScratchDir("fault_camera_lost");
  RosMaster master(dir);
  InitTestNode(master, "fault_test");
  // The wrist images pass through this test, which stops passing them at the servo's third image.
  const auto sim = StartSimulator(master, {"--seed", "1", "--quiet", "/cameras/left_hand_camera/image:=/relay/image"}, dir + "/ros_sim.log");
  ros::NodeHandle node;
  ros::Publisher relay = node.advertise<sensor_msgs::Image>("/cameras/left_hand_camera/image", 2);
  std::atomic<bool> passing{true};
  Latest<sensor_msgs::Image> images("/relay/image");
  images.OnMessage([&](const sensor_msgs::Image& m) {
    if (passing) relay.publish(m);
  });
  Latest<sensor_msgs::JointState> joints("/robot/joint_states");
  std::mutex mutex;
  std::optional<sensor_msgs::JointState> at_cut;
  Latest<vsrrt_msgs::MissionStatus> status("/vsrrt/mission/status");
  status.OnMessage([&](const vsrrt_msgs::MissionStatus& s) {
    if (s.stage == "servo" && s.servo_iteration >= 3 && passing.exchange(false)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (joints.get()) at_cut = *joints.get();
    }
  });
  ChildProcess mission(Vsrrt({"ros-mission", "--seed", "1", "--out", dir + "/ros", "--quiet", "--no-report"}),
                       master.env(), dir + "/ros_mission.log");
  const std::optional<int> code = mission.Wait(600);
  ASSERT_TRUE(code) << "the mission hung";
  EXPECT_EQ(*code, 1) << mission.Log();
  const nlohmann::json run = ReadJson(dir + "/ros/run.json");
  EXPECT_NE(run["status"].get<std::string>().find("camera_lost"), std::string::npos) << run["status"];
  ASSERT_FALSE(passing) << "the servo never got its third image";
  // After the mission gave up, the arm stays where it is.
  const sensor_msgs::JointState end = *joints.get();
  const sensor_msgs::JointState later = JointStateAfter(joints, end.header.stamp.toSec() + 1.0);
  EXPECT_LT(MaxChange(end, later), 1e-3);
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_TRUE(at_cut);
  // One servo step at most after the cut (the command of the image in flight), no drift.
  EXPECT_LT(MaxChange(*at_cut, later), 0.05);
}

TEST(RosFaults, MissionKilledMidTrajectoryTheArmHoldsItsLastCommand) {
  const std::string dir = ScratchDir("fault_mission_killed");
  RosMaster master(dir);
  InitTestNode(master, "fault_test");
  const auto sim = StartSimulator(master, {"--seed", "2", "--quiet"}, dir + "/ros_sim.log");
  Latest<sensor_msgs::JointState> joints("/robot/joint_states");
  Latest<baxter_core_msgs::JointCommand> commands("/robot/limb/left/joint_command");
  Latest<vsrrt_msgs::MissionStatus> status("/vsrrt/mission/status");
  ChildProcess mission(Vsrrt({"ros-mission", "--seed", "2", "--out", dir + "/ros", "--quiet", "--no-report"}),
                       master.env(), dir + "/ros_mission.log");
  ASSERT_TRUE(WaitFor([&] { return status.get() && status.get()->stage == "execution"; }, 300)) << mission.Log();
  const int before = commands.count();
  ASSERT_TRUE(WaitFor([&] { return commands.count() >= before + 20; }, 60)) << "no trajectory streamed";
  mission.Kill();
  ASSERT_TRUE(commands.get());
  const baxter_core_msgs::JointCommand last = *commands.get();
  const sensor_msgs::JointState killed = *joints.get();
  // A second of simulated time to get there, then it stays.
  const sensor_msgs::JointState settled = JointStateAfter(joints, killed.header.stamp.toSec() + 1.0);
  const sensor_msgs::JointState later = JointStateAfter(joints, settled.header.stamp.toSec() + 1.0);
  EXPECT_LT(MaxChange(settled, later), 1e-3);
  for (std::size_t i = 0; i < last.names.size(); ++i)
    EXPECT_NEAR(Position(later, last.names[i]), last.command[i], 1e-2) << last.names[i];
}

TEST(RosFaults, MalformedJointCommandIsRejectedWithARosErrorAndNotApplied) {
  const std::string dir = ScratchDir("fault_malformed_command");
  RosMaster master(dir);
  InitTestNode(master, "fault_test");
  Latest<rosgraph_msgs::Log> log("/rosout_agg");
  const auto sim = StartSimulator(master, {"--seed", "0"}, dir + "/ros_sim.log");
  Latest<sensor_msgs::JointState> joints("/robot/joint_states");
  ros::NodeHandle node;
  ros::Publisher pub = node.advertise<baxter_core_msgs::JointCommand>("/robot/limb/left/joint_command", 10);
  ASSERT_TRUE(WaitFor([&] { return pub.getNumSubscribers() > 0 && joints.get(); }, 60)) << sim->Log();
  const sensor_msgs::JointState start = *joints.get();
  const double s0 = Position(start, "left_s0");

  std::mutex mutex;
  std::vector<std::string> errors;
  log.OnMessage([&](const rosgraph_msgs::Log& m) {
    std::lock_guard<std::mutex> lock(mutex);
    if (m.level == rosgraph_msgs::Log::ERROR && m.msg.find("rejected") != std::string::npos) errors.push_back(m.msg);
  });
  const auto command = [](std::vector<std::string> names, std::vector<double> q) {
    baxter_core_msgs::JointCommand c;
    c.mode = baxter_core_msgs::JointCommand::POSITION_MODE;
    c.names = std::move(names);
    c.command = std::move(q);
    return c;
  };
  pub.publish(command({"left_s0", "no_such_joint"}, {s0 + 0.2, 0}));  // unknown name
  pub.publish(command({"left_s0", "left_s1"}, {s0 + 0.2}));           // wrong length
  pub.publish(command({"left_s0"}, {std::nan("")}));                  // NaN
  ASSERT_TRUE(WaitFor([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return errors.size() >= 3;
  }, 30)) << sim->Log();
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_NE(errors[0].find("no_such_joint"), std::string::npos) << errors[0];
    EXPECT_NE(errors[1].find("2 names but 1 command values"), std::string::npos) << errors[1];
    EXPECT_NE(errors[2].find("not finite"), std::string::npos) << errors[2];
  }
  const sensor_msgs::JointState after = JointStateAfter(joints, joints.get()->header.stamp.toSec() + 0.5);
  EXPECT_LT(MaxChange(start, after), 1e-3) << "a rejected command moved the arm";
  // A well-formed command on the same topic is applied (the check above is not vacuous).
  pub.publish(command({"left_s0"}, {s0 + 0.2}));
  const sensor_msgs::JointState moved = JointStateAfter(joints, after.header.stamp.toSec() + 2.0);
  EXPECT_NEAR(Position(moved, "left_s0"), s0 + 0.2, 1e-2);
}

}  // namespace
}  // namespace vsrrt::ros1::test
