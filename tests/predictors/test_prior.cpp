// A self-tuning model started from a prior (issue 23, "a prior model per axis"): trusted and exact from
// the first sample when the prior is the loop, gated only once it has a record of errors, distrusted and
// relearned when the prior is wrong.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "paper_loop.hpp"

namespace {
// The paper loop's closed loop from reference to output, by hand: y(k) = a1 y(k-1) + a2 y(k-2) + b1 u(k-1) +
// b2 u(k-2) with u = kp (r - y) is y(k) = (a1 - kp b1) y(k-1) + (a2 - kp b2) y(k-2) + kp b1 r(k-1) + kp b2 r(k-2).
const std::vector<double> paper_closed_loop = {0.45181 - 20.9 * 0.04560, 0.47546 - 20.9 * 0.00404, 20.9 * 0.04560,
                                               20.9 * 0.00404};

kbc::SelfTuningOptions with_prior(std::vector<double> theta) {
  kbc::SelfTuningOptions options;
  options.prior = {std::move(theta)};
  return options;
}
}  // namespace

TEST_CASE("a model started from the exact prior predicts the noise-free loop exactly from sample 0", "[prior]") {
  const kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  const kbc::SelfTuningPredictor predictor(1, with_prior(paper_closed_loop));
  auto state = predictor.make_state();
  int ready = 0, exact = 0;
  drive_paper_loop(loop, *plant, predictor, *state, 11, 60, 0.0, [&](int, double reference) {
    if (!predictor.ready(*state, 0)) return;
    ++ready;
    if (std::fabs(predictor.predict(*state, 0, reference) - output_ahead(loop, *plant, reference)) < 1e-9) ++exact;
  });
  CHECK(ready == 60);  // no warm-up
  CHECK(exact == 60);
}

TEST_CASE("a prior model's outlier gate waits for a record of its errors: noise is no outlier", "[prior]") {
  kbc::ArxServoModel noisy = paper_loop();
  noisy.noise_std = 0.1;
  noisy.noise_seed = 7;
  const kbc::ArxServo loop(noisy);
  for (int warmup : {0, 1}) {  // 0: the default (a cold model's 7 samples); a prior's gate does not wait for it
    auto plant = loop.make_state();
    kbc::SelfTuningOptions options = with_prior(paper_closed_loop);
    options.warmup = warmup;
    const kbc::SelfTuningPredictor predictor(1, options);
    auto state = predictor.make_state();
    int ready = 0;
    drive_paper_loop(loop, *plant, predictor, *state, 3, 300, 0.0,
                     [&](int, double) { ready += predictor.ready(*state, 0) ? 1 : 0; });
    const auto& axis = static_cast<const kbc::SelfTuningState&>(*state).axes[0];
    INFO("warmup " << warmup);
    CHECK(axis.outliers == 0);  // against no record, the floor 1e-6 made the first error an outlier
    CHECK(axis.rls.resets() == 0);
    CHECK(ready == 300);
  }
}

TEST_CASE("a wrong prior is distrusted, its covariance reset, and the loop relearned", "[prior]") {
  const kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  std::vector<double> wrong = paper_closed_loop;
  wrong[2] = -wrong[2];  // the reference's gain of the wrong sign
  wrong[3] = -wrong[3];
  const kbc::SelfTuningPredictor predictor(1, with_prior(wrong));
  auto state = predictor.make_state();
  std::vector<bool> ready;
  drive_paper_loop(loop, *plant, predictor, *state, 5, 200, 0.0,
                   [&](int, double) { ready.push_back(predictor.ready(*state, 0)); });
  const auto& axis = static_cast<const kbc::SelfTuningState&>(*state).axes[0];
  int first_distrusted = -1;
  for (int k = 0; k < 200 && first_distrusted < 0; ++k)
    if (!ready[static_cast<std::size_t>(k)]) first_distrusted = k;
  INFO("first distrusted at k = " << first_distrusted);
  CHECK(first_distrusted >= 0);
  CHECK(first_distrusted <= 5);
  CHECK(axis.rls.resets() >= 1);
  CHECK(ready.back());
  for (int i = 0; i < 4; ++i) CHECK(axis.rls.theta()[i] == Approx(paper_closed_loop[i]).margin(1e-6));
}

TEST_CASE("prior options are checked: size, finiteness, one model or one per axis, prior_covariance", "[prior]") {
  auto keys = [](int axes, const kbc::SelfTuningOptions& o) {
    std::vector<std::string> out;
    for (const auto& p : kbc::SelfTuningPredictor::problems(axes, o)) out.push_back(p.key);
    return out;
  };
  CHECK(keys(1, with_prior(paper_closed_loop)).empty());
  CHECK(keys(1, with_prior({0.5, 0.1})) == std::vector<std::string>{"prior"});
  CHECK(keys(1, with_prior({0.5, NAN, 0.1, 0.2})) == std::vector<std::string>{"prior"});
  kbc::SelfTuningOptions three = with_prior(paper_closed_loop);
  three.prior.push_back(paper_closed_loop);
  three.prior.push_back(paper_closed_loop);
  CHECK(keys(2, three) == std::vector<std::string>{"prior"});
  CHECK(keys(3, three).empty());
  kbc::SelfTuningOptions covariance = with_prior(paper_closed_loop);
  covariance.prior_covariance = 0;
  CHECK(keys(1, covariance) == std::vector<std::string>{"prior_covariance"});
  CHECK_THROWS_AS(kbc::SelfTuningPredictor(1, with_prior({1.0})), std::invalid_argument);
  // An axis given an empty model starts cold; the other from its prior.
  kbc::SelfTuningOptions one_axis;
  one_axis.prior = {{}, {1.3, -0.4, 0.05, 0.05}};
  const kbc::SelfTuningPredictor two(2, one_axis);
  auto state = two.make_state();
  const auto& s = static_cast<const kbc::SelfTuningState&>(*state);
  CHECK(!s.axes[0].trusted);
  CHECK(s.axes[1].trusted);
  CHECK(s.axes[1].rls.theta()[0] == 1.3);
}

TEST_CASE("a predictor's configuration names its prior, and is as before without one", "[prior]") {
  const kbc::SelfTuningPredictor cold(1, kbc::SelfTuningOptions{});
  const kbc::SelfTuningPredictor warm(1, with_prior(paper_closed_loop));
  kbc::SelfTuningOptions other = with_prior(paper_closed_loop);
  other.prior[0][0] += 1e-12;
  CHECK(cold.configuration().find("prior") == std::string::npos);
  CHECK(warm.configuration() != cold.configuration());
  CHECK(kbc::SelfTuningPredictor(1, other).configuration() != warm.configuration());
}
