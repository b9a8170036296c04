// A run's abnormal kinds (see run_checks.hpp).
#include "kbc/sim/run_checks.hpp"

#include <algorithm>

namespace kbc::sim {

long settled_at(const AxisSeries& s, long steps) {
  long run_start = -1;
  for (long k = s.warmup_samples; k < steps; ++k) {
    if (s.passed_through[k]) {
      run_start = -1;
      continue;
    }
    if (run_start < 0) run_start = k;
    if (k - run_start + 1 == warmup_settled_samples) return run_start;
  }
  return run_start >= 0 ? run_start : s.warmup_samples;  // searched to the end of the run; or never settled
}

PassthroughBreakdown passthrough_breakdown(const RunReport& report) {
  PassthroughBreakdown b;
  for (const AxisSeries& s : report.axes) {
    const long samples = std::min<long>(report.steps, static_cast<long>(s.passed_through.size()));
    const long settled = settled_at(s, samples);
    for (long k = 0; k < samples; ++k) {
      if (!s.passed_through[k]) continue;
      if (!s.faults.empty() && s.faults[k] != Fault::none) ++b.fault;
      else if (k < settled) ++b.warmup;
      else ++b.untrusted;
    }
  }
  return b;
}

namespace {
// What each Fault means: the warning is "<what> on N of M axis-samples<then>".
struct Meaning {
  std::string what, then;
};
Meaning meaning(const std::string& kind) {
  const std::string passed = "; Xd passed through";
  if (kind == "measurement") return {"measurements refused (NaN, infinite or outside controller.output_range)", passed};
  if (kind == "predictor") return {"the predictor failed (a NaN or infinite prediction)", passed};
  if (kind == "host_function") return {"a host function threw", passed};
  if (kind == "runaway")
    return {"the rules hit the firing cap (controller.max_firings)", "; the best augment so far was used"};
  if (kind == "deadline")
    return {"the time budget ran out (controller.time_budget)", "; the best augment so far was used"};
  if (kind == "engine_capacity") return {"the engine's agenda or fact capacity overflowed", passed};
  return {"fault " + kind, ""};
}
long count_of(const RunReport& report, const char* kind) {
  const auto it = report.fault_counts.find(kind);
  return it == report.fault_counts.end() ? 0 : it->second;
}
}  // namespace

std::vector<std::string> run_warnings(const RunReport& report) {
  std::vector<std::string> warnings;
  const std::string of =
      " of " + std::to_string(report.steps * static_cast<long>(report.axes.size())) + " axis-samples";
  for (const auto& [kind, count] : report.fault_counts) {
    if (count <= 0) continue;
    const Meaning m = meaning(kind);
    warnings.push_back(m.what + " on " + std::to_string(count) + of + m.then);
  }
  // A step status whose fault an axis's more specific one (a refused measurement) hid.
  if (report.firing_cap_samples > 0 && count_of(report, "runaway") + count_of(report, "deadline") == 0)
    warnings.push_back("the firing cap or the time budget was hit on " + std::to_string(report.firing_cap_samples) +
                       " samples");
  if (report.fault_samples > 0 && count_of(report, "host_function") + count_of(report, "engine_capacity") == 0)
    warnings.push_back("the engine failed (capacity or a host function) on " + std::to_string(report.fault_samples) +
                       " samples");
  const PassthroughBreakdown passed = passthrough_breakdown(report);
  if (passed.untrusted > 0)
    warnings.push_back("Xd passed through after warm-up with no fault on " + std::to_string(passed.untrusted) + of +
                       " (the predictor not trusted: a refused outlier or a history refill)");
  for (const AxisSeries& s : report.axes)
    if (report.steps > 0 && s.warmup_samples >= report.steps)
      warnings.push_back("the predictor was never trusted on " + s.name + " in " + std::to_string(report.steps) +
                         " samples: Xd passed through on every one (the servo alone)");
  for (const auto& o : report.fault_outcomes)
    if (o.recovered_at < 0)
      warnings.push_back(std::string("fault ") + to_string(o.spec.kind) + " on " + report.axes[o.axis].name +
                         " at k = " + std::to_string(o.spec.from) + ".." + std::to_string(o.spec.to - 1) +
                         ": the tracking error never came back to its level before the fault");
  return warnings;
}

}  // namespace kbc::sim
