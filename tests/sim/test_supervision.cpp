// The supervision level: the controller's monitor facts (what it measured of the loop) and the alarm
// rules of rules/paper.yaml that act on them; and what `kbc validate` tells of a known loop.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/loop_check.hpp"
#include "kbc/sim/runner.hpp"

namespace {
kbc::sim::RunReport run_case(const std::string& file, const std::vector<kbc::sim::Override>& overrides = {}) {
  kbc::Diagnostics diagnostics;
  auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/" + file, overrides, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(scenario);
  auto report = kbc::sim::run_scenario(*scenario, {}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(report);
  return *report;
}

double improvement(const kbc::sim::RunReport& r) { return r.axes.at(0).ms_baseline / r.axes.at(0).ms_kbc; }

std::uint64_t counter(const kbc::sim::RunReport& r, const std::string& name) {
  return r.counters.count(name) ? r.counters.at(name) : 0;
}
}  // namespace

TEST_CASE("a loop of negative gain: the supervision rules turn the search around, and it tracks", "[supervision]") {
  const auto report = run_case("tests/supervision/negative_gain.yaml");
  INFO("improvement " << improvement(report));
  CHECK(counter(report, "supervision_direction") >= 1);
  CHECK(improvement(report) >= 50);  // after turn_after samples of the wrong way
  const auto off = run_case("tests/supervision/negative_gain.yaml", {{"controller.parameters.supervise", "0"}});
  CHECK(counter(off, "supervision_direction") == 0);
  CHECK(improvement(off) <= 1.0 + 1e-9);  // without them the search only ever hits the bound
}

TEST_CASE("on the shipped sine the supervision rules never fire: the run is the paper's search", "[supervision]") {
  const auto on = run_case("scenarios/paper_linear_sine.yaml");
  const auto off = run_case("scenarios/paper_linear_sine.yaml", {{"controller.parameters.supervise", "0"}});
  CHECK(counter(on, "supervision_disengaged") == 0);
  CHECK(counter(on, "supervision_direction") == 0);
  CHECK(on.axes.at(0).ms_kbc == off.axes.at(0).ms_kbc);
  for (long k = 0; k < on.steps; ++k) CHECK(on.axes.at(0).supervision[k] == 0);
}

TEST_CASE("the servo-alone estimate follows the servo alone: exactly with the oracle, closely with the model",
          "[supervision]") {
  for (const char* predictor : {"oracle", "self_tuning"}) {
    const auto report = run_case("scenarios/paper_linear_sine.yaml", {{"predictor.type", predictor}});
    const auto& s = report.axes.at(0);
    double worst = 0;
    for (long k = 20; k < report.steps; ++k)
      worst = std::max(worst, std::fabs(s.servo_alone[k] - s.baseline_output[k]));
    INFO(predictor << ": largest |servo_alone - baseline| " << worst);
    CHECK(worst <= (std::string(predictor) == "oracle" ? 1e-9 : 0.05));
  }
}

TEST_CASE("a loop that does worse than the servo alone is passed through, and tried again later", "[supervision]") {
  // With horizon_too_short and unstable_inverse kept out of it (a ratio and a zero no model reaches), the
  // search harms and is stopped.
  const auto report =
      run_case("tests/supervision/delay_beyond_horizon.yaml",
               {{"controller.parameters.horizon_ratio", "1e-9"}, {"controller.parameters.zero_limit", "1e9"}});
  CHECK(counter(report, "supervision_disengaged") >= 1);
  CHECK(counter(report, "supervision_reengaged") >= 1);
  long supervised = 0;
  for (long k = 0; k < report.steps; ++k) supervised += report.axes.at(0).supervision[k] == 1;
  CHECK(supervised > 0);
}

TEST_CASE("check_loop: the delay beyond the horizon and the unstable inverse of a known plant", "[supervision]") {
  auto load = [](const std::string& file) {
    kbc::Diagnostics diagnostics;
    auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/" + file, {}, diagnostics);
    REQUIRE(scenario);
    return kbc::sim::check_loop(*scenario->subsystem, scenario->predictor.horizon).at(0);
  };
  const auto paper = load("scenarios/paper_linear_sine.yaml");
  CHECK(paper.delay == 1);
  CHECK(paper.inverse_stable);
  const auto noisy = load("scenarios/paper_linear_noise.yaml");
  CHECK(noisy.inverse_stable);
  const auto delayed = load("tests/supervision/delay_beyond_horizon.yaml");
  CHECK(delayed.delay == 2);
  const auto nmp = load("tests/supervision/unstable_inverse.yaml");
  CHECK(nmp.delay == 1);
  CHECK_FALSE(nmp.inverse_stable);
}

TEST_CASE("a loop whose delay exceeds the horizon is passed through before the search slams it", "[supervision]") {
  // The model's gain at the horizon is a small part of its gain one sample later (gain_beyond): the
  // search would push c to a bound for an effect that only shows after the horizon.
  const auto report = run_case("tests/supervision/delay_beyond_horizon.yaml");
  INFO("improvement " << improvement(report));
  CHECK(counter(report, "supervision_horizon") >= 1);
  CHECK(improvement(report) >= 1.0);
  long horizon = 0;
  for (long k = 0; k < report.steps; ++k) horizon += report.axes.at(0).supervision[k] == 2;
  CHECK(horizon > report.steps / 2);
}

TEST_CASE("a stuck reading is not learned from, and the model proves itself again after it", "[supervision]") {
  const auto report = run_case("tests/supervision/sensor_stuck.yaml");
  INFO("improvement " << improvement(report));
  CHECK(improvement(report) >= 2.0);
  const auto& axis = report.axes.at(0);
  long engaged_in_window = 0, slammed_after = 0;
  for (long k = 200; k < 350; ++k) engaged_in_window += axis.augment[k] != 0.0;
  for (long k = 350; k < 400; ++k) slammed_after += std::fabs(axis.augment[k]) > 25;
  CHECK(engaged_in_window == 0);  // passed through while the reading is stuck
  CHECK(slammed_after == 0);      // and no model learned from it drives c to the bound after
  // With no gate judging the readings (outlier_gate 0, the stale gate inside it) the stuck window is learned
  // from and the run is worse than the servo alone. (With only the stale gate off, the outlier gate's reset at
  // the first lasting error after an outlier now relearns the loop: x3.72.)
  const auto learning = run_case("tests/supervision/sensor_stuck.yaml", {{"predictor.outlier_gate", "0"}});
  INFO("learning from the stuck window: improvement " << improvement(learning));
  CHECK(improvement(learning) < 1.0);
  const auto reset = run_case("tests/supervision/sensor_stuck.yaml", {{"predictor.stale_gate", "false"}});
  CHECK(improvement(reset) >= 2.0);
}

TEST_CASE("an identified zero far outside the unit circle passes Xd through from the first trusted sample",
          "[supervision]") {
  const auto report = run_case("tests/supervision/delay_untold.yaml");
  INFO("improvement " << improvement(report));
  CHECK(counter(report, "supervision_zero") >= 1);
  CHECK(improvement(report) >= 1.0);
  const auto& axis = report.axes.at(0);
  for (long k = 0; k < report.steps; ++k) CHECK(std::fabs(axis.augment[k]) < 25);  // never slammed to a bound
  const auto off = run_case("tests/supervision/delay_untold.yaml", {{"controller.parameters.zero_limit", "1e9"}});
  INFO("without the zero test: improvement " << improvement(off));
  CHECK(improvement(off) < 1.0);
}

TEST_CASE("zero_radius: the largest |zero| of the identified input polynomial, with horizon = delay", "[supervision]") {
  kbc::SelfTuningOptions options;
  options.input_order = 3;
  const kbc::SelfTuningPredictor predictor(1, options);
  auto state = predictor.make_state();
  auto& rls = static_cast<kbc::SelfTuningState&>(*state).axes.at(0).rls;
  kbc::RlsVector theta(5);
  theta << 0.5, 0.1, 1.0, -0.5, -6.0;  // beta: z^2 - 0.5 z - 6 = (z - 2.7...)(z + 2.2...): roots (0.5 ± 4.924) / 2
  rls.set_theta(theta);
  CHECK(predictor.zero_radius(*state, 0) == Approx((0.5 + std::sqrt(24.25)) / 2).epsilon(1e-9));
  theta << 0.5, 0.1, 1.0, 0.0, 0.25;  // z^2 + 0.25: |zero| 0.5
  rls.set_theta(theta);
  CHECK(predictor.zero_radius(*state, 0) == Approx(0.5).epsilon(1e-9));
  options.horizon = 2;  // a held-input inverse over two samples: its poles are not these zeros
  const kbc::SelfTuningPredictor longer(1, options);
  auto other = longer.make_state();
  CHECK(std::isnan(longer.zero_radius(*other, 0)));
}
