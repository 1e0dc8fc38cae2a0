#include "ros/node_init.h"

#include <chrono>
#include <thread>

#include <ros/ros.h>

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
}

}  // namespace vsrrt::ros1
