// What `kbc validate SCENARIO` can tell from a known subsystem before any run: whether the horizon is
// shorter than the loop's delay (a reference then moves nothing the predictor looks at), and whether the
// d-step inverse the search computes is stable (with a zero outside the unit circle it is not: the
// augment grows without bound, or slams from bound to bound).
#pragma once

#include <string>
#include <vector>

#include "kbc/control/subsystem.hpp"

namespace kbc::sim {

struct LoopCheck {
  int axis = 0;
  int delay = 0;  // samples until a reference step first moves the output (0: never, within the probe)
  bool inverse_stable = true;
  double inverse_growth = 0;  // max |c| over the last quarter of the probe / max |c| over its first quarter
};

// Per axis: the delay from a unit reference step from rest, and the exact d-step inverse run on the true
// subsystem (Xd = 0 after a reference impulse of 1e6, every sample the c that makes the d-step prediction
// zero, the other axes at 0). Linear plants are judged exactly; a nonlinear one near its rest state.
std::vector<LoopCheck> check_loop(const Subsystem& subsystem, int horizon, int probe_samples = 200);

}  // namespace kbc::sim
