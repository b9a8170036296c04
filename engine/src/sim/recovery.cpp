// Recovery after a fault (see recovery.hpp).
#include "kbc/sim/recovery.hpp"

#include <algorithm>
#include <cmath>

namespace kbc::sim {

TrackingRecovery tracking_recovery(const double* output, const double* desired, long samples, long from, long to) {
  TrackingRecovery r;
  double scale = 1.0;
  for (long k = 0; k < samples; ++k)
    if (std::isfinite(desired[k])) scale = std::max(scale, std::fabs(desired[k]));
  double sum = 0;
  long counted = 0;
  for (long k = std::max(1L, from - recovery_window); k < std::min(from, samples); ++k) {
    const double e = output[k] - desired[k];
    if (!std::isfinite(e)) continue;
    sum += e * e;
    ++counted;
  }
  if (counted > 0) r.level = std::sqrt(sum / static_cast<double>(counted));
  r.threshold = std::max(2 * r.level, recovery_floor * scale);
  long in_band = 0;  // consecutive samples within the band, ending at k
  for (long k = std::max(0L, to); k < samples; ++k) {
    const double e = output[k] - desired[k];
    in_band = std::fabs(e) <= r.threshold ? in_band + 1 : 0;  // a NaN error is outside
    if (in_band == recovery_window) {
      r.recovered_at = k - recovery_window + 1;
      break;
    }
  }
  return r;
}

}  // namespace kbc::sim
