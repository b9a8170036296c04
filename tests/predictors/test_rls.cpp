// RLS and the self-tuning predictor against the closed loop of the paper's linear example.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hand_set_model.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/oracle.hpp"
#include "kbc/predictors/rls.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "paper_loop.hpp"

namespace {
// Closed loop with u = kp (r - y): y(k) = (a1 - b1 kp) y(k-1) + (a2 - b2 kp) y(k-2) + b1 kp r(k-1) + b2 kp r(k-2).
std::array<double, 4> closed_loop_coefficients() {
  const auto m = paper_loop();
  return {m.a[0] - m.b[0] * m.kp, m.a[1] - m.b[1] * m.kp, m.b[0] * m.kp, m.b[1] * m.kp};
}
}  // namespace

TEST_CASE("RLS recovers the closed-loop ARX coefficients of the linear example from noise-free data", "[rls]") {
  kbc::ArxServo loop(paper_loop());
  auto state = loop.make_state();
  kbc::Rls rls(4, {1.0, 1e6, 1e12});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> reference(-10, 10);
  double y_prev2 = 0, y_prev = 0, r_prev2 = 0, r_prev = 0;
  for (int k = 0; k < 200; ++k) {
    double y = 0;
    loop.output(*state, &y);
    if (k >= 2) {
      kbc::RlsVector phi(4);
      phi << y_prev, y_prev2, r_prev, r_prev2;
      rls.update(phi, y);
    }
    const double r = reference(rng);
    loop.step(*state, &r);
    y_prev2 = y_prev;
    y_prev = y;
    r_prev2 = r_prev;
    r_prev = r;
  }
  const auto expected = closed_loop_coefficients();
  for (int i = 0; i < 4; ++i) CHECK(rls.theta()[i] == Approx(expected[i]).margin(1e-7));
  // The identified loop is the documented stable one: poles 0.423 and -0.924.
  const double a1 = rls.theta()[0], a2 = rls.theta()[1];
  const double disc = std::sqrt(a1 * a1 + 4 * a2);
  CHECK((a1 + disc) / 2 == Approx(0.423).margin(1e-3));
  CHECK((a1 - disc) / 2 == Approx(-0.924).margin(1e-3));
}

TEST_CASE("RLS with forgetting < 1 and a constant regressor keeps its covariance bounded", "[rls]") {
  kbc::Rls rls(2, {0.9, 100, 1e4});
  kbc::RlsVector phi(2);
  phi << 1.0, 1.0;  // no excitation in the direction (1, -1): P grows there without a bound
  for (int k = 0; k < 5000; ++k) rls.update(phi, 2.0);
  CHECK(rls.covariance().trace() <= Approx(1e4));
  CHECK(std::isfinite(rls.theta()[0]));
  CHECK(rls.theta()[0] + rls.theta()[1] == Approx(2.0).margin(1e-9));
}

TEST_CASE("the self-tuning predictor predicts the next output exactly once identified, and is affine in the reference",
          "[predictor]") {
  kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  kbc::SelfTuningOptions options;
  options.rls.initial_covariance = 1e6;
  kbc::SelfTuningPredictor predictor(1, options);
  auto state = predictor.make_state();
  drive_paper_loop(loop, *plant, predictor, *state, 5, 100, 0.0, [&](int k, double applied) {
    if (k <= 20) return;
    REQUIRE(predictor.ready(*state, 0));
    const double predicted = predictor.predict(*state, 0, applied);
    CHECK(predicted == Approx(output_ahead(loop, *plant, applied)).margin(1e-6));
    // Affine: equal steps in the reference give equal steps in the prediction, of size b1 kp.
    const double g1 = predictor.predict(*state, 0, applied + 1) - predicted;
    const double g2 = predictor.predict(*state, 0, applied + 2) - predictor.predict(*state, 0, applied + 1);
    CHECK(g1 == Approx(g2).epsilon(1e-12));
    CHECK(g1 == Approx(closed_loop_coefficients()[2]).margin(1e-6));
  });
}

TEST_CASE("eq. (6) scales the first prediction by Xr/Xd and falls back to the affine increment where Xd = 0",
          "[predictor]") {
  kbc::SelfTuningOptions options;
  options.iteration = kbc::IterationRule::eq6;
  options.warmup = 1;
  HandSetPredictor hand_set(options, 0.5, 0.0, 0.8, 0.0);  // y(k+1) = 0.5 y(k) + 0.8 r(k)
  auto& [predictor, state, axis] = hand_set;
  axis.outputs[0] = 2.0;
  double nominal = 4.0;
  predictor.begin_sample(*state, &nominal);
  const double first = 0.5 * 2.0 + 0.8 * 4.0;
  CHECK(predictor.predict(*state, 0, 4.0) == Approx(first));
  CHECK(predictor.predict(*state, 0, 6.0) == Approx(first * 6.0 / 4.0));
  nominal = 0.0;
  predictor.begin_sample(*state, &nominal);
  const double at_zero = predictor.predict(*state, 0, 1.5);
  CHECK(std::isfinite(at_zero));
  CHECK(at_zero == Approx(0.5 * 2.0 + 0.8 * 1.5));
}

TEST_CASE("an axis is not trusted before its warm-up, so the controller passes Xd through", "[predictor]") {
  kbc::SelfTuningPredictor predictor(1, {});
  auto state = predictor.make_state();
  double y = 0, r = 1;
  predictor.observe(*state, &y, &y);
  predictor.begin_sample(*state, &r);
  CHECK_FALSE(predictor.ready(*state, 0));
}

// A host that builds a predictor with options out of range gets an exception naming them, not a crash
// inside the control step (horizon 0 indexed before an array; order 50 overran the fixed-size RLS).
TEST_CASE("predictors refuse options out of range at construction with std::invalid_argument", "[rls][options]") {
  kbc::SelfTuningOptions zero_horizon;
  zero_horizon.horizon = 0;
  CHECK_THROWS_WITH(kbc::SelfTuningPredictor(1, zero_horizon), Catch::Contains("horizon must be between 1 and 8"));
  kbc::SelfTuningOptions order_50;
  order_50.output_order = 50;
  CHECK_THROWS_WITH(kbc::SelfTuningPredictor(1, order_50), Catch::Contains("output_order must be between 1 and 6"));
  kbc::SelfTuningOptions too_many;  // 6 + 6: more than max_rls_parameters
  too_many.output_order = 6;
  too_many.input_order = 6;
  CHECK_THROWS_WITH(kbc::SelfTuningPredictor(1, too_many), Catch::Contains("at most 8 parameters"));
  kbc::SelfTuningOptions late;
  late.delay = 2;
  CHECK_THROWS_AS(kbc::SelfTuningPredictor(1, late), std::invalid_argument);
  kbc::SelfTuningOptions bad_rls;
  bad_rls.rls.forgetting = 0;
  CHECK_THROWS_WITH(kbc::SelfTuningPredictor(1, bad_rls), Catch::Contains("forgetting must be in (0, 1]"));
  CHECK(kbc::SelfTuningPredictor::problems(1, kbc::SelfTuningOptions{}).empty());
  CHECK_NOTHROW(kbc::SelfTuningPredictor(2, kbc::SelfTuningOptions{}));
  kbc::RlsOptions nan_p0;
  nan_p0.initial_covariance = std::nan("");
  CHECK_THROWS_AS(kbc::Rls(2, nan_p0), std::invalid_argument);
  CHECK_THROWS_AS(kbc::Rls(9, kbc::RlsOptions{}), std::invalid_argument);
  CHECK_THROWS_AS(kbc::OraclePredictor(nullptr, 1), std::invalid_argument);
}
