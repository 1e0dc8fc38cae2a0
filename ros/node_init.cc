#include "ros/node_init.h"

#include <chrono>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>

#include "vsrrt/common/error.h"

namespace vsrrt::ros1 {

void InitRosNode(const std::vector<std::string>& ros_args, const std::string& default_name, double master_timeout) {
  std::vector<std::string> args = {"vsrrt"};
  for (const std::string& a : ros_args) {
    if (a.find(":=") == std::string::npos)
      Throw("unknown argument '{}' (ROS arguments are name:=value, _param:=value, __name:=node)", a);
    args.push_back(a);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  int argc = int(argv.size());
  ros::init(argc, argv.data(), default_name);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(master_timeout);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() >= deadline)
      Throw("no ROS master at {} within {} s (start roscore, or set ROS_MASTER_URI)", ros::master::getURI(), master_timeout);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  // Started here, not by the first NodeHandle: else the last NodeHandle going out of scope (a
  // temporary one reading parameters) shuts the node down and the next one starts it again (~0.2 s).
  ros::start();
}

void LogToRos(LogLevel level, const std::string& message) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  static ros::Publisher rosout = ros::NodeHandle().advertise<rosgraph_msgs::Log>("/rosout", 100);
  rosgraph_msgs::Log msg;
  msg.header.stamp = ros::Time::now();
  msg.level = level == LogLevel::kError ? rosgraph_msgs::Log::ERROR : rosgraph_msgs::Log::WARN;
  msg.name = ros::this_node::getName();
  msg.msg = message;
  ros::this_node::getAdvertisedTopics(msg.topics);
  rosout.publish(msg);
  fmt::print(stderr, "[{}] [{:.6f}]: {}\n", level == LogLevel::kError ? "ERROR" : " WARN", msg.header.stamp.toSec(),
             message);
}

}  // namespace vsrrt::ros1
