#pragma once
// What every fuzz harness shares: the input as a file (most readers take a path, as the program does)
// and the error taxonomy as an assertion (bad input is a vsrrt::Error naming the file; any other
// exception would reach the program's "internal error" exit 3, so it is a finding).

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

#include "vsrrt/common/error.h"

namespace vsrrt::fuzz {

/// Writes the input to this process's scratch file `name` (e.g. "input.pcd"), replacing it, and returns
/// its path. The folder is $VSRRT_FUZZ_SCRATCH, else /dev/shm, else the system's temp folder.
/// @throws std::runtime_error when the file cannot be written (a broken harness, not bad input).
std::string WriteScratchFile(const std::uint8_t* data, std::size_t size, const std::string& name);

/// Prints what went wrong and aborts, so that libFuzzer (or the replay) records the input.
[[noreturn]] void Finding(const char* harness, const std::string& what);

/// Runs `read` on one input. A vsrrt::Error whose message names `source` (the file or source name the
/// reader was given) is bad input as it should be; an Error that does not name it, or any other
/// exception, is a finding.
template <typename F>
void ExpectBadInputOnly(const char* harness, const std::string& source, F&& read) {
  try {
    read();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.find(source) == std::string::npos) Finding(harness, "the error does not name '" + source + "': " + what);
  } catch (const std::exception& e) {
    Finding(harness, std::string("not a vsrrt::Error (exit 3 in the program): ") + typeid(e).name() + ": " + e.what());
  }
}

}  // namespace vsrrt::fuzz
