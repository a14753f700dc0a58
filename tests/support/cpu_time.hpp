#pragma once
// CPU time of the whole process (all threads), for benchmarks and the odometry harnesses: on a
// shared machine wall time also counts other jobs' turns.
#include <time.h>

namespace mapstation::test {

inline double processCpuMilliseconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

}  // namespace mapstation::test
