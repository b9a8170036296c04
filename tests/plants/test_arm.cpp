// The two-link arm of Section VI: its dynamics against the textbook formulas (notes/control-theory.md §4),
// the RK4 plant against energy conservation, and the computed-torque servo against the linear error law.
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"
#include "kbc/plants/two_link_arm.hpp"

namespace {

using kbc::ArmModel;
using kbc::ComputedTorqueServo;
using kbc::TwoLinkArmServo;
using kbc::TwoLinkArmState;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSampleTime = 0.01;  // the paper's 100 Hz

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// The servo's model with m2 and I2 30 % high: the paper's "inaccurate inertia matrix" case.
ArmModel heavy_outer_link() {
  ArmModel model = ArmModel::paper();
  model.links[1].mass *= 1.3;
  model.links[1].inertia *= 1.3;
  return model;
}

std::vector<Eigen::Vector2d> step_response(const TwoLinkArmServo& arm, const Eigen::Vector2d& reference, int samples) {
  auto state = arm.make_state();
  std::vector<Eigen::Vector2d> q;
  double out[2];
  arm.output(*state, out);
  q.emplace_back(out[0], out[1]);
  for (int k = 0; k < samples; ++k) {
    arm.step(*state, reference.data());
    arm.output(*state, out);
    q.emplace_back(out[0], out[1]);
  }
  return q;
}

// e(t) for ë + kd ė + kp e = 0, e(0) = 1, ė(0) = 0 (a step from rest). 62.83 is not exactly 2·√986.96, so
// the roots are taken as they come rather than assuming exact critical damping.
double continuous_error(double kp, double kd, double t) {
  const double sigma = kd / 2.0, w2 = kp - sigma * sigma;
  const double decay = std::exp(-sigma * t);
  if (std::abs(w2) < 1e-12) return decay * (1.0 + sigma * t);
  if (w2 > 0.0) {
    const double w = std::sqrt(w2);
    return decay * (std::cos(w * t) + sigma / w * std::sin(w * t));
  }
  const double w = std::sqrt(-w2);
  return decay * (std::cosh(w * t) + sigma / w * std::sinh(w * t));
}

// The same law with the commanded acceleration held over each sample, as the 100 Hz servo holds τ: exact for
// a double integrator, e(0) = 1 from rest. Poles 0.788 and 0.534 (notes §5).
std::vector<double> sampled_error(double kp, double kd, double dt, int samples) {
  std::vector<double> e{1.0};
  double position = 1.0, rate = 0.0;
  for (int k = 0; k < samples; ++k) {
    const double acceleration = -(kp * position + kd * rate);
    position += dt * rate + 0.5 * dt * dt * acceleration;
    rate += dt * acceleration;
    e.push_back(position);
  }
  return e;
}

}  // namespace

TEST_CASE("two-link arm: the paper's model has H(0) = [28.5 7.7; 7.7 2.7]", "[arm]") {
  Eigen::Matrix2d expected;
  expected << 28.5, 7.7, 7.7, 2.7;
  CHECK(max_abs(kbc::inertia(ArmModel::paper(), Eigen::Vector2d::Zero()) - expected) < 1e-12);
}

TEST_CASE("two-link arm: H(q) is symmetric positive definite and matches 18.5 + 10 cos q2, 2.7 + 5 cos q2, 2.7",
          "[arm]") {
  const ArmModel model = ArmModel::paper();
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d q(angle(random), angle(random));
    const Eigen::Matrix2d h = kbc::inertia(model, q);
    Eigen::Matrix2d textbook;
    textbook << 18.5 + 10.0 * std::cos(q[1]), 2.7 + 5.0 * std::cos(q[1]), 2.7 + 5.0 * std::cos(q[1]), 2.7;
    INFO("q = " << q.transpose());
    REQUIRE(h(0, 1) == h(1, 0));
    REQUIRE(max_abs(h - textbook) < 1e-12);
    REQUIRE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(h).eigenvalues().minCoeff() > 0.0);
  }
}

