// The scenario features that held-out cases are written with: plant changes, a noisy sensor shared by
// the servo and kbc, sensor faults on what kbc reads, trajectories from pieces, and the trace's
// per-axis model columns.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "kbc/plants/arx_servo.hpp"
#include "kbc/plants/two_link_arm.hpp"
#include "kbc/sim/report.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }
const std::string sine = source("scenarios/paper_linear_sine.yaml");

kbc::sim::Scenario load(const std::string& scenario, const std::vector<kbc::sim::Override>& overrides = {}) {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(scenario, overrides, d);
  INFO(d.format());
  REQUIRE(s);
  return *s;
}

kbc::sim::RunReport run(const std::string& scenario, const std::vector<kbc::sim::Override>& overrides = {}) {
  const kbc::sim::Scenario s = load(scenario, overrides);
  kbc::Diagnostics d;
  auto r = kbc::sim::run_scenario(s, {}, d);
  INFO(d.format());
  REQUIRE(r);
  return *r;
}

std::string errors(const std::string& scenario, const std::vector<kbc::sim::Override>& overrides) {
  kbc::Diagnostics d;
  CHECK_FALSE(kbc::sim::load_scenario(scenario, overrides, d));
  return d.format();
}
}  // namespace

TEST_CASE("a plant change replaces the coefficients from its sample on, in both runs and in the oracle", "[features]") {
  const std::vector<kbc::sim::Override> change = {{"plant.changes", "[{at: 150, b: [-0.0319, -0.0028]}]"}};
  const auto before = run(sine), after = run(sine, change);
  const auto &x = before.axes[0], &y = after.axes[0];
  for (long k = 0; k <= 150; ++k) CHECK(y.baseline_output[k] == x.baseline_output[k]);
  CHECK(y.baseline_output[151] != x.baseline_output[151]);  // y(K+1) is the new plant's first output
  // The servo alone from sample 150 on is the new plant's, started from the old one's state.
  kbc::ArxServoModel changed;
  changed.a = {0.45181, 0.47546};
  changed.b = {-0.0319, -0.0028};
  changed.kp = -20.9;
  kbc::ArxServoModel model = changed;
  model.b = {-0.04560, -0.00404};
  model.changes = {{150, changed.a, changed.b}};
  const kbc::ArxServo with_change(model), new_plant(changed);
  auto s = with_change.make_state();
  double r = 0, out = 0;
  for (long k = 0; k < 150; ++k) with_change.step(*s, &(r = x.desired[k]));
  auto t = s->clone();
  for (long k = 150; k < 300; ++k) {
    with_change.step(*s, &(r = x.desired[k]));
    new_plant.step(*t, &r);
    with_change.output(*s, &out);
    double expected = 0;
    new_plant.output(*t, &expected);
    CHECK(out == expected);
    CHECK(out == y.baseline_output[k + 1]);
  }
  // The oracle steps a copy of the true state, the sample count included: its predictions stay exact
  // across the change.
  auto oracle = change;
  oracle.push_back({"predictor.type", "oracle"});
  const auto o = run(sine, oracle).axes[0];
  long checked = 0;
  for (long k = 140; k < 170; ++k) {
    if (o.passed_through[k]) continue;
    CHECK(o.predicted_output[k] == Approx(o.output[k + 1]).margin(1e-9));
    ++checked;
  }
  CHECK(checked > 20);
}

