// When the loop got over an injected fault: the tracking error back at its level before the fault, not
// merely the search running again (which can resume while the loop still swings).
//
// The rule, with e(k) = X(k) − Xd(k) and W = recovery_window:
//   level     = the RMS of e over the W samples before the fault (k = from − W .. from − 1, those ≥ 1);
//   threshold = max(2 · level, recovery_floor · max(1, max |Xd|));
//   recovered at the first sample t ≥ `to` (the fault's end) from which |e(k)| ≤ threshold for W
//   consecutive samples k = t .. t + W − 1; -1 (not recovered) when no such t ends by the last sample.
// A fault that starts at k ≤ 1 has no level before it: the floor alone is the threshold. Before a later
// fault, the W samples may still hold an earlier fault's swing: the level is then that swing's.
#pragma once

namespace kbc::sim {

inline constexpr long recovery_window = 20;     // W, samples
inline constexpr double recovery_floor = 1e-3;  // of max(1, max |Xd|): a level of 0 still leaves room

struct TrackingRecovery {
  double level = 0;        // RMS of X − Xd over the W samples before the fault (0: none)
  double threshold = 0;    // the band |X − Xd| has to stay within
  long recovered_at = -1;  // the first sample of W in the band at or after the fault's end (-1: never)
};

// output and desired hold samples 0 .. samples − 1; the fault covers from <= k < to.
TrackingRecovery tracking_recovery(const double* output, const double* desired, long samples, long from, long to);

}  // namespace kbc::sim
