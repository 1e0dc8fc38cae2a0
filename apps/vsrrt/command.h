#pragma once
// Subcommands of the vsrrt tool: each lives in its own <name>_command.cc and registers itself.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vsrrt::app {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    ///< The job ran but a stage did not succeed (status in the outputs).
  kExitBadInput = 2,   ///< Bad input: a missing/invalid file, field or value (nothing written).
  kExitInternal = 3,   ///< An unexpected error inside the program.
};

/// A subcommand: `setup` adds its options to `sub` and returns the function that runs it.
struct Command {
  std::string name;
  std::string description;
  int order = 100;  ///< Position in --help.
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

/// Adds a command to the registry; used through a static `CommandRegistration` in each file.
int RegisterCommand(Command command);
const std::vector<Command>& Commands();

}  // namespace vsrrt::app
