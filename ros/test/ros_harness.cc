#include "ros/test/ros_harness.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <ros/ros.h>

extern char** environ;

namespace vsrrt::ros1::test {
namespace {

using Clock = std::chrono::steady_clock;

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// A port the kernel had free on 127.0.0.1 a moment ago.
int FreeLoopbackPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0)
    throw std::runtime_error("no free loopback port");
  const int port = ntohs(addr.sin_port);
  close(fd);
  return port;
}

bool Accepts(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(port);
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  close(fd);
  return ok;
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const Environment& env, const std::string& log)
    : log_(log) {
  std::filesystem::create_directories(std::filesystem::path(log).parent_path());
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    for (const auto& [name, value] : env) setenv(name.c_str(), value.c_str(), 1);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (!code_) Stop(5);
}

bool ChildProcess::Reap(int options) {
  int status = 0;
  rusage usage{};
  if (wait4(pid_, &status, options, &usage) != pid_) return false;
  code_ = ExitCode(status);
  cpu_s_ = usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  return true;
}

std::optional<int> ChildProcess::Wait(double timeout) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
  while (!code_) {
    if (Reap(WNOHANG) || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return code_;
}

int ChildProcess::Stop(double timeout) {
  if (code_) return *code_;
  kill(pid_, SIGINT);
  if (Wait(timeout)) return *code_;
  return Kill();
}

int ChildProcess::Kill() {
  if (code_) return *code_;
  kill(pid_, SIGKILL);
  Reap(0);
  return *code_;
}

std::string ChildProcess::Log() const {
  std::ifstream in(log_);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RosMaster::RosMaster(const std::string& dir) {
  const int port = FreeLoopbackPort();
  uri_ = fmt::format("http://127.0.0.1:{}", port);
  env_ = {{"ROS_MASTER_URI", uri_},
          {"ROS_IP", "127.0.0.1"},
          {"ROS_HOME", dir + "/ros_home"},
          {"ROS_LOG_DIR", dir + "/ros_log"},
          {"ROS_PACKAGE_PATH", std::string(VSRRT_ROS_PACKAGES) + ":/usr/share"},
          {"ROSCONSOLE_STDOUT_LINE_BUFFERED", "1"}};
  // roscore forks rosmaster and rosout; SIGINT to roscore (by its pid) shuts both down.
  roscore_.emplace(std::vector<std::string>{VSRRT_ROSCORE, "-p", std::to_string(port)}, env_, dir + "/roscore.log");
  if (!WaitFor([&] { return Accepts(port); }, 30))
    throw std::runtime_error(fmt::format("roscore on port {} did not answer: {}", port, roscore_->Log()));
}

std::string ScratchDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::current_path() / "ros_test_out" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<std::string> Vsrrt(std::vector<std::string> args) {
  args.insert(args.begin(), VSRRT_PROGRAM);
  return args;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing");
  return nlohmann::json::parse(in);
}

void InitTestNode(const RosMaster& master, const std::string& name) {
  for (const auto& [key, value] : master.env()) setenv(key.c_str(), value.c_str(), 1);
  int argc = 1;
  char arg0[] = "vsrrt_test";
  char* argv[] = {arg0, nullptr};
  ros::init(argc, argv, name, ros::init_options::NoSigintHandler);
  static ros::AsyncSpinner spinner(1);
  spinner.start();
  std::atexit([] { ros::shutdown(); });
}

bool WaitFor(const std::function<bool()>& done, double timeout) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
  while (!done()) {
    if (Clock::now() >= deadline) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

namespace {

// Whether the master lists `node` among the publishers (0) or subscribers (1) of `topic`.
bool Registered(const std::string& topic, const std::string& node, int kind) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", request, response, payload, false)) return false;
  XmlRpc::XmlRpcValue& list = payload[kind];
  for (int i = 0; i < list.size(); ++i) {
    if (std::string(list[i][0]) != topic) continue;
    for (int j = 0; j < list[i][1].size(); ++j)
      if (std::string(list[i][1][j]) == node) return true;
  }
  return false;
}

}  // namespace

bool HasSubscriber(const std::string& topic, const std::string& node) { return Registered(topic, node, 1); }

std::unique_ptr<ChildProcess> StartSimulator(const RosMaster& master, std::vector<std::string> args,
                                             const std::string& log) {
  args.insert(args.begin(), "ros-sim");
  auto sim = std::make_unique<ChildProcess>(Vsrrt(args), master.env(), log);
  if (!WaitFor([&] { return Registered("/clock", "/vsrrt_sim", 0) || sim->Wait(0); }, 120) || sim->Wait(0))
    throw std::runtime_error("vsrrt ros-sim did not start serving: " + sim->Log());
  return sim;
}

std::string Capture(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command);
  char buffer[4096];
  while (std::size_t n = fread(buffer, 1, sizeof(buffer), pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

}  // namespace vsrrt::ros1::test
