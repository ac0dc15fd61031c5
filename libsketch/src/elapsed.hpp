// Milliseconds since a point of the steady clock: the stage times of a build
// (Model::timings, GeneralReport, LiveModel::last()).
#pragma once

#include <chrono>

namespace sketch {

using StageClock = std::chrono::steady_clock;

inline double ms_since(StageClock::time_point t0) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - t0).count();
}

}  // namespace sketch
