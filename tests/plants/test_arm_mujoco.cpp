// MuJoCo as an independent oracle for the two-link arm: the same MJCF parameters must give the same H and
// c + G as the analytic ArmModel, and the same closed loop under the computed-torque servo.
// Compiled only when kbc_plants was built with MuJoCo (KBC_HAVE_MUJOCO).
#ifdef KBC_HAVE_MUJOCO

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>

#include "kbc/plants/mujoco_arm.hpp"
#include "kbc/plants/two_link_arm.hpp"

namespace {

const std::string kArmFile = std::string(KBC_SOURCE_DIR) + "/plants/models/two_link_arm.xml";
constexpr double kPi = 3.14159265358979323846;

}  // namespace

TEST_CASE("two-link arm on MuJoCo: MuJoCo's H and qfrc_bias equal the analytic H and c + G at 1000 random states",
          "[arm][mujoco]") {
  const kbc::MujocoArm mujoco(kArmFile, kbc::ComputedTorqueServo{});
  const kbc::ArmModel model = kbc::ArmModel::paper();
  auto scratch = mujoco.make_state();
  std::mt19937_64 random(2024);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-5.0, 5.0);
  double worst_inertia = 0.0, worst_bias = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d q(angle(random), angle(random)), qd(rate(random), rate(random));
    const auto reference = mujoco.dynamics(*scratch, q, qd);
    worst_inertia = std::max(worst_inertia, (kbc::inertia(model, q) - reference.inertia).cwiseAbs().maxCoeff());
    worst_bias = std::max(worst_bias, (kbc::bias(model, q, qd) - reference.bias).cwiseAbs().maxCoeff());
  }
  WARN("max |H_analytic - mj_fullM| = " << worst_inertia << ", max |(c + G) - qfrc_bias| = " << worst_bias);
  // Both sides evaluate exact formulas in double precision with terms up to ~300 N·m, so rounding alone is
  // ~1e-13; a wrong parameter, sign or convention would show at 1e-3 or more.
  CHECK(worst_inertia < 1e-10);
  CHECK(worst_bias < 1e-10);
}

TEST_CASE(
    "two-link arm on MuJoCo: under the same servo MuJoCo and the analytic RK4 plant follow the same 2 s trajectory",
    "[arm][mujoco]") {
  // Ten 1 ms RK4 steps per 10 ms sample on both sides, τ held over the sample; sine references on both joints.
  // Once with the accurate servo model and once with the inaccurate one, whose closed loop is coupled.
  for (const bool accurate : {true, false}) {
    kbc::ComputedTorqueServo servo;
    if (!accurate) {
      servo.model.links[1].mass *= 1.3;
      servo.model.links[1].inertia *= 1.3;
    }
    const kbc::MujocoArm mujoco(kArmFile, servo, 0.01);
    const kbc::TwoLinkArmServo analytic(kbc::ArmModel::paper(), servo, 0.01, 10);
    REQUIRE(mujoco.timesteps_per_sample() == 10);
    REQUIRE(mujoco.timestep() == 0.001);
    REQUIRE(mujoco.axis_name(0) == "q1");
    REQUIRE(mujoco.axis_name(1) == "q2");
    auto mujoco_state = mujoco.make_state();
    auto analytic_state = analytic.make_state();
    double worst = 0.0, travel = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double t = k * 0.01;
      const double reference[2] = {0.8 * std::sin(kPi * t), 0.6 * std::sin(2.0 * kPi * t + 0.3)};
      mujoco.step(*mujoco_state, reference);
      analytic.step(*analytic_state, reference);
      double a[2], b[2];
      mujoco.output(*mujoco_state, a);
      analytic.output(*analytic_state, b);
      worst = std::max({worst, std::abs(a[0] - b[0]), std::abs(a[1] - b[1])});
      travel = std::max({travel, std::abs(b[0]), std::abs(b[1])});
    }
    WARN((accurate ? "accurate" : "inaccurate (m2, I2 +30 %)")
         << " servo, 2 s at 100 Hz: max |q_mujoco - q_analytic| = " << worst << " rad (max |q| " << travel << ")");
    CHECK(worst < 1e-6);
    CHECK(travel > 0.5);  // the arm really moved
  }
}

TEST_CASE("two-link arm on MuJoCo: a cloned MuJoCo state replays the run", "[arm][mujoco]") {
  const kbc::MujocoArm mujoco(kArmFile, kbc::ComputedTorqueServo{}, 0.01, Eigen::Vector2d(0.1, 0.2));
  auto state = mujoco.make_state();
  double out[2];
  mujoco.output(*state, out);
  CHECK(out[0] == 0.1);
  CHECK(out[1] == 0.2);
  const double reference[2] = {0.5, -0.4};
  for (int k = 0; k < 20; ++k) mujoco.step(*state, reference);
  auto copy = state->clone();
  auto assigned = mujoco.make_state();
  assigned->assign(*state);
  for (int k = 0; k < 20; ++k) {
    mujoco.step(*state, reference);
    mujoco.step(*copy, reference);
    mujoco.step(*assigned, reference);
  }
  double a[2], b[2], c[2];
  mujoco.output(*state, a);
  mujoco.output(*copy, b);
  mujoco.output(*assigned, c);
  CHECK(a[0] == b[0]);
  CHECK(a[1] == b[1]);
  CHECK(a[0] == c[0]);
  CHECK(a[1] == c[1]);
}

TEST_CASE("two-link arm on MuJoCo: MujocoArm rejects a missing file and a sample time that is not whole timesteps",
          "[arm][mujoco]") {
  CHECK_THROWS_AS(kbc::MujocoArm(kArmFile + ".missing", kbc::ComputedTorqueServo{}), std::runtime_error);
  CHECK_THROWS_AS(kbc::MujocoArm(kArmFile, kbc::ComputedTorqueServo{}, 0.0105), std::invalid_argument);
}

#endif  // KBC_HAVE_MUJOCO
