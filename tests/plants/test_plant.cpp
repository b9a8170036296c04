// The ARX plant under P control against steps computed by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "kbc/plants/arx_servo.hpp"
#include "paper_loop.hpp"

namespace {
// Steps two states of one loop with the same reference: their outputs after the step.
std::pair<double, double> step_both(const kbc::ArxServo& loop, kbc::SubsystemState& a, kbc::SubsystemState& b,
                                    double reference) {
  loop.step(a, &reference);
  loop.step(b, &reference);
  double ya = 0, yb = 0;
  loop.output(a, &ya);
  loop.output(b, &yb);
  return {ya, yb};
}
}  // namespace

TEST_CASE("the ARX plant with a P servo follows its difference equation step by step", "[plant]") {
  kbc::ArxServoModel m = paper_loop();
  kbc::ArxServo loop(m);
  auto s = loop.make_state();
  double y = -1;
  loop.output(*s, &y);
  CHECK(y == 0.0);  // at rest
  const double r = 1.0;
  // k = 0: u(0) = -20.9 (1 - 0) = -20.9; y(1) = b1 u(0) = -0.0456 * -20.9 = 0.95304
  loop.step(*s, &r);
  loop.output(*s, &y);
  CHECK(y == Approx(0.95304).epsilon(1e-12));
  // k = 1: u(1) = -20.9 (1 - 0.95304) = -0.981464;
  // y(2) = 0.45181*0.95304 + 0.47546*0 - 0.0456*u(1) - 0.00404*u(0)
  const double u1 = -20.9 * (1 - 0.95304);
  const double y2 = 0.45181 * 0.95304 - 0.04560 * u1 - 0.00404 * -20.9;
  loop.step(*s, &r);
  loop.output(*s, &y);
  CHECK(y == Approx(y2).epsilon(1e-12));
}

TEST_CASE("kp = -20.9 is the stable loop: a held reference settles at the closed-loop DC gain 0.934", "[plant]") {
  kbc::ArxServoModel m = paper_loop();
  kbc::ArxServo loop(m);
  auto s = loop.make_state();
  const double r = 1.0;
  for (int k = 0; k < 2000; ++k) loop.step(*s, &r);
  double y = 0;
  loop.output(*s, &y);
  CHECK(y == Approx(1.03748 / 1.110206).epsilon(1e-4));
  m.kp = 20.9;  // the other sign is unstable (poles 1.729 and -0.324)
  kbc::ArxServo unstable(m);
  auto u = unstable.make_state();
  for (int k = 0; k < 200; ++k) unstable.step(*u, &r);
  unstable.output(*u, &y);
  CHECK(std::fabs(y) > 1e6);
}

TEST_CASE("output noise is seeded: the same seed gives the same run, a clone continues identically", "[plant]") {
  kbc::ArxServoModel m;
  m.a = {0.5};
  m.b = {0.5};
  m.kp = 1.0;
  m.noise_std = 0.1;
  m.noise_seed = 42;
  kbc::ArxServo loop(m);
  auto s1 = loop.make_state(), s2 = loop.make_state();
  const double r = 0.0;
  double sum_sq = 0;
  for (int k = 0; k < 20000; ++k) {
    const auto [y1, y2] = step_both(loop, *s1, *s2, r);
    REQUIRE(y1 == y2);
    sum_sq += y1 * y1;
  }
  // y = 0.5 y - 0.5 y + xi ... here y(k+1) = 0.5 y(k) + 0.5 u(k) + xi with u = -y: y(k+1) = xi(k+1).
  CHECK(std::sqrt(sum_sq / 20000) == Approx(0.1).epsilon(0.03));
  auto copy = s1->clone();
  const auto [a, b] = step_both(loop, *s1, *copy, r);
  CHECK(a == b);
}

TEST_CASE("an assigned state continues as its source does, with the source's noise when the model adds noise",
          "[plant]") {
  for (const double noise : {0.0, 0.1}) {
    INFO("noise_std " << noise);
    kbc::ArxServoModel m = paper_loop();
    m.noise_std = noise;
    kbc::ArxServo loop(m);
    auto source = loop.make_state(), target = loop.make_state();
    const double r = 1.0;
    for (int k = 0; k < 5; ++k) loop.step(*source, &r);  // the target's generator falls behind
    target->assign(*source);
    for (int k = 0; k < 5; ++k) {
      const auto [a, b] = step_both(loop, *source, *target, r);
      REQUIRE(a == b);
    }
  }
}
