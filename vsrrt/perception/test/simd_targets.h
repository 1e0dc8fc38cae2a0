#pragma once
// Runs a perception kernel on every SIMD target this CPU has and the kernel was compiled for.

#include <cstdint>
#include <string>
#include <vector>

#include <hwy/targets.h>

namespace vsrrt::test {

/// Calls run() once per target, with the kernel dispatched to it (target_name() tells which one it took:
/// a target the kernel was not compiled for is passed over). Returns the names of the targets run.
template <class Run>
std::vector<std::string> OnEverySimdTarget(const char* (*target_name)(), Run run) {
  std::vector<std::string> names;
  for (std::int64_t t = hwy::SupportedTargets(); t != 0; t &= t - 1) {
    hwy::SetSupportedTargetsForTest(t & -t);
    if (std::string(target_name()) != hwy::TargetName(t & -t)) continue;
    names.push_back(target_name());
    run();
  }
  hwy::SetSupportedTargetsForTest(0);
  return names;
}

}  // namespace vsrrt::test
