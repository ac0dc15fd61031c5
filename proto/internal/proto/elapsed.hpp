// The project's own measurements of itself (never installed): milliseconds since a point
// of the steady clock (a build's stage times, the tools' summaries, the benchmarks), and
// what the process holds (the soaks: resident memory, open file descriptors).
#pragma once

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

namespace sketch {

using StageClock = std::chrono::steady_clock;

inline double ms_since(StageClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - t0).count();
}

// The process's resident memory, kB (/proc/self/statm).
inline long resident_kb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

// The process's open file descriptors (/proc/self/fd, less the one reading it).
inline int open_fds() {
  int n = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) ++n;
  return n - 1;
}

}  // namespace sketch
