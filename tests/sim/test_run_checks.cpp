// A run's warnings (kbc/sim/run_checks.hpp): the warm-up's pass-through is normal, also where the
// predictor's trust flickers before its model settles; a pass-through after it, a fault or the firing cap
// is not, and the text summary shows every count.
#include <catch2/catch.hpp>
#include <sstream>

#include "kbc/sim/report.hpp"
#include "kbc/sim/run_checks.hpp"

namespace {
// One axis of `steps` samples, searched except where `passed` says.
kbc::sim::RunReport one_axis(long steps, const std::vector<std::pair<long, long>>& passed) {
  kbc::sim::RunReport r;
  r.steps = steps;
  r.axes.resize(1);
  auto& s = r.axes[0];
  s.name = "y";
  for (auto* v :
       {&s.desired, &s.reference, &s.output, &s.baseline_output, &s.augment, &s.predicted_error, &s.predicted_output})
    v->assign(steps + 1, 0.0);
  s.iterations.assign(steps + 1, 0);
  s.passed_through.assign(steps + 1, 0);
  for (const auto& [from, to] : passed)
    for (long k = from; k < to; ++k) s.passed_through[k] = 1;
  r.firings.assign(steps, 0);
  while (s.warmup_samples < steps && s.passed_through[s.warmup_samples]) ++s.warmup_samples;
  for (long k = 0; k < steps; ++k) r.passthrough_samples += s.passed_through[k];
  return r;
}
}  // namespace

TEST_CASE("run warnings: the warm-up, flickers and all, is normal, a pass-through after it is not", "[run_checks]") {
  // Trusted at 13, not again until 25, then searched for good (as the arm's predictor on a parabola).
  const auto flicker = one_axis(300, {{0, 13}, {14, 25}});
  const auto b = kbc::sim::passthrough_breakdown(flicker);
  CHECK(b.warmup == 24);
  CHECK(b.untrusted == 0);
  CHECK(kbc::sim::run_warnings(flicker).empty());
  // Settled from 6; then 30 samples untrusted with no fault (a stuck sensor the outlier gate refuses).
  const auto lost = one_axis(300, {{0, 6}, {100, 130}});
  CHECK(kbc::sim::passthrough_breakdown(lost).warmup == 6);
  CHECK(kbc::sim::passthrough_breakdown(lost).untrusted == 30);
  const auto warnings = kbc::sim::run_warnings(lost);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("Xd passed through after warm-up with no fault on 30 of 300 axis-samples") == 0);
  // Never trusted: the servo alone, which is no normal run either.
  const auto never = one_axis(50, {{0, 50}});
  REQUIRE(kbc::sim::run_warnings(never).size() == 1);
  CHECK(kbc::sim::run_warnings(never)[0].find("never trusted on y") != std::string::npos);
}

TEST_CASE(
    "run warnings: faults, the firing cap and a fault not recovered from each warn, and the summary shows their counts",
    "[run_checks]") {
  auto r = one_axis(300, {{0, 6}, {100, 105}});
  r.axes[0].faults.assign(301, kbc::Fault::none);
  for (long k = 100; k < 105; ++k) r.axes[0].faults[k] = kbc::Fault::measurement;
  r.fault_counts["measurement"] = 5;
  r.fault_counts["runaway"] = 97;
  r.firing_cap_samples = 97;
  r.counters["timeouts"] = 3;
  r.counters["step_limits"] = 2;
  kbc::sim::FaultOutcome o;
  o.spec.kind = kbc::sim::FaultKind::measurement_nan;
  o.spec.from = 100;
  o.spec.to = 105;
  r.fault_outcomes.push_back(o);  // recovered_at -1: never
  const auto warnings = kbc::sim::run_warnings(r);
  REQUIRE(warnings.size() == 3);
  CHECK(warnings[0] ==
        "measurements refused (NaN, infinite or outside controller.output_range) on 5 of 300 "
        "axis-samples; Xd passed through");
  CHECK(warnings[1] ==
        "the rules hit the firing cap (controller.max_firings) on 97 of 300 axis-samples; the best "
        "augment so far was used");
  CHECK(warnings[2].find("never came back") != std::string::npos);
  CHECK(kbc::sim::passthrough_breakdown(r).fault == 5);
  std::ostringstream text;
  kbc::sim::print_summary_table(text, r);
  INFO(text.str());
  CHECK(text.str().find("passed through 11 axis-samples: 6 in the predictor's warm-up, 5 with a fault, 0 after") !=
        std::string::npos);
  CHECK(text.str().find("firing cap or time budget hit on 97 samples, engine faults on 0 samples; faults "
                        "(axis-samples): measurement 5, runaway 97") != std::string::npos);
  CHECK(text.str().find("rule counters: step_limits 2, timeouts 3; operator asked 0 times") != std::string::npos);
  CHECK(text.str().find("recovered (|X - Xd| within 0 for 20 samples) never") != std::string::npos);
  const std::string json = kbc::sim::summary_json(r);
  INFO(json);
  CHECK(json.find("\"warnings\": [\n    \"" + warnings[0] + "\",\n    \"" + warnings[1] + "\"") != std::string::npos);
  CHECK(json.find("\"firing_cap_samples\": 97") != std::string::npos);  // the keys that were there stay
}
