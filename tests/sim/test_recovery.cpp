// Recovery after a fault (kbc/sim/recovery.hpp): the tracking error back at its level before the
// fault for recovery_window samples in a row, not the search merely running again.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kbc/sim/recovery.hpp"
#include "kbc/sim/runner.hpp"

namespace {
// Xd a sine; X = Xd + e with a small error before the fault, a large one over it and, after it, a swing
// that decays over about 50 samples back to the small error.
struct Constructed {
  std::vector<double> desired, output;
};
constexpr long from = 100, to = 110, samples = 301;
double small_error(long k) { return 0.05 * std::sin(1.7 * static_cast<double>(k)); }  // RMS ≈ 0.035
Constructed constructed(double swing_amplitude) {
  Constructed c;
  for (long k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k);
    double e = small_error(k);
    if (k >= from && k < to) e = 5.0;
    if (k >= to) e += swing_amplitude * std::exp(-(t - to) / 10.0) * std::cos(0.5 * (t - to));
    c.desired.push_back(20 * std::sin(2 * M_PI * t / 60));
    c.output.push_back(c.desired.back() + e);
  }
  return c;
}
}  // namespace

TEST_CASE("recovery after a fault: the error back within twice its RMS before it, for W samples in a row",
          "[faults][recovery]") {
  const Constructed c = constructed(3.0);
  const auto r = kbc::sim::tracking_recovery(c.output.data(), c.desired.data(), samples, from, to);
  double sum = 0;
  for (long k = from - kbc::sim::recovery_window; k < from; ++k) sum += small_error(k) * small_error(k);
  CHECK(r.level == Approx(std::sqrt(sum / kbc::sim::recovery_window)));
  CHECK(r.threshold == Approx(2 * r.level));  // above the floor, 1e-3 of max |Xd| = 0.02
  // The swing 3 e^{-t/10} exceeds the band (≈ 0.07) until t ≈ 10 ln(3 / 0.07) ≈ 38 samples after the fault:
  // recovered after it, not a few samples after the fault's end.
  REQUIRE(r.recovered_at > 0);
  CHECK(r.recovered_at - to > 25);
  CHECK(r.recovered_at - to < 60);
  for (long k = r.recovered_at; k < r.recovered_at + kbc::sim::recovery_window; ++k)
    CHECK(std::fabs(c.output[k] - c.desired[k]) <= r.threshold);
  CHECK(std::fabs(c.output[r.recovered_at - 1] - c.desired[r.recovered_at - 1]) > r.threshold);
}

TEST_CASE("recovery after a fault: immediate when there is no swing, never when the error stays larger",
          "[faults][recovery]") {
  const Constructed calm = constructed(0.0);
  CHECK(kbc::sim::tracking_recovery(calm.output.data(), calm.desired.data(), samples, from, to).recovered_at == to);
  Constructed worse = constructed(0.0);
  for (long k = to; k < samples; ++k) worse.output[k] += 0.5;  // a lasting offset: never back to the level
  CHECK(kbc::sim::tracking_recovery(worse.output.data(), worse.desired.data(), samples, from, to).recovered_at == -1);
  // A swing that settles only in the last W − 1 samples: not W samples in the band before the run ends.
  const Constructed late = constructed(3.0);
  CHECK(kbc::sim::tracking_recovery(late.output.data(), late.desired.data(), 160, from, to).recovered_at == -1);
  // NaN errors are outside the band; a fault at k = 0 has no level before it: the floor alone.
  Constructed nan_after = constructed(0.0);
  nan_after.output[to] = std::nan("");
  CHECK(
      kbc::sim::tracking_recovery(nan_after.output.data(), nan_after.desired.data(), samples, from, to).recovered_at ==
      to + 1);
  const auto at_start = kbc::sim::tracking_recovery(calm.output.data(), calm.desired.data(), samples, 0, 10);
  CHECK(at_start.level == 0);
  CHECK(at_start.threshold == Approx(1e-3 * 20));
}

TEST_CASE("a fault's outcome keeps when the search resumed apart from when the loop recovered", "[faults][recovery]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_faults.yaml", {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  const auto report = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(report);
  REQUIRE(report->fault_outcomes.size() == 3);
  for (const auto& o : report->fault_outcomes) {
    const auto& s = report->axes[o.axis];
    long resumed = o.spec.to;
    while (s.passed_through[resumed]) ++resumed;
    CHECK(o.search_resumed_at == resumed);
    CHECK(o.samples_to_resume == resumed - o.spec.to);
    const auto r =
        kbc::sim::tracking_recovery(s.output.data(), s.desired.data(), report->steps + 1, o.spec.from, o.spec.to);
    CHECK(o.recovered_at == r.recovered_at);
    CHECK(o.recovery_threshold == r.threshold);
    CHECK(o.recovered_at >= o.spec.to);
  }
}
