// The ROS layer's figures (docs/BENCHMARKS.md, "ROS 1 layer"), each against a roscore of its own:
//   mission: vsrrt run vs vsrrt ros-sim + vsrrt ros-mission on the same seeds: wall time and its ratio
//            (from ros-sim's start to ros-mission's exit, and of ros-mission alone), the two nodes started
//            together as the launch file starts them (--launch together) or ros-sim first, ros-mission once
//            it serves (--launch sim-first: "alone" is then the mission against a robot already serving),
//            the servo's image rate and commands per image, CPU of each node;
//   latency: cloud in -> obstacles out through vsrrt ros-perception at 640x480 (the simulator's cloud,
//            timed from its arrival at this program to the obstacles' arrival), CPU of each node.
// Usage: ros_bench [--seeds 0,1,2] [--latency-seconds 20] [--real-time-factor 1] [--launch together] [--out DIR]
//   (prints Markdown tables; --real-time-factor is ros-sim's _real_time_factor in the mission runs)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "ros/test/ros_harness.h"
#include "vsrrt/common/statistics.h"

namespace vsrrt::ros1::test {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

void Mission(const RosMaster& master, const std::vector<std::string>& seeds, const std::string& real_time_factor,
             bool sim_first, const std::string& out) {
  fmt::print("| seed | status in process / over ROS | wall in process [s] | wall over ROS [s] | ratio | wall of "
             "ros-mission alone [s] | its ratio | servo images used / commands | servo rate [Hz] | CPU vsrrt run | "
             "CPU ros-sim | CPU ros-mission |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& seed : seeds) {
    const std::string dir = out + "/mission_seed" + seed;
    const auto t0 = Clock::now();
    ChildProcess run(Vsrrt({"run", "--seed", seed, "--out", dir + "/in_process", "--quiet", "--no-report"}), {},
                     dir + "/run.log");
    run.Wait(1e6);
    const double in_wall = Seconds(t0, Clock::now());
    const auto t1 = Clock::now();
    const std::vector<std::string> sim_args = {"--seed", seed, "--quiet", "_real_time_factor:=" + real_time_factor};
    std::unique_ptr<ChildProcess> sim;
    if (sim_first) {
      sim = StartSimulator(master, sim_args, dir + "/ros_sim.log");
    } else {  // as roslaunch does: /use_sim_time set, then both at once, the mission waits for the robot's topics
      ros::param::set("/use_sim_time", true);
      std::vector<std::string> argv = {"ros-sim"};
      argv.insert(argv.end(), sim_args.begin(), sim_args.end());
      sim = std::make_unique<ChildProcess>(Vsrrt(argv), master.env(), dir + "/ros_sim.log");
    }
    const auto t2 = Clock::now();
    ChildProcess mission(Vsrrt({"ros-mission", "--seed", seed, "--out", dir + "/ros", "--quiet", "--no-report"}),
                         master.env(), dir + "/ros_mission.log");
    mission.Wait(1e6);
    const double ros_wall = Seconds(t1, Clock::now()), mission_wall = Seconds(t2, Clock::now());
    sim->Stop();
    const nlohmann::json in = ReadJson(dir + "/in_process/run.json"), ros = ReadJson(dir + "/ros/run.json");
    const nlohmann::json& r = ros["ros"];
    fmt::print("| {} | {} / {} | {:.1f} | {:.1f} | {:.2f} | {:.1f} | {:.2f} | {} / {} | {:.1f} | {:.0f} % | {:.0f} % | "
               "{:.0f} % |\n",
               seed, in["status"].get<std::string>(), ros["status"].get<std::string>(), in_wall, ros_wall,
               ros_wall / in_wall, mission_wall, mission_wall / in_wall,
               r.value("wrist_images_used", 0), r.value("servo_commands_sent", 0), r.value("servo_image_rate_hz", 0.0),
               100 * run.cpu_seconds() / in_wall, 100 * sim->cpu_seconds() / ros_wall,
               100 * mission.cpu_seconds() / mission_wall);
    std::fflush(stdout);
  }
}

void Latency(const RosMaster& master, double seconds, const std::string& out) {
  const std::string dir = out + "/latency";
  const auto sim = StartSimulator(master, {"--seed", "0", "--quiet"}, dir + "/ros_sim.log");
  ChildProcess perception(Vsrrt({"ros-perception"}), master.env(), dir + "/ros_perception.log");
  std::mutex mutex;
  std::map<ros::Time, Clock::time_point> arrived;
  std::vector<double> latency_ms;
  int clouds = 0;
  ros::NodeHandle node;
  const auto hints = ros::TransportHints().tcpNoDelay();
  ros::Subscriber cloud_sub = node.subscribe<sensor_msgs::PointCloud2>(
      "/camera/depth_registered/points", 5,
      [&](const sensor_msgs::PointCloud2ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        arrived[m->header.stamp] = Clock::now();
        ++clouds;
      },
      ros::VoidConstPtr(), hints);
  ros::Subscriber obstacles_sub = node.subscribe<visualization_msgs::MarkerArray>(
      "/vsrrt/perception/obstacles", 5,
      [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(mutex);
        if (m->markers.empty()) return;
        const auto it = arrived.find(m->markers.front().header.stamp);
        if (it != arrived.end()) latency_ms.push_back(1e3 * Seconds(it->second, now));
      },
      ros::VoidConstPtr(), hints);
  WaitFor([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !latency_ms.empty();
  }, 120);
  const auto t0 = Clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex);
    latency_ms.clear();
    clouds = 0;
  }
  WaitFor([] { return false; }, seconds);
  const double wall = Seconds(t0, Clock::now());
  std::lock_guard<std::mutex> lock(mutex);
  const std::size_t n = latency_ms.size();
  const int cloud_count = clouds;
  const std::vector<double> samples = latency_ms;
  perception.Stop();
  sim->Stop();
  if (samples.empty()) {
    fmt::print("no obstacles came from vsrrt ros-perception: see {}/ros_perception.log\n", dir);
    return;
  }
  fmt::print("\n| cloud in -> obstacles out, 640x480 | clouds | segmented | median [ms] | p95 [ms] | max [ms] |\n");
  fmt::print("|---|---|---|---|---|---|\n");
  fmt::print("| vsrrt ros-perception over {:.0f} s | {} ({:.1f} Hz) | {} | {:.1f} | {:.1f} | {:.1f} |\n", wall, cloud_count,
             cloud_count / wall, n, Median(samples), Quantile(samples, 0.95), Quantile(samples, 1.0));
  fmt::print("\nCPU over the whole latency run (including start-up): ros-sim {:.2f} s, ros-perception {:.2f} s\n",
             sim->cpu_seconds(), perception.cpu_seconds());
}

}  // namespace
}  // namespace vsrrt::ros1::test

