// kbc bench's timing: the clock that times a control step, and the percentiles of a run's step times.
#pragma once

#include <chrono>
#include <vector>

#include "bench.hpp"

namespace kbc::bench {

using Clock = std::chrono::steady_clock;

inline double microseconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::micro>(to - from).count();
}

// Median, nearest-rank percentiles (p99, p99.9), max, mean and the counts over 10 and 50 us of `times` (us).
Percentiles percentiles(std::vector<double> times);

}  // namespace kbc::bench