TEST_CASE("two-link arm: gravity torque at q = 0 is [245.25, 49.05] and bias is gravity alone at rest", "[arm]") {
  const ArmModel model = ArmModel::paper();
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  CHECK(max_abs(kbc::gravity_torque(model, zero) - Eigen::Vector2d(245.25, 49.05)) < 1e-12);
  CHECK(max_abs(kbc::bias(model, zero, zero) - Eigen::Vector2d(245.25, 49.05)) < 1e-12);
  // Hanging straight down there is nothing to hold.
  CHECK(max_abs(kbc::gravity_torque(model, Eigen::Vector2d(-kPi / 2, 0.0))) < 1e-12);
}

TEST_CASE("two-link arm: G is the gradient of the potential energy and c is what H's derivative makes it", "[arm]") {
  // Central differences on the energy function check G; the Christoffel form c = Ḣ q̇ - ½ ∂(q̇ᵀH q̇)/∂q
  // checks the Coriolis terms without re-deriving them.
  const ArmModel model = ArmModel::paper();
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-3.0, 3.0);
  const double step = 1e-6;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d q(angle(random), angle(random)), qd(rate(random), rate(random));
    Eigen::Vector2d gradient, kinetic_gradient;
    Eigen::Matrix2d h_dot = Eigen::Matrix2d::Zero();
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector2d dq = step * Eigen::Vector2d::Unit(j);
      gradient[j] =
          (kbc::mechanical_energy(model, q + dq, zero) - kbc::mechanical_energy(model, q - dq, zero)) / (2 * step);
      const Eigen::Matrix2d dh = (kbc::inertia(model, q + dq) - kbc::inertia(model, q - dq)) / (2 * step);
      kinetic_gradient[j] = 0.5 * qd.dot(dh * qd);
      h_dot += dh * qd[j];
    }
    INFO("q = " << q.transpose() << ", qd = " << qd.transpose());
    REQUIRE(max_abs(kbc::gravity_torque(model, q) - gradient) < 1e-6);
    REQUIRE(max_abs(kbc::coriolis(model, q, qd) - (h_dot * qd - kinetic_gradient)) < 1e-6);
  }
}

TEST_CASE("two-link arm: a freely swinging arm (tau = 0) conserves energy to RK4 accuracy", "[arm]") {
  // 5 s of large swings from a non-rest state; RK4's error is O(h⁴), so halving h must shrink the drift
  // about 16 times, which tells integration error from a modelling error (that would not shrink).
  const ArmModel model = ArmModel::paper();
  auto drift = [&model](int substeps) {
    Eigen::Vector2d q(0.3, -0.6), qd(1.5, -2.0);
    const double start = kbc::mechanical_energy(model, q, qd);
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
      kbc::integrate_held_torque(model, Eigen::Vector2d::Zero(), kSampleTime, substeps, q, qd);
      worst = std::max(worst, std::abs(kbc::mechanical_energy(model, q, qd) - start));
    }
    return worst / std::abs(start);
  };
  const double coarse = drift(5), fine = drift(10);
  WARN("relative energy drift over 5 s: h = 2 ms " << coarse << ", h = 1 ms " << fine << ", ratio " << coarse / fine);
  CHECK(fine < 1e-6);
  CHECK(coarse / fine > 10.0);
}

