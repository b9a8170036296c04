// Faults inside the loop: each is detected, the controller falls back to the servo as it was (Xd
// passed through), reports it, and resumes when the fault clears. MS over the fault is compared with
// the servo alone over the same samples.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "kbc/predictors/rls.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

kbc::sim::RunReport run(const std::string& scenario, const std::vector<kbc::sim::Override>& overrides = {}) {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(scenario, overrides, d);
  INFO(d.format());
  REQUIRE(s);
  auto r = kbc::sim::run_scenario(*s, {}, d);
  INFO(d.format());
  REQUIRE(r);
  return *r;
}

void check_outcomes(const kbc::sim::RunReport& report) {
  REQUIRE(!report.fault_outcomes.empty());
  for (const auto& o : report.fault_outcomes) {
    INFO(o.spec.kind << " at " << o.spec.from << ": MS " << o.ms_kbc << " vs servo alone " << o.ms_baseline
                     << ", recovered after " << o.samples_to_recover);
    CHECK(o.samples_to_recover >= 0);
    CHECK(o.samples_to_recover <= 10);
    CHECK(o.ms_kbc <= o.ms_baseline * 1.05);  // never worse than the servo alone over the same samples
    const auto& axis = report.axes[o.axis];
    for (long k = o.spec.from; k < o.spec.to; ++k) {
      CHECK(axis.passed_through[k]);
      CHECK(axis.reference[k] == axis.desired[k]);
    }
  }
}
}  // namespace

TEST_CASE("a NaN measurement, a spike outside the output range and a NaN prediction each fall back and recover",
          "[faults]") {
  const auto report = run(source("scenarios/paper_linear_faults.yaml"));
  CHECK(report.fault_counts.at("measurement") == 5 + 2);
  CHECK(report.fault_counts.at("predictor") == 5);
  check_outcomes(report);
  // Outside the faults the search runs: far better than the servo alone over the whole run.
  CHECK(report.axes[0].ms_baseline / report.axes[0].ms_kbc > 10);
}

// A sensor stuck at 15 for 200 samples, inside the output range. Learning from the stuck readings
// (predictor.stale_gate: false, and trust: naive, whose gate lets the failed model on: the window rule's
// relearns it at the recurring outliers, and the swing lasts 5 samples), the search resumes 22 samples
// after it with a model learnt from them, and the loop swings until the model relearns (a few samples: the first
// lasting error after an outlier resets its covariance; ±55 for about 20 samples before that rule); the stale gate
// (the default) learns nothing from them, and the search resumes without a swing. "Recovered" is when |X − Xd| is back
// at its level before the fault (within max(2 × its RMS over the 20 samples before, 1e-3 of max |Xd|) for 20 samples in
// a row), computed here from the series alone.
TEST_CASE("recovery from a stuck sensor is when the tracking error is back at its level, not when the search resumes",
          "[faults][recovery]") {
  const auto report = run(source("scenarios/paper_linear_sine.yaml"),
                          {{"steps", "500"},
                           {"controller.output_range", "[-1000, 1000]"},
                           {"faults", "[{kind: measurement_spike, from: 100, to: 300, value: 15}]"},
                           {"predictor.stale_gate", "false"},
                           {"predictor.trust", "naive"}});
  REQUIRE(report.fault_outcomes.size() == 1);
  const auto& o = report.fault_outcomes[0];
  const auto& s = report.axes[0];
  auto error = [&](long k) { return std::fabs(s.output[k] - s.desired[k]); };
  double sum = 0, max_desired = 1;
  for (long k = 80; k < 100; ++k) sum += error(k) * error(k);
  for (long k = 0; k <= report.steps; ++k) max_desired = std::max(max_desired, std::fabs(s.desired[k]));
  const double band = std::max(2 * std::sqrt(sum / 20), 1e-3 * max_desired);
  long resumed = 300;
  while (s.passed_through[resumed]) ++resumed;
  long swing_end = resumed;  // the last sample outside the band after the search resumed
  for (long k = resumed; k < resumed + 100; ++k)
    if (error(k) > band) swing_end = k;
  INFO("searched again at " << resumed << ", outside the band until " << swing_end << ", recovered_at "
                            << o.recovered_at);
  CHECK(swing_end > resumed);  // the swing this test is about (the model relearns at the first lasting error: short)
  CHECK(o.recovered_at == swing_end + 1);
  CHECK(o.samples_to_recover == o.recovered_at - 300);
  for (long k = o.recovered_at; k < o.recovered_at + 20; ++k) CHECK(error(k) <= band);
  double swing_sum = 0;  // the swing counts in the MS over the fault: from its start to the recovery
  for (long k = 100; k <= o.recovered_at; ++k) swing_sum += error(k) * error(k);
  CHECK(o.ms_kbc == Approx(swing_sum / static_cast<double>(o.recovered_at - 100 + 1)));

  const auto gated = run(source("scenarios/paper_linear_sine.yaml"),
                         {{"steps", "500"},
                          {"controller.output_range", "[-1000, 1000]"},
                          {"faults", "[{kind: measurement_spike, from: 100, to: 300, value: 15}]"}});
  REQUIRE(gated.fault_outcomes.size() == 1);
  const auto& g = gated.axes[0];
  long again = 300;
  while (g.passed_through[again]) ++again;
  double worst = 0;
  // From d + 1 samples after the search resumes (the first reference it chose has reached the output).
  for (long k = again + 2; k < again + 100; ++k) worst = std::max(worst, std::fabs(g.output[k] - g.desired[k]));
  INFO("stale gate: searched again at " << again << ", largest |X - Xd| after " << worst);
  CHECK(worst <= band);  // no swing
  CHECK(gated.fault_outcomes[0].ms_kbc <= gated.fault_outcomes[0].ms_baseline);
}

