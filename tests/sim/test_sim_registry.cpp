// kbc::sim's registration point (kbc/sim/registry.hpp): a host's plant and predictor types in a scenario file,
// their nodes read through ConfigNode with located errors, and the plant state handed to a predictor that
// offers a PlantObserver.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>

#include "kbc/sim/registry.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {

std::string rules_file() { return std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml"; }

// A scenario file in this process's own directory (CTest runs test cases side by side).
std::string write_scenario(const std::string& name, const std::string& text) {
  const std::string dir = "/tmp/kbc_test_sim_registry_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

class GainState final : public kbc::SubsystemState {
 public:
  double y = 0;
  std::unique_ptr<kbc::SubsystemState> clone() const override { return std::make_unique<GainState>(*this); }
  void assign(const kbc::SubsystemState& other) override { y = static_cast<const GainState&>(other).y; }
};

// y(k+1) = g r(k): a servo whose output lags one sample behind a scaled reference.
class GainServo final : public kbc::Subsystem {
 public:
  explicit GainServo(double gain) : gain_(gain) {}
  int axes() const override { return 1; }
  std::string axis_name(int) const override { return "x"; }
  std::unique_ptr<kbc::SubsystemState> make_state() const override { return std::make_unique<GainState>(); }
  void output(const kbc::SubsystemState& s, double* y) const override { y[0] = static_cast<const GainState&>(s).y; }
  void step(kbc::SubsystemState& s, const double* r) const override { static_cast<GainState&>(s).y = gain_ * r[0]; }
  double gain() const { return gain_; }

 private:
  double gain_;
};

void register_gain_plant() {
  kbc::sim::register_plant("test_gain", {"proportional"},
                           [](const kbc::sim::PlantContext& c) -> std::shared_ptr<const kbc::Subsystem> {
                             if (!c.plant.check_keys("plant", {"type", "gain"}, {})) return nullptr;
                             const auto gain = c.plant.get("gain")->number("plant.gain");
                             if (!gain) return nullptr;
                             if (*gain == 0) throw std::invalid_argument("a gain of 0 cuts the loop");
                             return std::make_shared<GainServo>(*gain);
                           });
}

// Trusted only once the run handed it the plant state; predicts X(k+1) = g Xr(k) from the plant it was
// built for, as the oracle would.
class ProbeState final : public kbc::PredictorState, public kbc::PlantObserver {
 public:
  const kbc::SubsystemState* truth = nullptr;
  void track(const kbc::SubsystemState* state) override { truth = state; }
  kbc::PlantObserver* plant_observer() noexcept override { return this; }
};

class ProbePredictor final : public kbc::Predictor {
 public:
  explicit ProbePredictor(double gain) : gain_(gain) {}
  std::string name() const override { return "probe"; }
  int horizon() const override { return 1; }
  std::unique_ptr<kbc::PredictorState> make_state() const override { return std::make_unique<ProbeState>(); }
  void observe(kbc::PredictorState&, const double*, const double*) const override {}
  void begin_sample(kbc::PredictorState&, const double*) const override {}
  bool ready(const kbc::PredictorState& s, int) const override {
    return static_cast<const ProbeState&>(s).truth != nullptr;
  }
  double predict(kbc::PredictorState&, int, double reference) const noexcept override { return gain_ * reference; }

 private:
  double gain_;
};

const char* gain_scenario = R"(steps: 100
plant: {type: test_gain, gain: 0.5}
servo: {type: proportional, kp: 1}
trajectory: {type: sine, amplitude: 10, period: 40}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: paper.yaml
  parameters: {K: 0.6, eps: 0.01, a0: -30, b0: 30, N: 60}
)";

}  // namespace

