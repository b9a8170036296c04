// predictor.prior (issue 23, "a prior model per axis"): the nominal loop a scenario's servo implies, checked
// against the hand derivation and against what identification finds on the noise-free loop; the key's forms
// and its bad values, each reported at its place; and what a prior does to paper_linear_noise.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "kbc/plants/arx_servo.hpp"
#include "kbc/plants/two_link_arm.hpp"
#include "kbc/sim/nominal_prior.hpp"
#include "kbc/sim/registry.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {

std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

std::string write(const std::string& name, const std::string& text) {
  const std::string dir = "/tmp/kbc_test_prior_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

kbc::ArxServoModel paper_plant() {
  kbc::ArxServoModel m;
  m.a = {0.45181, 0.47546};
  m.b = {-0.04560, -0.00404};
  m.kp = -20.9;
  return m;
}

// A cold self-tuning predictor's θ after `samples` samples of the subsystem under random references
// (uniform in ±amplitude, held `hold` samples), axis `axis`.
std::vector<double> identified(const kbc::Subsystem& loop, const kbc::SelfTuningOptions& options, int samples,
                               double amplitude, int hold, int axis) {
  const int axes = loop.axes();
  const kbc::SelfTuningPredictor predictor(axes, options);
  auto state = predictor.make_state();
  auto plant = loop.make_state();
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> draw(-amplitude, amplitude);
  std::vector<double> y(static_cast<std::size_t>(axes)), r(static_cast<std::size_t>(axes), 0.0);
  for (int k = 0; k < samples; ++k) {
    loop.output(*plant, y.data());
    predictor.observe(*state, y.data(), k == 0 ? y.data() : r.data());
    if (k % hold == 0)
      for (auto& x : r) x = draw(rng);
    predictor.begin_sample(*state, r.data());
    loop.step(*plant, r.data());
  }
  const auto& theta = static_cast<const kbc::SelfTuningState&>(*state).axes[static_cast<std::size_t>(axis)].rls.theta();
  return std::vector<double>(theta.data(), theta.data() + theta.size());
}

const char* noise_scenario = R"(steps: 200
plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404], noise: {std: 0.1, seed: 7}}
servo: {type: proportional, kp: -20.9}
trajectory: {type: sine, amplitude: 20, period: 60}
predictor: {type: self_tuning, horizon: 1, PRIOR}
controller:
  rules: RULES
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
)";

const char* arm_scenario = R"(steps: 20
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque, kp: 986.96, kd: 62.83}
trajectory:
  q1: {type: sine, amplitude: 0.5, period: 1}
  q2: {type: sine, amplitude: 0.5, period: 1}
predictor: {type: self_tuning, horizon: 2, PRIOR}
controller:
  rules: RULES
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
)";

struct Loaded {
  std::optional<kbc::sim::Scenario> scenario;
  std::string messages;
};

Loaded load(const char* text, const std::string& prior) {
  std::string s = text;
  s.replace(s.find("PRIOR"), 5, prior);
  s.replace(s.find("RULES"), 5, source("rules/paper.yaml"));
  kbc::Diagnostics d;
  Loaded out;
  out.scenario = kbc::sim::load_scenario(write("prior.yaml", s), {}, d);
  out.messages = d.format();
  return out;
}

class HeldState final : public kbc::SubsystemState {
 public:
  double y = 0;
  std::unique_ptr<kbc::SubsystemState> clone() const override { return std::make_unique<HeldState>(*this); }
  void assign(const kbc::SubsystemState& other) override { y = static_cast<const HeldState&>(other).y; }
};

// y(k+1) = r(k): a loop whose nominal model kbc is not told.
class HeldLoop final : public kbc::Subsystem {
 public:
  int axes() const override { return 1; }
  std::string axis_name(int) const override { return "x"; }
  std::unique_ptr<kbc::SubsystemState> make_state() const override { return std::make_unique<HeldState>(); }
  void output(const kbc::SubsystemState& s, double* y) const override { y[0] = static_cast<const HeldState&>(s).y; }
  void step(kbc::SubsystemState& s, const double* r) const override { static_cast<HeldState&>(s).y = r[0]; }
};

// The MS of paper_linear_noise's axis with these overrides, servo alone and under kbc.
struct NoiseRun {
  double ms_baseline, ms_kbc;
};
NoiseRun noise_run(const std::vector<kbc::sim::Override>& overrides) {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_noise.yaml"), overrides, d);
  INFO(d.format());
  REQUIRE(scenario);
  auto report = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(report);
  return {report->axes.at(0).ms_baseline, report->axes.at(0).ms_kbc};
}

}  // namespace

