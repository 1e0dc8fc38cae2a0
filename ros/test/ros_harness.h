#pragma once
// Test helpers around a real ROS 1 master, in the spirit of MuJoCo's test/fixture.h: each test starts its
// own roscore on a free loopback port (RosMaster) and the vsrrt nodes as child processes (ChildProcess),
// and stops each by its pid. Nothing is expected to run beforehand; nothing outlives the test.

#include <sys/types.h>

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vsrrt::ros1::test {

/// Environment overrides for a child process (added to the test's own environment).
using Environment = std::map<std::string, std::string>;

/// A process the test started (fork + exec), in its own process group, stdout and stderr into `log`.
class ChildProcess {
 public:
  /// Starts argv[0] with argv; @throws std::runtime_error when fork fails.
  ChildProcess(const std::vector<std::string>& argv, const Environment& env, const std::string& log);
  /// Stop()s it when still running.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Its exit code once it has exited (128 + signal when killed), waiting at most `timeout` [s, wall].
  std::optional<int> Wait(double timeout);
  /// SIGINT (as Ctrl-C), then SIGKILL after `timeout` [s]; returns the exit code.
  int Stop(double timeout = 10);
  /// SIGKILL at once (a crash); returns the exit code.
  int Kill();
  /// What it wrote so far.
  std::string Log() const;
  /// CPU time [s] (user + system) it used, once it has exited (its own, not its children's).
  double cpu_seconds() const { return cpu_s_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> code_;
  double cpu_s_ = 0;
  std::string log_;

  // waitpid with its resource use; true once it has exited.
  bool Reap(int options);
};

/// A roscore of the test's own on a free 127.0.0.1 port, its logs under `dir`. Stopped by its pid.
class RosMaster {
 public:
  /// Starts roscore and waits (at most 30 s) until the master answers. @throws std::runtime_error.
  explicit RosMaster(const std::string& dir);
  const std::string& uri() const { return uri_; }
  /// ROS_MASTER_URI, ROS_IP, ROS_HOME, ROS_LOG_DIR and ROS_PACKAGE_PATH (the project's messages) for
  /// the nodes of this test.
  const Environment& env() const { return env_; }

 private:
  std::string uri_;
  Environment env_;
  std::optional<ChildProcess> roscore_;
};

/// A fresh, empty folder for test `name` (under the build tree).
std::string ScratchDir(const std::string& name);
/// The vsrrt program with `args`.
std::vector<std::string> Vsrrt(std::vector<std::string> args);
/// A file's JSON. @throws std::runtime_error when it is missing or not JSON.
nlohmann::json ReadJson(const std::string& path);
/// ros::init of the test process itself as node `name` on `master` (once per process: gtest_discover_tests
/// runs each test in its own), with a spinner thread; ros::shutdown at exit.
void InitTestNode(const RosMaster& master, const std::string& name);
/// Waits until `done()` or `timeout` [s, wall] passed, polling; returns done().
bool WaitFor(const std::function<bool()>& done, double timeout);
/// Whether the master lists `node` among the subscribers of `topic` (the test node must be initialized).
bool HasSubscriber(const std::string& topic, const std::string& node);
/// Starts `vsrrt ros-sim` with `args` and waits (at most 120 s) until it publishes /clock, so that a
/// node started after it runs on simulated time. Needs InitTestNode.
std::unique_ptr<ChildProcess> StartSimulator(const RosMaster& master, std::vector<std::string> args,
                                             const std::string& log);
/// Output of a shell command run under the master's environment (e.g. genmsg's MD5 through python).
std::string Capture(const std::string& command);

}  // namespace vsrrt::ros1::test
