#pragma once
// CPU time of the calling thread: on shared cores wall-clock time also counts the other jobs' turns.

#include <ctime>

namespace vsrrt {

/// CPU time this thread has used [s] (CLOCK_THREAD_CPUTIME_ID).
inline double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace vsrrt
