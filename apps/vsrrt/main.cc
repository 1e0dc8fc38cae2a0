// vsrrt: reach a goal through a cluttered table with RRT, then servo the wrist camera onto it.
#include <cstdio>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "apps/vsrrt/command.h"
#include "vsrrt/common/error.h"

namespace vsrrt::app {

std::vector<Command>& Registry() {
  static std::vector<Command> commands;
  return commands;
}
int RegisterCommand(Command command) {
  Registry().push_back(std::move(command));
  return static_cast<int>(Registry().size());
}
const std::vector<Command>& Commands() { return Registry(); }

}  // namespace vsrrt::app

int main(int argc, char** argv) {
  using namespace vsrrt::app;
  CLI::App app{
      "vsrrt " VSRRT_VERSION " - 2D visual servoing meets RRT on a simulated Baxter.\n"
      "Sense the table with a depth camera, plan around what it sees with OMPL, follow the path\n"
      "open-loop, then remove the robot's kinematic error with image-based visual servoing.\n"
      "Every subcommand writes its outputs to --out DIR; run 'vsrrt SUBCOMMAND --help' for its options.",
      "vsrrt"};
  app.set_version_flag("--version", "vsrrt " VSRRT_VERSION);
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log progress to stderr");

  auto commands = Commands();
  std::sort(commands.begin(), commands.end(), [](const Command& a, const Command& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (const auto& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.description);
    runners[sub] = command.setup(*sub);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  spdlog::set_level(verbose ? spdlog::level::info : spdlog::level::warn);
  spdlog::set_default_logger(spdlog::stderr_color_mt("vsrrt"));
  spdlog::set_level(verbose ? spdlog::level::info : spdlog::level::warn);

  for (auto& [sub, run] : runners) {
    if (!sub->parsed()) continue;
    try {
      return run();
    } catch (const vsrrt::Error& e) {
      fmt::print(stderr, "vsrrt {}: error: {}\n", sub->get_name(), e.what());
      return kExitBadInput;
    } catch (const std::exception& e) {
      fmt::print(stderr, "vsrrt {}: internal error: {}\n", sub->get_name(), e.what());
      return kExitInternal;
    }
  }
  return kExitBadInput;
}