TEST_CASE("a measurement spike that passes the range check does not corrupt the model for good", "[faults]") {
  // Without an output range, 1e6 reaches the predictor: its outlier gate refuses to learn from it and
  // treats it as a missing measurement, so Xd is passed through until the history refills.
  const auto report =
      run(source("scenarios/paper_linear_faults.yaml"), {{"controller.output_range", "[-1e300, 1e300]"}});
  CHECK(report.axes[0].ms_baseline / report.axes[0].ms_kbc > 2.69);
  bool searched_at_end = false;
  for (long k = report.steps - 20; k < report.steps; ++k)
    searched_at_end = searched_at_end || !report.axes[0].passed_through[k];
  CHECK(searched_at_end);
}

TEST_CASE("a host callback that throws is caught inside the step: that sample passes Xd through", "[faults]") {
  const auto report =
      run(source("scenarios/paper_linear_narrow_bounds.yaml"),
          {{"controller.parameters.bound_action", "2"}, {"faults", "[{kind: host_throw, from: 0, to: 400}]"}});
  REQUIRE(report.fault_counts.count("host_function") == 1);
  CHECK(report.fault_counts.at("host_function") > 0);
  CHECK(report.operator_requests == 0);  // every call threw
  const auto& axis = report.axes[0];
  for (long k = 0; k < report.steps; ++k)
    if (!axis.faults.empty() && axis.faults[k] == kbc::Fault::host_function)
      CHECK(axis.reference[k] == axis.desired[k]);
  CHECK(axis.ms_kbc <= axis.ms_baseline);
}

TEST_CASE("a rule base that would fire forever stops at the firing cap and the best augment so far is used",
          "[faults]") {
  // A copy of rules/paper.yaml with one more rule that keeps changing the node it matches.
  std::ifstream in(source("rules/paper.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string runaway = text.str() +
                              "\n  - name: spin\n    group: search\n    salience: 50\n    match: {n: node}\n"
                              "    if: n.done == 0\n    then:\n      - set: {n.back: n.back + 1}\n";
  const std::string dir = "/tmp/kbc_test_runaway";
  std::system(("mkdir -p " + dir + "/rules " + dir + "/scenarios").c_str());
  std::ofstream(dir + "/rules/paper.yaml") << runaway;
  std::ifstream scenario_in(source("scenarios/paper_linear_sine.yaml"));
  std::stringstream scenario;
  scenario << scenario_in.rdbuf();
  std::ofstream(dir + "/scenarios/sine.yaml") << scenario.str();
  const auto report = run(dir + "/scenarios/sine.yaml", {{"controller.max_firings", "50"}});
  CHECK(report.firings_max == 50);
  CHECK(report.firing_cap_samples > 250);
  CHECK(report.fault_counts.at("runaway") == report.firing_cap_samples);
  // The search never got going: the best augment is the root's c = 0, the servo as it was.
  CHECK(report.axes[0].ms_kbc == Approx(report.axes[0].ms_baseline).epsilon(1e-9));
}

TEST_CASE("RLS that would diverge is reset: the last finite estimate is kept and P restarts at p0 I", "[faults][rls]") {
  kbc::Rls rls(2, {1e-300, 1e10, kbc::max_covariance_limit});  // a forgetting factor so small that P overflows
  kbc::RlsVector phi(2);
  phi << 1.0, 2.0;
  const kbc::RlsVector before = rls.theta();
  rls.update(phi, 3.0);
  CHECK(rls.resets() == 1);
  CHECK(rls.theta().allFinite());
  CHECK(rls.theta() == before);
  CHECK(rls.covariance().trace() == Approx(2e10));
}

TEST_CASE("a per-sample time budget read from the host's clock is never exceeded: past it the best c so far is used",
          "[faults][deadline]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_sine.yaml"), {}, d);
  REQUIRE(scenario);
  // A clock that advances one unit per reading: a budget of 6 allows about six firings per sample.
  auto ticks = std::make_shared<double>(0.0);
  scenario->controller.clock = [ticks] { return *ticks += 1.0; };
  scenario->controller.time_budget = 6;
  auto report = kbc::sim::run_scenario(*scenario, {}, d);
  INFO(d.format());
  REQUIRE(report);
  REQUIRE(report->fault_counts.count("deadline") == 1);
  const long misses = report->fault_counts.at("deadline");
  CHECK(misses > 200);  // the paper's search needs about 16 firings a sample
  CHECK(report->firings_max <= 7);
  CHECK(report->firing_cap_samples == misses);
  // The best augment so far is still far better than the servo alone.
  CHECK(report->axes[0].ms_baseline / report->axes[0].ms_kbc > 2.69);

  scenario->controller.time_budget = 1e9;  // a budget that is never reached changes nothing
  auto relaxed = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(relaxed);
  CHECK(relaxed->fault_counts.count("deadline") == 0);
}

