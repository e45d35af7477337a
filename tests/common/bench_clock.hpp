// Wall and CPU clocks of the benchmarks (they print figures; no test is timed).
#pragma once

#include <time.h>

#include <chrono>

namespace vic::test {

using Clock = std::chrono::steady_clock;

inline double wall_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of the process, s.
inline double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace vic::test
