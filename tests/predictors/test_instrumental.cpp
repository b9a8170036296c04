// The instrumental-variable estimator (predictor.estimator: instrumental, issue 23): where measurement
// noise enters the regressor (errors in variables), least squares is biased; IV-RLS with an instrument
// free of that noise is not.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "alloc_counter.hpp"
#include "kbc/predictors/rls.hpp"
#include "kbc/predictors/self_tuning.hpp"

namespace {
// The second-order loop of heldout_new/lin_second_order_rest_move_rest_sizes: plant
// x(k) = 1.2 x(k-1) - 0.35 x(k-2) + 0.1 u(k-1) + 0.05 u(k-2), servo u = 1.5 (Xr - y) on the reading
// y = x + v, v ~ N(0, sigma), which the predictor reads too; the servo alone (Xr = Xd), Xd a new level in
// [-10, 10] every 8 samples. The closed loop is y(k) = 1.05 y(k-1) - 0.425 y(k-2) + 0.15 Xr(k-1) +
// 0.075 Xr(k-2) + (noise). Returns the identified θ after `samples` samples; counts in `allocations` what
// the predictor's samples allocate.
kbc::RlsVector identified(kbc::Estimator estimator, double sigma, unsigned seed, int samples,
                          std::size_t* allocations = nullptr) {
  kbc::SelfTuningOptions options;
  options.estimator = estimator;
  kbc::SelfTuningPredictor predictor(1, options);
  auto state = predictor.make_state();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> level(-10, 10);
  double x1 = 0, x2 = 0, u1 = 0, u2 = 0, applied = 0;
  for (int k = 0; k < samples; ++k) {
    const double x = 1.2 * x1 - 0.35 * x2 + 0.1 * u1 + 0.05 * u2;
    const double y = x + noise(rng);
    const double previous = applied;
    if (k % 8 == 0) applied = level(rng);
    {
      alloc_counter::Scope counting;
      predictor.observe(*state, &y, k == 0 ? &y : &previous);
      predictor.begin_sample(*state, &applied);
      if (allocations) *allocations += counting.allocations();
    }
    x2 = x1;
    x1 = x;
    u2 = u1;
    u1 = 1.5 * (applied - y);
  }
  return static_cast<const kbc::SelfTuningState&>(*state).axes[0].rls.theta();
}
}  // namespace

TEST_CASE("under sensor noise the instrumental estimator identifies the loop where least squares is biased",
          "[predictor][rls][instrumental]") {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const auto ls = identified(kbc::Estimator::least_squares, 0.5, seed, 3000);
    std::size_t allocations = 0;
    const auto iv = identified(kbc::Estimator::instrumental, 0.5, seed, 3000, &allocations);
    CHECK(allocations == 0);  // real-time: the instrument is fixed-size, as φ
    INFO("seed " << seed << ": least squares " << ls.transpose() << ", instrumental " << iv.transpose());
    // Least squares halves α1 (about 0.44): the noise in y(k-1) attenuates its coefficient.
    CHECK(std::fabs(ls[0] - 1.05) > 0.5);
    CHECK(iv[0] == Approx(1.05).epsilon(0.1));
    CHECK(iv[1] == Approx(-0.425).epsilon(0.2));
  }
  // Without the noise both identify the loop (ARX(2, 2) is its structure).
  const auto ls = identified(kbc::Estimator::least_squares, 0.0, 1, 3000);
  const auto iv = identified(kbc::Estimator::instrumental, 0.0, 1, 3000);
  const double truth[] = {1.05, -0.425, 0.15, 0.075};
  for (int i = 0; i < 4; ++i) {
    CHECK(ls[i] == Approx(truth[i]).margin(1e-6));
    CHECK(iv[i] == Approx(truth[i]).margin(1e-6));
  }
}

TEST_CASE("IV-RLS with the regressor as its instrument is least squares; a non-finite instrument teaches nothing",
          "[rls][instrumental]") {
  kbc::Rls plain(2, {1.0, 100, 1e3}), iv(2, {1.0, 100, 1e3});
  std::mt19937 rng(5);
  std::normal_distribution<double> draw(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    kbc::RlsVector phi(2), z(2);
    phi << draw(rng), draw(rng);
    z = phi;  // a copy: the instrumental update's own arithmetic
    const double y = 0.5 * phi[0] - 0.25 * phi[1] + 0.01 * draw(rng);
    CHECK(plain.update(phi, y) == Approx(iv.update(phi, z, y)).margin(1e-9));
  }
  for (int i = 0; i < 2; ++i) CHECK(plain.theta()[i] == Approx(iv.theta()[i]).margin(1e-9));
  kbc::RlsVector phi(2), z(2);
  phi << 1.0, 2.0;
  z << std::nan(""), 1.0;
  const kbc::RlsVector before = iv.theta();
  iv.update(phi, z, 1.0);
  CHECK(iv.theta() == before);
  CHECK(iv.covariance().allFinite());
}
