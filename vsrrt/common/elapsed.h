#pragma once
// Wall-clock time since a moment of the steady clock, the one way the stages and the programs time
// themselves.

#include <chrono>

namespace vsrrt {

/// Seconds of the steady clock since t0.
inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Milliseconds of the steady clock since t0.
inline double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vsrrt
