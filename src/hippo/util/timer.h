#pragma once
// Wall-clock timing of stages [ms], one helper for every place that times.
#include <chrono>

namespace hippo {

using SteadyClock = std::chrono::steady_clock;

// Milliseconds from `start` to now.
inline double MsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - start).count();
}

}  // namespace hippo
