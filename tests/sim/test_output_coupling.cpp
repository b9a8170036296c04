// predictor.coupling: outputs (issue 23, the arm with an inaccurate servo model): each axis's model also
// takes the other axes' measured output increments, their targets over the horizon. What it does on the arm
// (q2 is pushed by q1's acceleration), what the predictor predicts from a hand-made model, and the key's
// bad values, each reported at its place.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {

std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

// The MS of the inaccurate arm's joints over the first 200 samples of its joint moves, servo alone and under
// kbc, with the nominal prior and the constant term, and these overrides.
std::vector<kbc::sim::AxisSeries> arm_moves(std::vector<kbc::sim::Override> overrides) {
  overrides.push_back({"predictor.prior", "nominal"});
  overrides.push_back({"predictor.offset", "true"});
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/heldout/arm_inaccurate_moves.yaml"), overrides, d);
  INFO(d.format());
  REQUIRE(scenario);
  scenario->steps = 200;
  auto report = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(report);
  REQUIRE(report->axes.size() == 2);
  return report->axes;
}

std::string load_errors(const std::string& predictor) {
  const std::string dir = "/tmp/kbc_test_output_coupling_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/arm.yaml";
  std::ofstream(path) << "steps: 20\nsample_time: 0.01\nplant: {type: two_link_arm}\n"
                         "servo: {type: computed_torque, kp: 986.96, kd: 62.83}\n"
                         "trajectory:\n  q1: {type: sine, amplitude: 0.5, period: 1}\n"
                         "  q2: {type: sine, amplitude: 0.5, period: 1}\n"
                      << predictor << "\ncontroller:\n  rules: " << source("rules/paper.yaml")
                      << "\n  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}\n";
  kbc::Diagnostics d;
  const auto scenario = kbc::sim::load_scenario(path, {}, d);
  CHECK_FALSE(scenario);
  return d.format();
}

}  // namespace

TEST_CASE("coupling: outputs predicts the inaccurate arm's q2 from q1's motion: its MS a third of the model without",
          "[coupling][arm]") {
  const auto without = arm_moves({});
  const auto with = arm_moves({{"predictor.coupling", "outputs"}});
  INFO("q2 MS kbc: without " << without[1].ms_kbc << ", with " << with[1].ms_kbc << " (servo alone "
                             << with[1].ms_baseline << ")");
  CHECK(with[1].ms_kbc < 8e-7);  // 4.8e-7 (x7994); without, 1.4e-6 (x2762)
  CHECK(with[1].ms_kbc < 0.5 * without[1].ms_kbc);
  CHECK(with[0].ms_kbc < 1.05 * without[0].ms_kbc);  // q1, which q2 hardly pushes, no worse (x14680)
}

TEST_CASE("coupling: outputs predicts from the other axis's readings and, over the horizon, its targets",
          "[coupling]") {
  kbc::SelfTuningOptions o;
  o.output_order = 1;
  o.input_order = 1;
  o.horizon = 2;
  o.output_coupling = true;
  o.prior = {{0.5, 0.5, 0.0}, {0.5, 0.5, -2.0}};  // X(k) = ½X(k−1) + ½Xr(k−1) (− 2 ΔX_other(k) on axis 1)
  const kbc::SelfTuningPredictor p(2, o);
  CHECK(kbc::self_tuning_parameters(2, o) == 3);
  auto state = p.make_state();
  const double y0[2] = {1.0, 0.0};
  p.observe(*state, y0, y0);  // both at rest: axis 0 at 1, axis 1 at 0
  const double targets[2] = {1.4, 0.0};
  p.expect_outputs(*state, targets);  // axis 0 is driven to 1.4 at k + 2; Xd(k + 1) is not known yet
  const double nominal[2] = {1.0, 0.0};
  p.begin_sample(*state, nominal);
  // Axis 1 with its reference 0: X(k+1) = 0 − 2·(X0(k+1) − X0(k)) = 0 (X0(k+1) taken as X0(k), none known),
  // X(k+2) = ½·0 + ½·0 − 2·(1.4 − 1) = −0.8.
  CHECK(p.predict(*state, 1, 0.0) == Approx(-0.8).margin(1e-12));
  CHECK(p.predict(*state, 0, 1.0) == Approx(1.0).margin(1e-12));  // axis 0's cross weight is 0
  // The next sample knows Xd(k+1) = 1.2 from the last target: X(k+1) = −2·(1.2 − 1) = −0.4,
  // X(k+2) = ½(−0.4) − 2·(1.6 − 1.2) = −1.0.
  const double next[2] = {1.6, 0.0};
  const double targets_before[2] = {1.2, 0.0};
  auto fresh = p.make_state();
  p.observe(*fresh, y0, y0);
  p.expect_outputs(*fresh, targets_before);
  p.begin_sample(*fresh, nominal);
  p.observe(*fresh, y0, nominal);
  p.expect_outputs(*fresh, next);
  p.begin_sample(*fresh, nominal);
  CHECK(p.predict(*fresh, 1, 0.0) == Approx(-1.0).margin(1e-12));
}

TEST_CASE("coupling's bad values are reported at their place", "[coupling][scenario]") {
  CHECK_THAT(load_errors("predictor: {type: self_tuning, horizon: 2, coupling: output}"),
             Catch::Contains(":8:54: error: predictor.coupling must be false, true or references") &&
                 Catch::Contains("did you mean 'outputs'"));
  CHECK_THAT(load_errors("predictor: {type: self_tuning, horizon: 2, coupling: 3}"),
             Catch::Contains(":8:54: error: predictor.coupling must be"));
  CHECK_THAT(load_errors("predictor: {type: self_tuning, horizon: 2, coupling: outputs, input_order: 3, offset: true}"),
             Catch::Contains("must be at most 8 parameters; these need 9"));
  CHECK_THAT(load_errors("predictor: {type: self_tuning, horizon: 2, coupling: outputs, prior: [0.5, 0.5, 0.5]}"),
             Catch::Contains("predictor.prior has 3 numbers; the model has 6 parameters (output_order 2 + "
                             "input_order 2 + input_order x 1 outputs)"));
}