int main(int argc, char** argv) {
  std::vector<std::string> seeds = {"0", "1", "2"};
  double latency_seconds = 20;
  std::string out = "ros_bench_out", real_time_factor = "1";
  bool sim_first = false;
  constexpr const char* kUsage =
      "Usage: ros_bench [--seeds 0,1,2] [--latency-seconds 20] [--real-time-factor 1] [--launch together] [--out DIR]\n"
      "  Starts its own roscore, measures cloud -> obstacles latency over ROS for --latency-seconds (0 skips it),\n"
      "  then runs each seed in process and over ROS (ros-sim at --real-time-factor) and prints Markdown tables.\n"
      "  --launch together: ros-sim and ros-mission started at once, as the launch file starts them (default);\n"
      "  --launch sim-first: ros-mission started once ros-sim serves (a robot already running).\n";
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      fmt::print("{}", kUsage);
      return 0;
    }
    if (i + 1 >= argc) {
      fmt::print(stderr, "ros_bench: {} needs a value\n{}", flag, kUsage);
      return 2;
    }
    const std::string value = argv[i + 1];
    if (flag == "--seeds") {
      seeds.clear();
      for (std::size_t a = 0, b; a <= value.size(); a = b + 1) {
        b = std::min(value.find(',', a), value.size());
        seeds.push_back(value.substr(a, b - a));
      }
    } else if (flag == "--latency-seconds") {
      latency_seconds = std::stod(value);
    } else if (flag == "--real-time-factor") {
      real_time_factor = value;
    } else if (flag == "--launch") {
      if (value != "together" && value != "sim-first") {
        fmt::print(stderr, "ros_bench: --launch: '{}' is not together or sim-first\n{}", value, kUsage);
        return 2;
      }
      sim_first = value == "sim-first";
    } else if (flag == "--out") {
      out = value;
    } else {
      fmt::print(stderr, "ros_bench: unknown option {}\n{}", flag, kUsage);
      return 2;
    }
  }
  // One roscore for every measurement (the nodes come and go), as on a robot.
  const vsrrt::ros1::test::RosMaster master(out + "/master");
  vsrrt::ros1::test::InitTestNode(master, "ros_bench");
  if (latency_seconds > 0) vsrrt::ros1::test::Latency(master, latency_seconds, out);
  fmt::print("\n");
  vsrrt::ros1::test::Mission(master, seeds, real_time_factor, sim_first, out);
  return 0;
}
