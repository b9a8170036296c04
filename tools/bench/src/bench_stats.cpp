// kbc bench's timing statistics (bench_stats.hpp).
#include "bench_stats.hpp"

#include <algorithm>
#include <cmath>

namespace kbc::bench {

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  p.median = n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
  p.p99 = v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1)];
  p.p999 = v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.999 * static_cast<double>(n))) - 1)];
  p.max = v.back();
  double sum = 0;
  for (double x : v) {
    sum += x;
    p.over_10us += x > 10.0;
    p.over_50us += x > 50.0;
  }
  p.mean = sum / static_cast<double>(n);
  return p;
}

}  // namespace kbc::bench
