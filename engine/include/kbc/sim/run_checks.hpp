// What made a run abnormal, for `kbc run`'s stderr (one `kbc: warning:` line per kind) and --strict.
//
// Abnormal: a fault the controller detected (a refused measurement, a predictor failure, a host function
// that threw, the engine's capacity), the firing cap or the time budget hit, Xd passed through after the
// predictor's warm-up with no fault to explain it (a stuck sensor the outlier gate refuses, say), an
// axis never searched at all, and an injected fault after which the tracking error never came back
// (recovery.hpp). Normal, and shown only in the summary: the pass-through while the predictor warms up,
// and the rule base's own counters (timeouts, bound hits, step limits: how searches ended, part of the
// paper's rule base). The warm-up on an axis lasts until it is first searched for warmup_settled_samples
// samples in a row (or to the end of the run): the self-tuning predictor's trust can flicker before its
// model settles (on the arm, trusted at k = 13, then not from 14 to 24). If it never settles, the warm-up
// ends where it was first trusted (AxisSeries::warmup_samples).
#pragma once

#include <string>
#include <vector>

#include "kbc/sim/runner.hpp"

namespace kbc::sim {

inline constexpr long warmup_settled_samples = 20;

// The axis-samples that passed Xd through (RunReport::passthrough_samples), by why.
struct PassthroughBreakdown {
  long warmup = 0;     // in the predictor's warm-up on the axis, with no fault
  long fault = 0;      // with a fault (the controller's Fault)
  long untrusted = 0;  // after warm-up, no fault: the predictor not trusted (a history refill, a refused outlier)
};
PassthroughBreakdown passthrough_breakdown(const RunReport& report);

// One sentence per abnormal kind (without the "kbc: warning: " prefix); empty for a normal run.
std::vector<std::string> run_warnings(const RunReport& report);

}  // namespace kbc::sim
