// Clocks for the examples and benchmarks. On a shared machine the wall
// time of a single-threaded run is inflated by the other jobs; the
// process's CPU time (all threads) and the calling thread's are not.
#ifndef CVT_EXAMPLES_PROCESSTIME_H
#define CVT_EXAMPLES_PROCESSTIME_H

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace cvt::examples
{

using WallClock = std::chrono::steady_clock;

inline double wallMilliseconds(WallClock::time_point a, WallClock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

inline double cpuSecondsOf(clockid_t clock)
{
  timespec t;
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// CPU time of the process, all threads.
inline double cpuSeconds()
{
  return cpuSecondsOf(CLOCK_PROCESS_CPUTIME_ID);
}

inline double cpuMilliseconds()
{
  return 1e3 * cpuSeconds();
}

/// CPU time of the calling thread.
inline double threadCpuSeconds()
{
  return cpuSecondsOf(CLOCK_THREAD_CPUTIME_ID);
}

/// The median of repeated timings (the upper one of an even count).
inline double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace cvt::examples

#endif
