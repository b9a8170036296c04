// The paper's search as a whole: it ends within eps of the closed-form root of an affine predictor,
// and its steps contract (the appendix, eq. (12)) for any K in (0, 1).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "paper_fixture.hpp"

TEST_CASE("the search ends within eps of the closed-form root c* = (Xd(k+d) - y0) / g of an affine predictor",
          "[search]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> y0s(-20, 20), gains(0.2, 2.0), targets(-20, 20), ks(0.05, 0.95);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    PaperSearch s;
    s.y0 = y0s(rng);
    s.gain = gains(rng) * (trial % 2 ? 1 : -1);
    const double target = targets(rng), K = ks(rng);
    s.set_parameter("K", K);
    s.set_parameter("N", 10000);
    s.engine->set_max_firings_per_run(100000);
    const double root = (target - s.y0) / s.gain;
    if (std::fabs(root) >= 29.9) continue;  // outside the bounds: no solution to find
    if (s.gain < 0) continue;               // the search assumes the loop's gain is positive
    s.sample_at(trial + 1, target);
    INFO("trial " << trial << " K " << K << " y0 " << s.y0 << " g " << s.gain << " target " << target);
    REQUIRE(s.node_slot("done") == 1);
    const double c = s.node_slot("c");
    CHECK(std::fabs(s.y0 + s.gain * c - target) <= 0.01 + 1e-12);
    CHECK(std::fabs(c - root) <= 0.01 / s.gain + 1e-12);
    ++checked;
  }
  CHECK(checked > 100);
}

TEST_CASE("each step of the search is shorter than the one before (eq. (12)) for random K in (0, 1)", "[search]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ks(0.01, 0.99), targets(-25, 25);
  for (int trial = 0; trial < 200; ++trial) {
    PaperSearch s;
    const double K = ks(rng);
    s.y0 = 0.0;
    s.gain = 1.0;
    s.set_parameter("K", K);
    s.set_parameter("eps", 1e-6);
    s.set_parameter("N", 40);
    s.sample_at(trial + 1, targets(rng));
    std::vector<double> c = {0.0};
    for (double v : s.node_after_each("c", {"increase", "decrease"})) c.push_back(v);
    INFO("K = " << K << ", " << c.size() - 1 << " iterations");
    for (std::size_t i = 2; i < c.size(); ++i) CHECK(std::fabs(c[i] - c[i - 1]) < std::fabs(c[i - 1] - c[i - 2]));
  }
}

TEST_CASE("the search never leaves its interval: a0 < c < b0 at every node", "[search]") {
  PaperSearch s;
  s.set_parameter("N", 60);
  s.y0 = 0;
  s.gain = 1;
  s.sample_at(1, 29.999);
  for (double c : s.node_after_each("c")) {
    CHECK(c > -30);
    CHECK(c < 30);
  }
}
