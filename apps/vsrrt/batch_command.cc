// vsrrt batch: many `vsrrt run`s, each in its own worker process, at most --jobs at a time; a progress
// bar on stderr; summary.json and summary.md (vsrrt/pipeline/batch_summary.h) at the end.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "apps/vsrrt/command.h"
#include "apps/vsrrt/scene_options.h"
#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/pipeline/batch_summary.h"
#include "vsrrt/pipeline/mission.h"
#include "vsrrt/sim/scene.h"

extern char** environ;

namespace vsrrt::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BatchOptions {
  std::string seeds;
  int jobs = 2;
  std::string out;
  // Forwarded verbatim to every `vsrrt run` (empty / unset: not forwarded).
  std::string robot, scene, planner, detector, ratio, config, planning_time, max_matches, perception_method,
      obstacles, servo_occlusion_hold;
  std::vector<std::string> package_paths;
  bool no_report = false;
  bool servo_during_execution = false;
  bool self_calibrate_camera = false;
};

// ---- signals: Ctrl-C (SIGINT) or SIGTERM stops the batch; the finished runs are summarized ----
volatile sig_atomic_t g_stop_signal = 0;
extern "C" void OnStopSignal(int signal) { g_stop_signal = signal; }

class StopSignalScope {
 public:
  StopSignalScope() {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = 0;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// ---- small helpers ----
std::string ShellQuote(const std::string& arg) {
  if (!arg.empty() && arg.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+-@%") ==
                          std::string::npos)
    return arg;
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// This process's command line as typed (from /proc/self/cmdline), for the summary.
std::string OwnCommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::size_t start = 0;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all[i] == '\0') {
      args.push_back(all.substr(start, i - start));
      start = i + 1;
    }
  std::string line;
  for (const std::string& a : args) line += (line.empty() ? "" : " ") + ShellQuote(a);
  return line;
}

std::string SelfExecutable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) Throw("cannot find this program's path (/proc/self/exe): {}", ec.message());
  return exe.string();
}

std::string ClockText(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

// The last non-empty line of a worker's log (where `vsrrt run` says what went wrong), at most 400 chars.
std::string LastLogLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    const std::size_t cr = line.rfind('\r');  // progress lines redrawn in place
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  if (last.size() > 400) last = last.substr(0, 397) + "...";
  return last;
}

// ---- one worker ----
struct Worker {
  std::uint64_t seed = 0;
  std::size_t index = 0;  // position in the seed list
  std::string dir;
  pid_t pid = -1;
  Clock::time_point started;
};

std::vector<std::string> WorkerArguments(const BatchOptions& o, std::uint64_t seed, const std::string& dir) {
  std::vector<std::string> args = {"vsrrt", "run", "--seed", std::to_string(seed), "--quiet", "--out", dir};
  auto forward = [&args](const char* flag, const std::string& value) {
    if (!value.empty()) {
      args.push_back(flag);
      args.push_back(value);
    }
  };
  forward("--robot", o.robot);
  for (const std::string& p : o.package_paths) forward("--package-path", p);
  forward("--scene", o.scene);
  forward("--config", o.config);
  forward("--planner", o.planner);
  forward("--planning-time", o.planning_time);
  forward("--detector", o.detector);
  forward("--ratio", o.ratio);
  forward("--max-matches", o.max_matches);
  forward("--perception-method", o.perception_method);
  forward("--perception-obstacles", o.obstacles);
  forward("--servo-occlusion-hold", o.servo_occlusion_hold);
  if (o.servo_during_execution) args.push_back("--servo-during-execution");
  if (o.self_calibrate_camera) args.push_back("--self-calibrate-camera");
  if (o.no_report) args.push_back("--no-report");
  return args;
}