TEST_CASE("two-link arm: with an accurate servo model each joint error follows e'' + Kd e' + Kp e = 0", "[arm]") {
  // A step from rest at 0 to r = (0.5, -0.4), 1 s at 100 Hz, normalised per joint by the step size.
  const ComputedTorqueServo servo;  // paper model, Kp = 986.96, Kd = 62.83
  const TwoLinkArmServo arm(ArmModel::paper(), servo, kSampleTime);
  const Eigen::Vector2d reference(0.5, -0.4);
  const int samples = 100;
  const auto q = step_response(arm, reference, samples);
  const auto sampled = sampled_error(servo.kp, servo.kd, kSampleTime, samples);

  double versus_sampled = 0.0, versus_continuous = 0.0, sampled_vs_continuous = 0.0;
  for (int k = 0; k <= samples; ++k) {
    const double continuous = continuous_error(servo.kp, servo.kd, k * kSampleTime);
    sampled_vs_continuous = std::max(sampled_vs_continuous, std::abs(sampled[k] - continuous));
    for (int j = 0; j < 2; ++j) {
      const double error = (reference[j] - q[k][j]) / reference[j];
      versus_sampled = std::max(versus_sampled, std::abs(error - sampled[k]));
      versus_continuous = std::max(versus_continuous, std::abs(error - continuous));
    }
  }
  WARN("accurate model, max |e/e0 - model| over 1 s: vs the held-acceleration (sampled) law "
       << versus_sampled << ", vs the continuous law " << versus_continuous << " (the two laws differ by "
       << sampled_vs_continuous << ")");
  // Held τ cancels H, c and G exactly only at the sample instants. Within a sample q moves by up to
  // |q̇| T ≈ 0.06 rad (peak |q̇| ≈ ωn e0 / e), which changes G, c and H q̈ by about 1 % of Ĥ Kp e, so the
  // arm may leave the sampled law by up to 1e-2 of the step (measured: 4.3e-3).
  CHECK(versus_sampled < 1e-2);
  // The continuous law is what the servo would give if τ were recomputed continuously. Holding it for
  // T = 10 ms (ωn T = 0.31) costs exactly the gap between the two linear laws (6.4 % of the step, computed
  // above from the laws alone), plus the 1e-2 above.
  CHECK(versus_continuous < sampled_vs_continuous + 1e-2);
  // Settled after 1 s: the error decays as 0.788^k.
  CHECK(std::abs(q[samples][0] - reference[0]) < 1e-6);
  CHECK(std::abs(q[samples][1] - reference[1]) < 1e-6);
}

