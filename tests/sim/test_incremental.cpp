// The self-tuning predictor's incremental model (predictor.model: incremental): the ARX identified in
// the increments ΔX, ΔXr and summed onto X(k), which rejects a constant output offset that the plain
// (positional) ARX without a constant term cannot represent.
#include <catch2/catch.hpp>
#include <cmath>

#include "hand_set_model.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/runner.hpp"
#include "paper_loop.hpp"

namespace {

// The paper's linear loop, measured with a constant offset on its output (a sensor bias, or the
// steady effect of a wrong gravity torque): returns the largest |d-step prediction error| over the
// samples after the first 40, with a random reference so the model is identifiable.
double worst_prediction_error(kbc::ModelForm model, double offset, int horizon = 1) {
  kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  kbc::SelfTuningOptions options;
  options.model = model;
  options.horizon = horizon;
  options.rls.initial_covariance = 1e6;
  kbc::SelfTuningPredictor predictor(1, options);
  auto state = predictor.make_state();
  double worst = 0;
  drive_paper_loop(loop, *plant, predictor, *state, 11, 150, offset, [&](int k, double applied) {
    if (k <= 40) return;
    REQUIRE(predictor.ready(*state, 0));
    const double predicted = predictor.predict(*state, 0, applied);
    const double truth = output_ahead(loop, *plant, applied, horizon);  // the reference held `horizon` samples
    worst = std::max(worst, std::fabs(predicted - (truth + offset)));
  });
  return worst;
}

}  // namespace

TEST_CASE("the incremental model predicts a loop with a constant output offset exactly; the positional ARX does not",
          "[predictor]") {
  CHECK(worst_prediction_error(kbc::ModelForm::incremental, 3.0) < 1e-6);
  CHECK(worst_prediction_error(kbc::ModelForm::incremental, 3.0, 2) < 1e-6);  // iterated d = 2 steps
  CHECK(worst_prediction_error(kbc::ModelForm::incremental, 0.0) < 1e-6);
  // Without a constant term the positional model cannot represent the offset: it stays biased.
  CHECK(worst_prediction_error(kbc::ModelForm::positional, 0.0) < 1e-6);
  CHECK(worst_prediction_error(kbc::ModelForm::positional, 3.0) > 1e-2);
}

TEST_CASE("the incremental model sums the predicted increments onto X(k) and is affine in the reference",
          "[predictor]") {
  kbc::SelfTuningOptions options;
  options.model = kbc::ModelForm::incremental;
  options.warmup = 1;
  HandSetPredictor one_step(options, 0.5, 0.0, 0.8, 0.0);  // ΔX(k+1) = 0.5 ΔX(k) + 0.8 ΔXr(k)
  auto& [predictor, state, axis] = one_step;
  axis.outputs[0] = 2.0;     // X(k)
  axis.outputs[1] = 1.0;     // X(k-1)
  axis.references[0] = 3.0;  // Xr(k-1)
  double nominal = 4.0;
  predictor.begin_sample(*state, &nominal);
  CHECK(predictor.predict(*state, 0, 4.0) == Approx(2.0 + 0.5 * (2.0 - 1.0) + 0.8 * (4.0 - 3.0)));
  CHECK(predictor.predict(*state, 0, 6.0) - predictor.predict(*state, 0, 5.0) == Approx(0.8));

  // Two steps with Xr held: ΔXr(k+1) = 0, so X̂(k+2) = X̂(k+1) + 0.5 ΔX̂(k+1).
  options.horizon = 2;
  HandSetPredictor two_steps(options, 0.5, 0.0, 0.8, 0.0);
  auto& [two, state2, axis2] = two_steps;
  axis2.outputs = axis.outputs;
  axis2.references = axis.references;
  two.begin_sample(*state2, &nominal);
  const double first_increment = 0.5 * 1.0 + 0.8 * 1.0;
  CHECK(two.predict(*state2, 0, 4.0) == Approx(2.0 + first_increment + 0.5 * first_increment));
}

TEST_CASE("the incremental model's default warm-up waits one sample more: an increment reads one more output",
          "[predictor]") {
  kbc::SelfTuningOptions incremental;
  incremental.model = kbc::ModelForm::incremental;
  CHECK(kbc::SelfTuningPredictor(1, incremental).options().warmup ==
        kbc::SelfTuningPredictor(1, {}).options().warmup + 1);
}

TEST_CASE("predictor.model selects the model form in a scenario", "[predictor][scenario]") {
  const std::string file = std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml";
  kbc::Diagnostics diagnostics;
  auto plain = kbc::sim::load_scenario(file, {}, diagnostics);
  auto incremental = kbc::sim::load_scenario(file, {{"predictor.model", "incremental"}}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(plain);
  REQUIRE(incremental);
  CHECK(plain->predictor.self_tuning.model == kbc::ModelForm::positional);
  CHECK(incremental->predictor.self_tuning.model == kbc::ModelForm::incremental);
  CHECK_FALSE(kbc::sim::load_scenario(file, {{"predictor.model", "differenced"}}, diagnostics));
}
