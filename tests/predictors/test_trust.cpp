// How the self-tuning predictor decides to trust an axis (issue 23): the naive rule compares the model's
// one-step error with that of X(k+1) = X(k), which is exact at rest, and remembers the errors of the
// identification's first samples long after; the window rule judges the model on its recent errors and
// keeps a trusted model through a dwell.
#include <catch2/catch.hpp>

#include <vector>

#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "paper_loop.hpp"

namespace {
// The paper loop under the servo alone (Xr = Xd) on steps held long enough to settle: 0 for 50
// samples, 10 for 150, -5 for 150. Returns, per sample, whether the predictor trusted the axis.
std::vector<bool> trusted_on_dwells(kbc::TrustRule rule) {
  kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  kbc::SelfTuningOptions options;
  options.trust = rule;
  kbc::SelfTuningPredictor predictor(1, options);
  auto state = predictor.make_state();
  std::vector<bool> trusted;
  double applied = 0;
  for (int k = 0; k < 350; ++k) {
    double y = 0;
    loop.output(*plant, &y);
    predictor.observe(*state, &y, k == 0 ? &y : &applied);
    applied = k < 50 ? 0.0 : k < 200 ? 10.0 : -5.0;
    predictor.begin_sample(*state, &applied);
    trusted.push_back(predictor.ready(*state, 0));
    loop.step(*plant, &applied);
  }
  return trusted;
}

bool all_trusted(const std::vector<bool>& trusted, int from, int to) {
  for (int k = from; k <= to; ++k)
    if (!trusted[k]) return false;
  return true;
}
}  // namespace

TEST_CASE(
    "by default a model identified on a step is trusted on the dwell after it, before the next step (window rule)",
    "[predictor][trust]") {
  const auto window = trusted_on_dwells(kbc::SelfTuningOptions{}.trust);
  // The first step identifies the loop (noise-free, exactly ARX(2, 2)); once its errors have left the
  // window and the data determine it (φᵀPφ ≤ 0.01), the model is trusted, and stays so while the loop
  // rests, up to the next step (which the outlier gate's refill, not the trust rule, passes through).
  CHECK(all_trusted(window, 170, 200));
  CHECK(window == trusted_on_dwells(kbc::SelfTuningOptions{}.trust));  // deterministic
}

TEST_CASE("the naive rule stands aside on the dwell after the identifying step", "[predictor][trust]") {
  // The rule before issue 23, kept as trust: naive: the errors of the identification's first samples
  // outweigh those of X(k+1) = X(k) until the loop moves again, so the dwell is passed through.
  const auto naive = trusted_on_dwells(kbc::TrustRule::naive);
  for (int k = 170; k <= 200; ++k) CHECK_FALSE(naive[k]);
}