TEST_CASE("two-link arm: with H-hat 30 % heavy in m2 and I2 the step response departs measurably", "[arm]") {
  const ComputedTorqueServo accurate_servo;
  ComputedTorqueServo inaccurate_servo;
  inaccurate_servo.model = heavy_outer_link();
  const TwoLinkArmServo accurate(ArmModel::paper(), accurate_servo, kSampleTime);
  const TwoLinkArmServo inaccurate(ArmModel::paper(), inaccurate_servo, kSampleTime);
  const Eigen::Vector2d reference(0.5, -0.4);
  const int samples = 100;
  const auto good = step_response(accurate, reference, samples);
  const auto bad = step_response(inaccurate, reference, samples);
  const auto sampled = sampled_error(accurate_servo.kp, accurate_servo.kd, kSampleTime, samples);

  double good_gap = 0.0, bad_gap = 0.0;
  for (int k = 0; k <= samples; ++k) {
    for (int j = 0; j < 2; ++j) {
      good_gap = std::max(good_gap, std::abs((reference[j] - good[k][j]) / reference[j] - sampled[k]));
      bad_gap = std::max(bad_gap, std::abs((reference[j] - bad[k][j]) / reference[j] - sampled[k]));
    }
  }
  // Ĝ is wrong too (m2 enters it), so the inaccurate servo also settles off the reference:
  // Kp Ĥ e = G - Ĝ at rest.
  const Eigen::Vector2d settled = reference - bad[samples];
  const Eigen::Matrix2d h_hat = kbc::inertia(inaccurate_servo.model, bad[samples]);
  const Eigen::Vector2d predicted =
      (accurate_servo.kp * h_hat).inverse() * (kbc::gravity_torque(ArmModel::paper(), bad[samples]) -
                                               kbc::gravity_torque(inaccurate_servo.model, bad[samples]));
  WARN("max |e/e0 - sampled law|: accurate " << good_gap << ", inaccurate " << bad_gap
                                             << "; inaccurate steady-state error " << settled.transpose()
                                             << " rad (predicted " << predicted.transpose() << ")");
  CHECK(bad_gap > 10.0 * good_gap);
  CHECK(bad_gap > 0.01);
  CHECK(max_abs(settled - predicted) < 1e-6);
  CHECK(settled.cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("two-link arm: TwoLinkArmServo starts at rest at q0 and a cloned state replays the run", "[arm]") {
  const TwoLinkArmServo arm(ArmModel::paper(), ComputedTorqueServo{}, kSampleTime, 10, Eigen::Vector2d(0.2, -0.1));
  REQUIRE(arm.axes() == 2);
  CHECK(arm.axis_name(0) == "q1");
  CHECK(arm.axis_name(1) == "q2");
  auto state = arm.make_state();
  double out[2];
  arm.output(*state, out);
  CHECK(out[0] == 0.2);
  CHECK(out[1] == -0.1);
  // With r = q0 at rest the servo exactly holds gravity: nothing moves.
  const double hold[2] = {0.2, -0.1};
  arm.step(*state, hold);
  arm.output(*state, out);
  CHECK(std::abs(out[0] - 0.2) < 1e-12);
  CHECK(std::abs(out[1] + 0.1) < 1e-12);

  auto reference = [](int k) {
    const double t = k * kSampleTime;
    return Eigen::Vector2d(0.5 * std::sin(kPi * t), 0.5 * (1.0 - std::cos(kPi * t)));
  };
  for (int k = 0; k < 50; ++k) arm.step(*state, reference(k).data());
  auto copy = state->clone();
  auto assigned = arm.make_state();
  assigned->assign(*state);
  for (int k = 50; k < 100; ++k) {
    const Eigen::Vector2d r = reference(k);
    arm.step(*state, r.data());
    arm.step(*copy, r.data());
    arm.step(*assigned, r.data());
  }
  const auto& a = static_cast<const TwoLinkArmState&>(*state);
  const auto& b = static_cast<const TwoLinkArmState&>(*copy);
  const auto& c = static_cast<const TwoLinkArmState&>(*assigned);
  CHECK(a.q == b.q);
  CHECK(a.qd == b.qd);
  CHECK(a.q == c.q);
  CHECK(a.time == Approx(1.01));
}

TEST_CASE("two-link arm: TwoLinkArmServo::step allocates nothing", "[arm]") {
  // Fixed-size Eigen values and odeint on std::array keep every temporary on the stack.
  const TwoLinkArmServo arm(ArmModel::paper(), ComputedTorqueServo{}, kSampleTime);
  auto state = arm.make_state();
  const double reference[2] = {0.5, -0.4};
  std::size_t allocations = 0;
  {
    alloc_counter::Scope scope;
    for (int k = 0; k < 100; ++k) arm.step(*state, reference);
    allocations = scope.allocations();
  }
  CHECK(allocations == 0);
}

TEST_CASE("two-link arm: TwoLinkArmServo rejects a non-physical model or timing when it is built", "[arm]") {
  ArmModel negative_mass = ArmModel::paper();
  negative_mass.links[1].mass = -1.0;
  CHECK_THROWS_AS(TwoLinkArmServo(negative_mass, ComputedTorqueServo{}, kSampleTime), std::invalid_argument);
  ComputedTorqueServo zero_inertia_servo;
  zero_inertia_servo.model.links[0].inertia = 0.0;
  CHECK_THROWS_AS(TwoLinkArmServo(ArmModel::paper(), zero_inertia_servo, kSampleTime), std::invalid_argument);
  CHECK_THROWS_AS(TwoLinkArmServo(ArmModel::paper(), ComputedTorqueServo{}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(TwoLinkArmServo(ArmModel::paper(), ComputedTorqueServo{}, kSampleTime, 0), std::invalid_argument);
}