TEST_CASE("nominal for a plant kbc does not know is an error naming the plant and servo", "[prior][nominal]") {
  const auto prior = kbc::sim::nominal_prior(HeldLoop(), kbc::SelfTuningOptions{});
  CHECK(prior.theta.empty());
  CHECK(!prior.known);
  kbc::sim::register_plant("test_held", {"proportional"},
                           [](const kbc::sim::PlantContext&) { return std::make_shared<const HeldLoop>(); });
  std::string text = noise_scenario;
  text.replace(text.find("plant: {type: arx"),
               text.find('\n', text.find("plant: {type: arx")) - text.find("plant: {type: arx"),
               "plant: {type: test_held}");
  const auto loaded = load(text.c_str(), "prior: nominal");
  INFO(loaded.messages);
  CHECK(!loaded.scenario);
  CHECK_THAT(loaded.messages,
             Catch::Contains(":5:51: error: predictor.prior: nominal is not known for plant 'test_held' "
                             "with servo 'proportional'"));
}

TEST_CASE("the nominal prior of arx + proportional is the closed loop a - kp b, kp b", "[prior][nominal]") {
  const kbc::ArxServo loop(paper_plant());
  const auto prior = kbc::sim::nominal_prior(loop, kbc::SelfTuningOptions{});
  INFO(prior.error);
  REQUIRE(prior.theta.size() == 1);
  // By hand: a1 - kp b1 = 0.45181 - 0.95304, a2 - kp b2 = 0.47546 - 0.084436, kp b1 = 0.95304, kp b2 = 0.084436.
  const std::vector<double> by_hand = {-0.50123, 0.391024, 0.95304, 0.084436};
  REQUIRE(prior.theta[0].size() == 4);
  for (int i = 0; i < 4; ++i) CHECK(prior.theta[0][static_cast<std::size_t>(i)] == Approx(by_hand[i]).margin(1e-12));
  // Higher orders than the loop's: the extra terms are 0.
  kbc::SelfTuningOptions larger;
  larger.output_order = 3;
  larger.input_order = 3;
  const auto padded = kbc::sim::nominal_prior(loop, larger);
  REQUIRE(padded.theta.size() == 1);
  CHECK(padded.theta[0] ==
        std::vector<double>{prior.theta[0][0], prior.theta[0][1], 0, prior.theta[0][2], prior.theta[0][3], 0});
  // A loop the model has no place for: an error naming the option.
  kbc::SelfTuningOptions small;
  small.output_order = 1;
  CHECK(kbc::sim::nominal_prior(loop, small).theta.empty());
  CHECK_THAT(kbc::sim::nominal_prior(loop, small).error, Catch::Contains("output_order"));
  kbc::SelfTuningOptions late;
  late.delay = 2;
  late.horizon = 2;
  CHECK_THAT(kbc::sim::nominal_prior(loop, late).error, Catch::Contains("delay"));
  // An input delay of two samples (b1 = 0) fits a predictor told delay 2 (and the third order the loop has).
  kbc::ArxServoModel delayed = paper_plant();
  delayed.b = {0.0, -0.04560, -0.00404};
  late.output_order = 3;
  const auto shifted = kbc::sim::nominal_prior(kbc::ArxServo(delayed), late);
  REQUIRE(shifted.theta.size() == 1);
  CHECK(shifted.theta[0][3] == Approx(0.95304));
  CHECK(shifted.theta[0][4] == Approx(0.084436));
}

TEST_CASE("the nominal prior of arx + proportional is what RLS identifies on the noise-free loop", "[prior][nominal]") {
  const kbc::ArxServo loop(paper_plant());
  const auto prior = kbc::sim::nominal_prior(loop, kbc::SelfTuningOptions{});
  REQUIRE(prior.theta.size() == 1);
  const auto theta = identified(loop, kbc::SelfTuningOptions{}, 300, 5.0, 1, 0);
  for (int i = 0; i < 4; ++i)
    CHECK(theta[static_cast<std::size_t>(i)] == Approx(prior.theta[0][static_cast<std::size_t>(i)]).margin(1e-6));
}