// Starts `vsrrt run --seed N ...` with stdin from /dev/null and stdout+stderr into DIR/log.txt.
// Returns the pid, or an error message. The worker is this very program (/proc/self/exe, the file this
// process was started from even when a rebuild has replaced it on disk since), so a batch never mixes
// two builds and a rebuild during a long batch does not break its workers; `exe` names it in messages.
std::variant<pid_t, std::string> SpawnWorker(const std::string& exe, const std::vector<std::string>& args,
                                             const std::string& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // The worker starts with the default signal dispositions, whatever ours are.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);

  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (rc != 0) return fmt::format("could not start '{}': {}", exe, std::strerror(rc));
  return pid;
}

// What a finished worker left: its run.json, or how it ended.
RunOutcome CollectRecord(const Worker& w, int wait_status) {
  const std::string record = w.dir + "/run.json";
  const bool exited = WIFEXITED(wait_status);
  const int code = exited ? WEXITSTATUS(wait_status) : -1;
  const int signal = WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0;
  const std::string how = exited ? fmt::format("exit code {}", code)
                                 : fmt::format("signal {} ({})", signal, strsignal(signal));
  RunOutcome outcome;
  std::string unreadable;
  if (fs::exists(record)) {
    try {
      outcome = LoadRunOutcome(w.seed, record);
    } catch (const Error& e) {
      unreadable = e.what();
    }
  }
  if (outcome.has_record) {
    outcome.exit_code = code;
    outcome.signal = signal;
    // run.json says success but the worker did not finish cleanly (e.g. writing report.html failed).
    if (outcome.status == "success" && code != 0) {
      outcome.status = fmt::format("exit: worker ended with {} although run.json says success", how);
      outcome.detail = LastLogLine(w.dir + "/log.txt");
    }
    return outcome;
  }
  outcome = {};
  outcome.seed = w.seed;
  outcome.has_record = false;
  // Exit 3 is `vsrrt run` saying it met a bug (an exception that is not bad input): an internal error,
  // not the failure of the stage it happened in, nor a crash.
  outcome.status = code == kExitInternal ? "internal_error: " + how : "crashed: " + how;
  outcome.exit_code = code;
  outcome.signal = signal;
  outcome.detail = unreadable.empty() ? LastLogLine(w.dir + "/log.txt") : unreadable;
  if (outcome.detail.empty()) outcome.detail = "no run.json, empty log.txt";
  return outcome;
}

// The worker's record or how it ended, and its peak memory (from wait4's resource usage).
RunOutcome CollectOutcome(const Worker& w, int wait_status, const struct rusage& usage) {
  RunOutcome outcome = CollectRecord(w, wait_status);
  outcome.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
  return outcome;
}

// ---- progress on stderr ----
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(isatty(STDERR_FILENO)), start_(Clock::now()) {}

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  // A run finished: one line about it (on a terminal, in place of the bar).
  void Finished(const RunOutcome& run, const RunVerdict& verdict, double run_seconds) {
    ++done_;
    (verdict.succeeded ? ok_ : failed_)++;
    std::string what;
    if (verdict.succeeded) {
      what = fmt::format("success, final {:.2f} mm {:.3f} deg", run.final_position_error_mm.value_or(NAN),
                         run.final_orientation_error_deg.value_or(NAN));
    } else {
      what = "FAILED " + verdict.reason;
    }
    const int width = static_cast<int>(std::to_string(total_).size());
    const std::string line = fmt::format("[{:>{}}/{}] seed {}: {} ({:.0f} s) | {}", done_, width, total_, run.seed, what,
                                         run_seconds, Counters());
    fmt::print(stderr, "{}{}\n", tty_ ? "\r\033[K" : "", line);  // the caller draws the bar again
    std::fflush(stderr);
  }

  // On a terminal: redraw the bar in place (elapsed time moves).
  void Draw(std::size_t running) {
    running_ = running;
    if (!tty_) return;
    constexpr int kWidth = 30;
    const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
    fmt::print(stderr, "\r\033[K[{}{}] {}/{} | {} | {} running", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), done_, total_, Counters(), running);
    std::fflush(stderr);
  }

  void Message(const std::string& text) {
    fmt::print(stderr, "{}{}\n", tty_ ? "\r\033[K" : "", text);
    if (tty_) Draw(running_);
    std::fflush(stderr);
  }

  void End() {
    if (tty_) fmt::print(stderr, "\r\033[K");
    std::fflush(stderr);
  }

  bool tty() const { return tty_; }

 private:
  std::string Counters() const {
    const double t = elapsed();
    // Runs finish at about the rate seen so far (jobs in parallel included).
    const double eta = done_ == 0 ? NAN : t / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    return fmt::format("ok {} failed {} | elapsed {} ETA {}", ok_, failed_, ClockText(t), ClockText(eta));
  }

  std::size_t total_;
  bool tty_;
  Clock::time_point start_;
  std::size_t done_ = 0, ok_ = 0, failed_ = 0, running_ = 0;
};