TEST_CASE("a host's plant type runs from a scenario file, and kbc improves its MS", "[sim]") {
  register_gain_plant();
  const std::string path = write_scenario("gain.yaml", gain_scenario);
  kbc::Diagnostics diagnostics;
  const auto scenario = kbc::sim::load_scenario(path, {{"controller.rules", rules_file()}}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(scenario);
  REQUIRE(dynamic_cast<const GainServo*>(scenario->subsystem.get()));
  CHECK(static_cast<const GainServo&>(*scenario->subsystem).gain() == 0.5);
  const auto report = kbc::sim::run_scenario(*scenario, {}, diagnostics);
  REQUIRE(report);
  CHECK(report->axes[0].ms_baseline > 1.0);  // y = 0.5 Xd(k-1): far off
  CHECK(report->axes[0].ms_kbc < 0.1 * report->axes[0].ms_baseline);
}

TEST_CASE("a host's plant type is among the known types: did you mean, and located errors from its factory", "[sim]") {
  register_gain_plant();
  const std::string path = write_scenario("gain_typo.yaml", gain_scenario);
  {
    kbc::Diagnostics diagnostics;
    CHECK_FALSE(
        kbc::sim::load_scenario(path, {{"controller.rules", rules_file()}, {"plant.type", "test_gian"}}, diagnostics));
    CHECK_THAT(diagnostics.format(), Catch::Contains("unknown type 'test_gian' (did you mean 'test_gain'?)"));
    CHECK_THAT(diagnostics.format(), Catch::Contains("arx, two_link_arm, mujoco") && Catch::Contains("test_gain"));
  }
  {  // the factory's own check, at the value's line and column in the file
    const std::string bad = write_scenario(
        "gain_bad.yaml",
        std::string(gain_scenario).replace(std::string(gain_scenario).find("gain: 0.5"), 9, "gain: abc"));
    kbc::Diagnostics diagnostics;
    CHECK_FALSE(kbc::sim::load_scenario(bad, {{"controller.rules", rules_file()}}, diagnostics));
    CHECK_THAT(diagnostics.format(), Catch::Contains(bad + ":2:32: error: plant.gain"));
  }
  {  // an exception from the factory: an error at plant:
    const std::string zero = write_scenario(
        "gain_zero.yaml",
        std::string(gain_scenario).replace(std::string(gain_scenario).find("gain: 0.5"), 9, "gain: 0.0"));
    kbc::Diagnostics diagnostics;
    CHECK_FALSE(kbc::sim::load_scenario(zero, {{"controller.rules", rules_file()}}, diagnostics));
    CHECK_THAT(diagnostics.format(), Catch::Contains(zero + ":2:8: error: plant: a gain of 0 cuts the loop"));
  }
  {  // a servo type the plant does not take
    kbc::Diagnostics diagnostics;
    CHECK_FALSE(kbc::sim::load_scenario(path, {{"controller.rules", rules_file()}, {"servo.type", "computed_torque"}},
                                        diagnostics));
    CHECK_THAT(diagnostics.format(),
               Catch::Contains("does not fit plant type 'test_gain' (test_gain takes proportional)"));
  }
}

TEST_CASE("a host's predictor type gets its node and, offering a PlantObserver, the true plant state", "[sim]") {
  register_gain_plant();
  kbc::sim::register_predictor("test_probe",
                               [](const kbc::sim::PredictorContext& c) -> std::shared_ptr<const kbc::Predictor> {
                                 if (!c.predictor.check_keys("predictor", {"type", "gain"}, {})) return nullptr;
                                 const auto gain = c.predictor.get("gain")->number("predictor.gain");
                                 if (!gain) return nullptr;
                                 return std::make_shared<ProbePredictor>(*gain);
                               });
  std::string text = gain_scenario;
  text.replace(text.find("predictor: {type: self_tuning, horizon: 1}"), 42, "predictor: {type: test_probe, gain: 0.5}");
  const std::string path = write_scenario("probe.yaml", text);
  kbc::Diagnostics diagnostics;
  const auto scenario = kbc::sim::load_scenario(path, {{"controller.rules", rules_file()}}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(scenario);
  CHECK(scenario->predictor.type == "test_probe");
  CHECK(kbc::sim::make_predictor(*scenario)->name() == "probe");
  const auto report = kbc::sim::run_scenario(*scenario, {}, diagnostics);
  REQUIRE(report);
  CHECK(report->predictor == "probe");
  CHECK(report->passthrough_samples == 0);  // trusted from the first sample: the runner tracked the plant
  CHECK(report->axes[0].ms_kbc < 0.01 * report->axes[0].ms_baseline);  // its model is exact
  // predictor_types() lists it after kbc's own, for the did-you-mean.
  const auto types = kbc::sim::predictor_types();
  CHECK(std::find(types.begin(), types.end(), "test_probe") != types.end());
  kbc::Diagnostics typo;
  CHECK_FALSE(
      kbc::sim::load_scenario(path, {{"controller.rules", rules_file()}, {"predictor.type", "test_prob"}}, typo));
  CHECK_THAT(typo.format(), Catch::Contains("did you mean 'test_probe'?"));
}