TEST_CASE(
    "RLS windup: a forgetting factor of 0.8 under a mostly constant reference with noise does not make the loop worse",
    "[faults][rls]") {
  const std::vector<kbc::sim::Override> windup = {
      {"predictor.forgetting", "0.8"}, {"trajectory", "{type: step, amplitude: 10, period: 1000}"}, {"steps", "2000"}};
  const auto guarded = run(source("scenarios/paper_linear_noise.yaml"), windup);
  INFO("MS " << guarded.axes[0].ms_kbc << " vs servo alone " << guarded.axes[0].ms_baseline);
  CHECK(guarded.axes[0].ms_kbc < guarded.axes[0].ms_baseline / 5);  // the default trace bound holds P at p0 n
  auto unbounded = windup;
  unbounded.push_back({"predictor.covariance_limit", "1e15"});
  const auto supervised = run(source("scenarios/paper_linear_noise.yaml"), unbounded);
  // The wound-up model's gain at the horizon collapses beside its gain beyond it: horizon_too_short passes Xd through.
  CHECK(supervised.axes[0].ms_kbc <= supervised.axes[0].ms_baseline);
  unbounded.push_back({"controller.parameters.supervise", "0"});
  const auto wound_up = run(source("scenarios/paper_linear_noise.yaml"), unbounded);
  CHECK(wound_up.axes[0].ms_kbc > wound_up.axes[0].ms_baseline);  // without either, P winds up: worse than the servo
}

// The controller's predict(axis, augment) answers NaN for an axis that is not a whole number naming
// one of the controller's axes, so a rule that computes the axis wrongly searches nothing (the node
// keeps c = 0 and Xr = Xd) instead of predicting some other axis.
TEST_CASE("predict with an axis that is no axis of the controller answers NaN, so nothing is searched", "[faults]") {
  const std::string dir = "/tmp/kbc_test_predict_axis";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  std::ifstream in(source("rules/paper.yaml"));
  std::stringstream original;
  original << in.rdbuf();
  const std::string root = "n.e: predict(n.axis, 0) - n.target";
  for (const char* axis : {"n.axis", "n.axis + 0.5", "n.axis - 1", "n.axis + 1", "n.axis + 1e-9"}) {
    std::string text = original.str();
    const auto at = text.find(root);
    REQUIRE(at != std::string::npos);
    text.replace(at, root.size(), std::string("n.e: predict(") + axis + ", 0) - n.target");
    std::ofstream(dir + "/rules.yaml") << text;
    const auto report =
        run(source("scenarios/paper_linear_sine.yaml"), {{"controller.rules", dir + "/rules.yaml"}, {"steps", "60"}});
    const auto& a = report.axes[0];
    int searched = 0;
    for (long k = 0; k < report.steps; ++k) searched += a.reference[k] != a.desired[k];
    INFO("predict(" << axis << ", 0)");
    if (std::string(axis) == "n.axis") CHECK(searched > 30);  // the paper's search, once the predictor is ready
    else CHECK(searched == 0);
  }
}
