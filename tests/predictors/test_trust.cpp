// How the self-tuning predictor decides to trust an axis (issue 23): the naive rule compares the model's
// one-step error with that of X(k+1) = X(k), which is exact at rest, and remembers the errors of the
// identification's first samples long after; the window rule judges the model on its recent errors and
// keeps a trusted model through a dwell.
#include <catch2/catch.hpp>

#include <algorithm>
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

TEST_CASE("the naive rule, too, trusts the dwell once the identifying step is learned from", "[predictor][trust]") {
  // The rule before issue 23, kept as trust: naive. It stood aside on this dwell while the outlier gate
  // refused the step's first samples (a model that had learned nothing at rest, judged by an RMS error
  // of 0): the errors of the samples it then learned from outweighed those of X(k+1) = X(k) until the
  // loop moved again. Learned from the step's start, the model beats X(k+1) = X(k) by the dwell.
  const auto naive = trusted_on_dwells(kbc::TrustRule::naive);
  CHECK(all_trusted(naive, 170, 200));
}

TEST_CASE("the first motion after a rest is learned from, not refused by the outlier gate (issue 23, ptp_moves)",
          "[predictor][trust][outlier]") {
  // The paper loop under the servo alone rests at 0 for 40 samples, then moves smoothly to 15 over 40
  // and holds there. At rest the model learned nothing (φ = 0) and its RMS error is 0, so every error of
  // the first motion was more than outlier_gate times the gate's floor: refused, with the history
  // refilled after each, and the move passed through on a model trusted only ~80 samples into the hold.
  kbc::ArxServo loop(paper_loop());
  auto plant = loop.make_state();
  kbc::SelfTuningPredictor predictor(1, kbc::SelfTuningOptions{});
  auto state = predictor.make_state();
  std::vector<bool> trusted;
  double applied = 0;
  for (int k = 0; k < 200; ++k) {
    double y = 0;
    loop.output(*plant, &y);
    predictor.observe(*state, &y, k == 0 ? &y : &applied);
    const double s = std::min(std::max((k - 40) / 40.0, 0.0), 1.0);
    applied = 15 * s * s * (3 - 2 * s);  // a smooth move 0 -> 15 over k = 40..80
    predictor.begin_sample(*state, &applied);
    trusted.push_back(predictor.ready(*state, 0));
    loop.step(*plant, &applied);
  }
  const auto& axis = static_cast<kbc::SelfTuningState&>(*state).axes[0];
  CHECK(axis.outliers == 0);
  CHECK(all_trusted(trusted, 70, 199));  // before the move ends, and through the hold after it
}
