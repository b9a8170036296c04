// A host that brings its own plant to kbc::sim, built against the installed package: it registers plant
// type "lag" (a first-order lag under a proportional servo, y(k+1) = a y(k) + b kp (r(k) - y(k))), loads a
// scenario file that names it, runs it with the paper's rules and the self-tuning predictor, and checks MS.
//   kbc_sim_host SCENARIO.yaml [RULES.yaml]
#include <cstdio>
#include <memory>
#include <string>

#include "kbc/sim/registry.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {

class LagState final : public kbc::SubsystemState {
 public:
  double y = 0.0;
  std::unique_ptr<kbc::SubsystemState> clone() const override { return std::make_unique<LagState>(*this); }
  void assign(const kbc::SubsystemState& other) override { y = static_cast<const LagState&>(other).y; }
};

class LagServo final : public kbc::Subsystem {
 public:
  LagServo(double a, double b, double kp) : a_(a), b_(b), kp_(kp) {}
  int axes() const override { return 1; }
  std::string axis_name(int) const override { return "y"; }
  std::unique_ptr<kbc::SubsystemState> make_state() const override { return std::make_unique<LagState>(); }
  void output(const kbc::SubsystemState& state, double* outputs) const override {
    outputs[0] = static_cast<const LagState&>(state).y;
  }
  void step(kbc::SubsystemState& state, const double* references) const override {
    double& y = static_cast<LagState&>(state).y;
    y = a_ * y + b_ * kp_ * (references[0] - y);
  }

 private:
  double a_, b_, kp_;
};

// plant: {type: lag, a, b}; servo: {type: proportional, kp}. Problems are reported at their place in the file.
std::shared_ptr<const kbc::Subsystem> make_lag(const kbc::sim::PlantContext& c) {
  bool ok = c.plant.check_keys("plant", {"type", "a", "b"}, {});
  ok = c.servo.check_keys("servo", {"type", "kp"}, {}) && ok;
  if (!ok) return nullptr;
  const auto a = c.plant.get("a")->number("plant.a");
  const auto b = c.plant.get("b")->number("plant.b");
  const auto kp = c.servo.get("kp")->number("servo.kp");
  if (!a || !b || !kp) return nullptr;
  if (!(*a >= 0 && *a < 1)) {
    c.plant.get("a")->error("plant.a must be in [0, 1) for a stable lag");
    return nullptr;
  }
  return std::make_shared<LagServo>(*a, *b, *kp);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: kbc_sim_host SCENARIO.yaml [RULES.yaml]\n");
    return 64;
  }
  const std::string scenario_path = argv[1];
  const std::string rules_path = argc > 2 ? argv[2] : KBC_HOST_DEFAULT_RULES;
  kbc::sim::register_plant("lag", {"proportional"}, make_lag);
  const std::vector<kbc::sim::Override> rules{{"controller.rules", rules_path}};

  // A mistyped type is refused with the registered one suggested, as for kbc's own.
  {
    kbc::Diagnostics diagnostics;
    std::vector<kbc::sim::Override> typo = rules;
    typo.push_back({"plant.type", "lagg"});
    const bool refused = !kbc::sim::load_scenario(scenario_path, typo, diagnostics);
    const bool suggested = diagnostics.format().find("did you mean 'lag'") != std::string::npos;
    std::printf("plant type 'lagg': %s\n",
                refused && suggested ? "refused, did you mean 'lag'" : "NOT REFUSED AS EXPECTED");
    if (!refused || !suggested) {
      std::fputs(diagnostics.format().c_str(), stderr);
      return 1;
    }
  }

  kbc::Diagnostics diagnostics;
  const auto scenario = kbc::sim::load_scenario(scenario_path, rules, diagnostics);
  std::fputs(diagnostics.format().c_str(), stderr);
  if (!scenario) return 65;
  const auto report = kbc::sim::run_scenario(*scenario, {}, diagnostics);
  if (!report) {
    std::fputs(diagnostics.format().c_str(), stderr);
    return 65;
  }
  const kbc::sim::AxisSeries& y = report->axes[0];
  std::printf("scenario %s, plant type lag (the host's): MS baseline %.6g, MS kbc %.6g\n", report->scenario.c_str(),
              y.ms_baseline, y.ms_kbc);
  const bool improved = y.ms_kbc < y.ms_baseline;
  std::printf("%s\n", improved ? "kbc improved MS on the host's plant" : "kbc did NOT improve MS on the host's plant");
  return improved ? 0 : 1;
}