TEST_CASE("a plant change's orders must match the plant's", "[features]") {
  CHECK_THROWS_AS(kbc::ArxServo(kbc::ArxServoModel{{0.5}, {1.0}, 1.0, 0, 1, 0, {}, {{3, {0.5, 0.1}, {1.0}}}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(
      kbc::ArxServo(kbc::ArxServoModel{{0.5}, {1.0}, 1.0, 0, 1, 0, {}, {{3, {0.4}, {1.0}}, {3, {0.3}, {1.0}}}}),
      std::invalid_argument);
}

TEST_CASE("sensor noise enters the servo's feedback and kbc's reading alike; MS stays on the true output",
          "[features]") {
  const auto clean = run(sine), noisy = run(sine, {{"sensor", "{noise: {std: 0.1, seed: 4}}"}});
  const auto &c = clean.axes[0], &n = noisy.axes[0];
  const kbc::SensorNoise noise{0.1, 4};
  double sum = 0, sum_sq = 0;
  for (long k = 0; k < noisy.steps; ++k) {
    CHECK(n.measured[k] == n.output[k] + noise.at(k, 0));  // what kbc read
    CHECK(c.measured[k] == c.output[k]);
    sum += noise.at(k, 0);
    sum_sq += noise.at(k, 0) * noise.at(k, 0);
  }
  const double samples = static_cast<double>(noisy.steps);
  CHECK(std::fabs(sum / samples) < 0.02);
  CHECK(std::sqrt(sum_sq / samples) == Approx(0.1).epsilon(0.1));
  // The servo alone reacts to the noise it measures: u(k) = kp (r(k) - y(k) - n(k)).
  CHECK(c.baseline_output[1] == 0);
  CHECK(n.baseline_output[1] == Approx(-0.04560 * -20.9 * -noise.at(0, 0)));
  CHECK(n.ms_baseline == Approx(kbc::sim::mean_square_error(n.baseline_output, n.desired)));
  CHECK(n.ms_baseline != c.ms_baseline);
  // The same seed, the same run; another seed, another run.
  CHECK(run(sine, {{"sensor", "{noise: {std: 0.1, seed: 4}}"}}).axes[0].ms_kbc == n.ms_kbc);
  CHECK(run(sine, {{"sensor", "{noise: {std: 0.1, seed: 5}}"}}).axes[0].ms_kbc != n.ms_kbc);
}

TEST_CASE("the arm's servo computes its torque from the noisy joint angles it measures", "[features]") {
  const kbc::SensorNoise noise{0.01, 2};
  const kbc::TwoLinkArmServo clean(kbc::ArmModel::paper(), {}, 0.01),
      noisy(kbc::ArmModel::paper(), {}, 0.01, 10, {0, 0}, noise);
  auto a = clean.make_state(), b = noisy.make_state();
  const double r[2] = {0.3, -0.2};
  double qa[2], qb[2], mb[2];
  for (int k = 0; k < 5; ++k) {
    noisy.measure(*b, mb);
    noisy.output(*b, qb);
    CHECK(mb[0] == qb[0] + noise.at(k, 0));
    CHECK(mb[1] == qb[1] + noise.at(k, 1));
    clean.step(*a, r);
    noisy.step(*b, r);
  }
  clean.output(*a, qa);
  noisy.output(*b, qb);
  CHECK(qa[0] != qb[0]);
  auto copy = b->clone();  // a copy continues as the source does, noise included
  noisy.step(*b, r);
  noisy.step(*copy, r);
  noisy.measure(*b, qa);
  noisy.measure(*copy, qb);
  CHECK(qa[0] == qb[0]);
}

TEST_CASE("sensor faults change only what kbc reads: stuck, stuck at a value, biased, saturated", "[features]") {
  const auto report =
      run(sine, {{"faults",
                  "[{kind: sensor_stuck, from: 100, to: 110}, {kind: sensor_stuck, from: 150, to: 155, value: 3},"
                  " {kind: sensor_bias, from: 200, to: 210, value: 2.5},"
                  " {kind: sensor_saturate, from: 250, to: 300, low: -12, high: 12}]"}});
  const auto& a = report.axes[0];
  for (long k = 100; k < 110; ++k) CHECK(a.measured[k] == a.output[99]);
  CHECK(a.measured[110] == a.output[110]);
  for (long k = 150; k < 155; ++k) CHECK(a.measured[k] == 3);
  for (long k = 200; k < 210; ++k) CHECK(a.measured[k] == a.output[k] + 2.5);
  long clamped = 0;
  for (long k = 250; k < 300; ++k) {
    CHECK(a.measured[k] == std::clamp(a.output[k], -12.0, 12.0));
    clamped += std::fabs(a.output[k]) > 12;
  }
  CHECK(clamped > 5);
  for (long k = 0; k < report.steps; ++k)  // outside the faults kbc reads the output
    if (!((k >= 100 && k < 110) || (k >= 150 && k < 155) || (k >= 200 && k < 210) || (k >= 250 && k < 300)))
      CHECK(a.measured[k] == a.output[k]);
  CHECK(a.baseline_output == run(sine).axes[0].baseline_output);  // the servo's own sensor is fine
  // A stuck fault from sample 0 holds the first reading.
  const auto from_start = run(sine, {{"faults", "[{kind: sensor_stuck, from: 0, to: 5}]"}}).axes[0];
  for (long k = 0; k < 5; ++k) CHECK(from_start.measured[k] == from_start.output[0]);
}

TEST_CASE("a fault kind is parsed once and keeps its name", "[features]") {
  for (const auto& name : kbc::sim::fault_kind_names()) {
    const auto kind = kbc::sim::parse_fault_kind(name);
    REQUIRE(kind);
    CHECK(kbc::sim::to_string(*kind) == name);
  }
  CHECK_FALSE(kbc::sim::parse_fault_kind("sensor_stuk"));
  const auto s = load(sine, {{"faults", "[{kind: sensor_bias, from: 1, to: 2, value: 1}]"}});
  REQUIRE(s.faults.size() == 1);
  CHECK(s.faults[0].kind == kbc::sim::FaultKind::sensor_bias);
  CHECK(errors(sine, {{"faults", "[{kind: sensor_saturate, from: 1, to: 2, low: 1, high: 1}]"}})
            .find("needs low < high") != std::string::npos);
}

TEST_CASE("a trajectory of pieces: hold, ramp, move from rest to rest, sine, chirp", "[features]") {
  const auto s = load(sine, {{"trajectory",
                              "{type: segments, initial: 2, pieces: ["
                              "{type: hold, samples: 10}, {type: ramp, samples: 20, to: 12},"
                              "{type: move, samples: 40, to: -8}, {type: hold, samples: 5, value: 1},"
                              "{type: sine, samples: 30, amplitude: 3, period: 12},"
                              "{type: chirp, samples: 100, amplitude: 2, f0: 0.01, f1: 0.2}]}"}});
  const kbc::sim::Trajectory& t = *s.trajectory;
  CHECK(t.length() == -1);
  CHECK(t.value(0, 0) == 2);
  CHECK(t.value(0, 9) == 2);
  CHECK(t.value(0, 10) == 2);  // the ramp starts where the hold ended
  CHECK(t.value(0, 20) == Approx(7));
  CHECK(t.value(0, 30) == Approx(12));  // and the move where the ramp ended
  // The move starts and ends at rest (velocity continuous), reaches -8, and never overshoots.
  CHECK(std::fabs(t.value(0, 31) - t.value(0, 30)) < 0.1);
  CHECK(std::fabs(t.value(0, 69) - t.value(0, 68)) < 0.15);  // 0.67 a sample at full speed
  for (long k = 30; k < 69; ++k) {
    CHECK(t.value(0, k + 1) <= t.value(0, k));
    CHECK(t.value(0, k) >= -8);
  }
  CHECK(t.value(0, 50) == Approx(2));  // symmetric: half way at half time
  CHECK(t.value(0, 70) == 1);
  CHECK(t.value(0, 75) == Approx(1));  // the sine about the previous end
  CHECK(t.value(0, 78) == Approx(4));
  const double end_of_sine = 1 + 3 * std::sin(2 * M_PI * 30 / 12);
  CHECK(t.value(0, 105) == Approx(end_of_sine));  // the chirp about the sine's end
  // The chirp's phase: 2 pi (f0 tau + (f1 - f0) tau^2 / (2 T)).
  CHECK(t.value(0, 155) == Approx(end_of_sine + 2 * std::sin(2 * M_PI * (0.01 * 50 + 0.19 * 2500 / 200.0))));
  const double end = end_of_sine + 2 * std::sin(2 * M_PI * (0.01 * 100 + 0.19 * 100 / 2.0));
  CHECK(t.value(0, 205) == Approx(end));  // after the last piece: its end, held
  CHECK(t.value(0, 100000) == Approx(end));
}

TEST_CASE("a move by velocity and acceleration limits keeps to them and lasts as long as they need", "[features]") {
  // 10 at most 0.5 per unit time, 0.05 per unit time squared, sample time 2: 10 + 20 = 30 time units.
  const auto s = load(sine, {{"sample_time", "2"},
                             {"trajectory",
                              "{type: segments, pieces: [{type: move, to: 10, velocity: 0.5, acceleration: 0.05},"
                              " {type: hold, samples: 3, value: 4}]}"}});
  const kbc::sim::Trajectory& t = *s.trajectory;
  for (long k = 0; k < 14; ++k) {
    CHECK((t.value(0, k + 1) - t.value(0, k)) / 2 <= 0.5 + 1e-12);
    CHECK(t.value(0, k + 1) >= t.value(0, k));
  }
  CHECK(t.value(0, 5) == Approx(0.5 * 0.05 * 100));  // accelerating for 10 time units
  CHECK(t.value(0, 14) < 10);
  CHECK(t.value(0, 15) == 4);  // 15 samples, then the hold
}

TEST_CASE("per-axis trajectories mix pieces and formulas on the arm", "[features]") {
  const auto s = load(source("scenarios/paper_robot_accurate_sine.yaml"),
                      {{"trajectory",
                        "{q1: {type: segments, pieces: [{type: ramp, samples: 10, to: 1}]},"
                        " q2: {type: sine, amplitude: 0.4, period: 2}}"}});
  CHECK(s.trajectory->value(0, 5) == Approx(0.5));
  CHECK(s.trajectory->value(0, 50) == 1);
  CHECK(s.trajectory->value(1, 50) == Approx(0.4 * std::sin(2 * M_PI * 0.5 / 2)));
  CHECK(errors(source("scenarios/paper_robot_accurate_sine.yaml"),
               {{"trajectory",
                 "{q1: {type: segments, pieces: [{type: ramp, samples: 0, to: 1}]}, q2: {type: sine, amplitude: 1, "
                 "period: 2}}"}})
            .find("trajectory.q1.pieces[0].samples must be between 1") != std::string::npos);
}

TEST_CASE("the trace keeps its first columns and adds what kbc read, the model's gain and whether it was trusted",
          "[features]") {
  const auto report = run(sine);
  std::ostringstream csv;
  kbc::sim::write_trace_csv(csv, report);
  std::istringstream lines(csv.str());
  std::string header;
  std::getline(lines, header);
  CHECK(header.rfind("k,axis,desired,reference,output,baseline_output,iterations,", 0) == 0);
  CHECK(header.find(",fault,measured,gain,trusted,supervision,servo_alone") != std::string::npos);
  const auto& a = report.axes[0];
  long trusted = 0;
  for (long k = 0; k < report.steps; ++k) {
    if (!a.trusted[k]) continue;
    ++trusted;
    CHECK(std::isfinite(a.gain[k]));
    CHECK(a.gain[k] == Approx(-20.9 * -0.04560).epsilon(0.05));  // the loop's dy(k+1)/dr(k) = kp b1
  }
  CHECK(trusted > report.steps - 20);
  CHECK(a.trusted[0] == 0);
  // The oracle's gain is the true loop's, from two predictions: kp b1 exactly.
  const auto oracle = run(sine, {{"predictor.type", "oracle"}});
  CHECK(oracle.axes[0].gain[10] == Approx(-20.9 * -0.04560).epsilon(1e-9));
  CHECK(oracle.axes[0].trusted[10] == 1);
}