TEST_CASE("the nominal prior of the arm is its servo's loop, the acceleration held over each sample",
          "[prior][nominal]") {
  kbc::ComputedTorqueServo servo;
  servo.kp = 986.96;
  servo.kd = 62.83;
  const kbc::TwoLinkArmServo arm(kbc::ArmModel::paper(), servo, 0.01);
  const auto prior = kbc::sim::nominal_prior(arm, kbc::SelfTuningOptions{});
  INFO(prior.error);
  REQUIRE(prior.theta.size() == 2);
  CHECK(prior.theta[0] == prior.theta[1]);
  const auto& theta = prior.theta[0];
  // The loop's state q, q' under q'' = v = Kp (r - q) - Kd q', v held over each sample of T, stepped exactly,
  // against the ARX recursion of the prior: the same outputs.
  const double t = 0.01;
  double q = 0, v = 0;
  std::vector<double> outputs{0, 0, 0}, references{0, 0, 0};  // newest first: X(k), X(k-1), ...; Xr(k-1), ...
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> draw(-1, 1);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const double r = draw(rng);
    const double a = servo.kp * (r - q) - servo.kd * v;
    q += t * v + t * t / 2 * a;
    v += t * a;
    references.insert(references.begin(), r);
    const double predicted =
        theta[0] * outputs[0] + theta[1] * outputs[1] + theta[2] * references[0] + theta[3] * references[1];
    outputs.insert(outputs.begin(), q);
    worst = std::max(worst, std::fabs(predicted - q));
  }
  CHECK(worst < 1e-12);
  // The numbers: 2 - T Kd - T^2 Kp / 2, -(1 - T Kd + T^2 Kp / 2), T^2 Kp / 2 twice.
  CHECK(theta[0] == Approx(1.322352).margin(1e-9));
  CHECK(theta[1] == Approx(-0.421048).margin(1e-9));
  CHECK(theta[2] == Approx(0.049348).margin(1e-9));
  CHECK(theta[3] == Approx(0.049348).margin(1e-9));
}

// Near, not equal: the servo holds its torque over a sample, not the acceleration, and the true acceleration
// drifts within it as the pose moves (gravity's gradient, the inertia's change): up to 2.5e-3 in an alpha here.
TEST_CASE("the nominal prior of the arm is near what RLS identifies on the arm with an accurate servo model",
          "[prior][nominal]") {
  const kbc::TwoLinkArmServo arm(kbc::ArmModel::paper(), kbc::ComputedTorqueServo{}, 0.01);
  const auto prior = kbc::sim::nominal_prior(arm, kbc::SelfTuningOptions{});
  REQUIRE(prior.theta.size() == 2);
  kbc::SelfTuningOptions options;
  options.rls.initial_covariance = 1e6;
  for (int joint = 0; joint < 2; ++joint) {
    const auto theta = identified(arm, options, 400, 0.2, 5, joint);
    for (int i = 0; i < 4; ++i) {
      INFO("joint " << joint << ", parameter " << i);
      CHECK(theta[static_cast<std::size_t>(i)] ==
            Approx(prior.theta[static_cast<std::size_t>(joint)][static_cast<std::size_t>(i)]).margin(5e-3));
    }
  }
}

TEST_CASE("predictor.prior: nominal, a list, a list per axis or a map by axis name", "[prior][scenario]") {
  auto nominal = load(noise_scenario, "prior: nominal, prior_covariance: 0.5");
  INFO(nominal.messages);
  REQUIRE(nominal.scenario);
  const auto& st = nominal.scenario->predictor.self_tuning;
  REQUIRE(st.prior.size() == 1);
  CHECK(st.prior[0][2] == Approx(0.95304));
  CHECK(st.prior_covariance == 0.5);
  auto list = load(noise_scenario, "prior: [-0.5, 0.39, 0.95, 0.08]");
  INFO(list.messages);
  REQUIRE(list.scenario);
  CHECK(list.scenario->predictor.self_tuning.prior == std::vector<std::vector<double>>{{-0.5, 0.39, 0.95, 0.08}});
  auto per_axis = load(arm_scenario, "prior: [[1.3, -0.4, 0.05, 0.05], nominal]");
  INFO(per_axis.messages);
  REQUIRE(per_axis.scenario);
  const auto& arm = per_axis.scenario->predictor.self_tuning.prior;
  REQUIRE(arm.size() == 2);
  CHECK(arm[0][0] == 1.3);
  CHECK(arm[1][0] == Approx(1.322352));
  auto map = load(arm_scenario, "prior: {q2: nominal}");
  INFO(map.messages);
  REQUIRE(map.scenario);
  const auto& by_name = map.scenario->predictor.self_tuning.prior;
  REQUIRE(by_name.size() == 2);
  CHECK(by_name[0].empty());  // q1 starts cold
  CHECK(by_name[1].size() == 4);
}