// ---- the batch ----
int RunBatch(const BatchOptions& o) {
  // Everything that can be checked is checked before a worker starts or a folder is made.
  const std::vector<std::uint64_t> seeds = ParseSeedList(o.seeds);
  if (o.jobs < 1) Throw("--jobs {} must be at least 1", o.jobs);
  // The robot, its scene and the parameters, read as `vsrrt run` reads them (each names its file and field).
  SceneOptions scene_options;
  scene_options.robot = o.robot;
  scene_options.package_paths = o.package_paths;
  const RobotConfig robot = ResolveRobotConfig(scene_options);
  (void)LoadRobotConfigDescription(robot);
  if (!o.scene.empty()) (void)LoadScene(o.scene, RobotBaseScene(robot));
  if (!o.config.empty()) (void)MissionParams::FromFile(o.config, robot.mission);
  const std::string exe = SelfExecutable();
  const std::string command_line = OwnCommandLine();
  if (fs::exists(o.out) && !fs::is_directory(o.out)) Throw("--out '{}' exists and is not a folder", o.out);
  const bool out_created = !fs::exists(o.out);
  MakeDirectories(o.out);
  if (::access(o.out.c_str(), W_OK | X_OK) != 0) Throw("--out '{}' is not writable: {}", o.out, std::strerror(errno));

  const int jobs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(o.jobs), seeds.size()));
  StopSignalScope stop_signals;
  Progress progress(seeds.size());
  std::vector<std::optional<RunOutcome>> outcomes(seeds.size());
  std::map<pid_t, Worker> running;
  std::size_t next = 0;
  // Workers that exit 2 (bad input) without a record before any run left one: the forwarded options are
  // bad and every other worker would say the same, so the batch stops. Later, exit 2 is one seed's crash.
  std::optional<std::string> bad_input;
  int records = 0;
  std::vector<std::string> created_dirs;  // seed folders this batch made (removed again on bad input)
  auto last_draw = Clock::now();

  while ((next < seeds.size() || !running.empty()) && !g_stop_signal && !bad_input) {
    bool changed = false;
    // Start workers up to --jobs.
    while (running.size() < static_cast<std::size_t>(jobs) && next < seeds.size() && !g_stop_signal) {
      Worker w;
      w.index = next;
      w.seed = seeds[next++];
      w.dir = fmt::format("{}/seed_{:04}", o.out, w.seed);
      if (!fs::exists(w.dir)) created_dirs.push_back(w.dir);
      std::variant<pid_t, std::string> spawned;
      try {
        MakeDirectories(w.dir);
        std::error_code ignored;
        fs::remove(w.dir + "/run.json", ignored);  // a previous batch's record must not stand in for this run
        w.started = Clock::now();
        spawned = SpawnWorker(exe, WorkerArguments(o, w.seed, w.dir), w.dir + "/log.txt");
      } catch (const Error& e) {  // e.g. the disk is full: this seed fails, the workers running go on
        spawned = std::string(e.what());
      }
      if (std::holds_alternative<std::string>(spawned)) {
        RunOutcome failed;
        failed.seed = w.seed;
        failed.status = "crashed: " + std::get<std::string>(spawned);
        failed.exit_code = -1;
        outcomes[w.index] = failed;
        progress.Finished(failed, JudgeRun(failed, {}), 0);
        changed = true;
        continue;
      }
      w.pid = std::get<pid_t>(spawned);
      running[w.pid] = w;
      changed = true;
    }

    // Reap the workers that ended.
    for (;;) {
      int status = 0;
      struct rusage usage {};
      const pid_t pid = ::wait4(-1, &status, WNOHANG, &usage);
      if (pid <= 0) break;
      auto it = running.find(pid);
      if (it == running.end()) continue;
      const Worker w = it->second;
      running.erase(it);
      changed = true;
      if (g_stop_signal && WIFSIGNALED(status)) continue;  // killed by the same Ctrl-C: not finished
      RunOutcome outcome = CollectOutcome(w, status, usage);
      if (outcome.has_record) ++records;
      if (!outcome.has_record && outcome.exit_code == kExitBadInput && records == 0) {
        bad_input = fmt::format("the worker for seed {} rejected its input (exit code 2): {}", w.seed, outcome.detail);
        break;
      }
      const double seconds = std::chrono::duration<double>(Clock::now() - w.started).count();
      progress.Finished(outcome, JudgeRun(outcome, {}), seconds);
      outcomes[w.index] = std::move(outcome);
    }
    // The bar: when something changed, else once a second (the clocks move).
    if (changed || Clock::now() - last_draw >= std::chrono::seconds(1)) {
      progress.Draw(running.size());
      last_draw = Clock::now();
    }
    if (!running.empty() || next < seeds.size()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  // Stopped early: end the workers still running (SIGTERM, then SIGKILL after 5 s); they are not summarized.
  if (!running.empty()) {
    progress.Message(g_stop_signal ? fmt::format("batch: {}, stopping {} running worker(s)", strsignal(g_stop_signal),
                                                 running.size())
                                   : fmt::format("batch: stopping {} running worker(s)", running.size()));
    for (const auto& [pid, w] : running) ::kill(pid, SIGTERM);
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (!running.empty()) {
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        running.erase(pid);
        continue;
      }
      if (pid < 0 && errno == ECHILD) break;
      if (Clock::now() > deadline) {
        for (const auto& [p, w] : running) ::kill(p, SIGKILL);
        for (const auto& [p, w] : running) ::waitpid(p, &status, 0);
        running.clear();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  progress.End();
  if (bad_input) {
    // Bad input leaves nothing behind: the folders this batch made go (the message quotes the log).
    std::error_code ignored;
    for (const std::string& dir : created_dirs) fs::remove_all(dir, ignored);
    if (out_created && fs::is_empty(o.out, ignored)) fs::remove(o.out, ignored);
    fmt::print(stderr, "vsrrt batch: error: {}\n", *bad_input);
    return kExitBadInput;
  }

  // The summary of what finished, in the order of the seed list.
  std::vector<RunOutcome> finished;
  for (auto& outcome : outcomes)
    if (outcome) finished.push_back(std::move(*outcome));
  BatchSummary summary = SummarizeRuns(finished);
  summary.command_line = command_line;
  summary.seeds_requested = static_cast<int>(seeds.size());
  summary.interrupted = finished.size() < seeds.size();
  summary.batch_wall_time_s = progress.elapsed();
  summary.jobs = jobs;
  WriteJson(o.out + "/summary.json", summary.ToJson());
  WriteFileAtomic(o.out + "/summary.md", summary.ToMarkdown());
  fmt::print("batch: {} -> {}/summary.md\n", summary.OneLine(), o.out);
  std::fflush(stdout);
  return summary.succeeded == static_cast<int>(seeds.size()) ? kExitOk : kExitFailure;
}

const int kBatchRegistered = RegisterCommand({
    "batch",
    "Many runs in parallel worker processes: success rate, collisions, error percentiles (summary.md)",
    16,
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BatchOptions>();
      sub.add_option("--seeds", o->seeds, "Seeds to run: ranges and lists, e.g. 0-99 or 0,3,7-9")->required();
      sub.add_option("--jobs,-j", o->jobs, "Worker processes at a time (each runs one seed)")->capture_default_str();
      sub.add_option("--out", o->out, "Output folder (created if missing): summary.json, summary.md, seed_NNNN/")
          ->required();
      sub.add_option("--robot", o->robot, "Forwarded to each run: the robot config (default configs/robots/baxter.yaml)");
      sub.add_option("--package-path", o->package_paths, "Forwarded to each run: a package:// search folder (repeatable)");
      sub.add_option("--scene", o->scene, "Forwarded to each run: the scene file the seeds draw on");
      sub.add_option("--config", o->config, "Forwarded to each run: mission parameters (YAML)");
      sub.add_option("--planner", o->planner, "Forwarded to each run: OMPL planner");
      sub.add_option("--planning-time", o->planning_time, "Forwarded to each run: planner time limit [s]");
      sub.add_option("--detector", o->detector, "Forwarded to each run: servo keypoint detector");
      sub.add_option("--ratio", o->ratio, "Forwarded to each run: Lowe's ratio");
      sub.add_option("--max-matches", o->max_matches, "Forwarded to each run: keep the N best matches");
      sub.add_option("--perception-method", o->perception_method,
                     "Forwarded to each run: perception 'fast' (this project's) or 'paper' (PCL)");
      sub.add_option("--perception-obstacles", o->obstacles,
                     "Forwarded to each run: what objects become for planning: boxes, hulls or octomap");
      sub.add_option("--servo-occlusion-hold", o->servo_occlusion_hold,
                     "Forwarded to each run: hold up to S seconds when too few features are matched (occlusion)");
      sub.add_flag("--servo-during-execution", o->servo_during_execution,
                   "Forwarded to each run: the servo rides the trajectory's last part, correcting as it goes");
      sub.add_flag("--self-calibrate-camera", o->self_calibrate_camera,
                   "Forwarded to each run: correct the pedestal camera's pose by ICP of the robot's own points");
      sub.add_flag("--no-report", o->no_report, "Forwarded to each run: do not write report.html");
      sub.footer(
          "Runs `vsrrt run --seed N --quiet --out OUT/seed_NNNN [forwarded options]` for every seed, each in\n"
          "its own process (this program again), at most --jobs at a time; each worker's stdout and stderr go\n"
          "to OUT/seed_NNNN/log.txt, and its run.json says how it went. A worker that exits without a run.json\n"
          "counts as 'internal_error: exit code 3' (the run met a bug), 'crashed: exit code N' or\n"
          "'crashed: signal S'.\n"
          "Progress on stderr: a bar updated in place on a terminal, else one line per finished run; both say\n"
          "done/total, successes, failures, elapsed time and ETA.\n"
          "At the end: OUT/summary.json and OUT/summary.md (counts, failures by stage, p10/p50/p90/max of the\n"
          "open-loop and final errors, planning and servo times, the targets and whether they are met) and a\n"
          "one-line summary on stdout. A run succeeds when its status is success, its final error is at most\n"
          "2 mm and 0.5 deg, and it had no collision. Targets: >= 95% success, 0 collisions, median final\n"
          "position error <= 1 mm.\n"
          "Ctrl-C stops the workers and writes the summary of the runs that finished.\n"
          "Exit 0 when every run succeeded, 1 when some did not (or the batch was interrupted), 2 on bad input\n"
          "(bad seed list, --jobs < 1, unknown option, bad --scene/--config, --out not writable), checked\n"
          "before any run starts; also 2 when the first workers reject the forwarded options (the batch stops).\n"
          "Example: vsrrt batch --seeds 0-99 --jobs 2 --planner RRTConnect --out out/batch");
      return [o] { return RunBatch(*o); };
    },
});

}  // namespace
}  // namespace vsrrt::app