TEST_CASE("predictor.prior's bad values are each reported at their place", "[prior][scenario]") {
  struct Case {
    const char* scenario;
    const char* prior;
    std::vector<const char*> messages;  // each an error line's part, in order
  };
  const std::vector<Case> cases = {
      {noise_scenario, "prior: [0.5, 0.1]", {":5:51: error: predictor.prior has 2 numbers; the model has 4"}},
      {noise_scenario,
       "prior: [0.5, .nan, 0.1, x]",
       {":5:57: error: predictor.prior must be a finite number", ":5:68: error: predictor.prior must be a number"}},
      {noise_scenario, "prior: nomimal", {":5:51: error: predictor.prior must be 'nominal' or a list", "nominal"}},
      {noise_scenario,
       "prior: nominal, output_order: 1",
       {"predictor.prior: nominal: the nominal loop has a term in X(k-2)", "output_order"}},
      {noise_scenario, "prior: nominal, prior_covariance: -1", {"predictor.prior_covariance is out of range"}},
      {arm_scenario, "prior: [[1, 2, 3, 4]]", {"predictor.prior gives 1 models; the plant has 2 axes"}},
      {arm_scenario,
       "prior: [[1, 2, 3], [1, 2]]",
       {"prior of axis q1 has 3 numbers", "prior of axis q2 has 2 numbers"}},
      {arm_scenario, "prior: {q3: nominal}", {"unknown axis 'q3'", "q1"}},
  };
  for (const auto& c : cases) {
    const auto loaded = load(c.scenario, c.prior);
    INFO(c.prior << "\n" << loaded.messages);
    CHECK(!loaded.scenario);
    std::size_t at = 0;
    for (const char* m : c.messages) {
      at = loaded.messages.find(m, at);
      CHECK(at != std::string::npos);
      if (at == std::string::npos) break;
    }
  }
}

TEST_CASE("paper_linear_noise with the nominal prior: whole-run MS within 1.2 sigma^2, without it as before",
          "[prior][scenario]") {
  auto run = [](const std::vector<kbc::sim::Override>& overrides) { return noise_run(overrides).ms_kbc / (0.1 * 0.1); };
  const double cold = run({});
  const double warm = run({{"predictor.prior", "nominal"}});
  INFO("MS / sigma^2: cold " << cold << ", nominal prior " << warm);
  CHECK(warm <= 1.2);
  CHECK(warm >= 0.8);  // nothing acting through r beats sigma^2
  CHECK(cold > 2.0);   // the cold start's identification costs what the prior saves
  // A deliberately wrong prior (the gain of the wrong sign) is distrusted: the run is still far better than
  // the servo alone.
  const double wrong = run({{"predictor.prior", "[-0.50123, 0.391024, -0.95304, -0.084436]"}});
  INFO("wrong prior: " << wrong);
  CHECK(wrong < 10);  // MS servo alone / sigma^2 = 464.8
}

TEST_CASE("one spike of the reading in a prior's first samples costs no more than it does a cold start",
          "[prior][scenario][outlier]") {
  // Before the prior has a record of its errors the outlier gate judged nothing: a reading of 10^6 at k = 1
  // was learned from, the gain jumped to 3.8e5 and stayed trusted, x0.12 the servo alone (cold: x52). The
  // gate's scale is now a share of the predicted output's size until there is a record.
  auto improvement = [](const std::vector<kbc::sim::Override>& overrides) {
    const auto axis = noise_run(overrides);
    return axis.ms_baseline / axis.ms_kbc;
  };
  for (const char* value : {"1e6", "100"}) {
    const std::string spike = std::string("[{kind: measurement_spike, from: 1, to: 2, value: ") + value + "}]";
    const double cold = improvement({{"faults", spike}});
    const double warm = improvement({{"faults", spike}, {"predictor.prior", "nominal"}});
    INFO("spike " << value << " at k = 1: cold x" << cold << ", nominal prior x" << warm);
    CHECK(warm >= cold);
  }
}
