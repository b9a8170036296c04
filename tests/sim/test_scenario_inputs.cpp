// What a scenario reads besides its own keys: CSV trajectories matched to the axes by their header, and
// trajectories and plants whose values a run would square are refused at load when they overflow; a plant
// whose output stops being finite during the controlled run is a reported fault, never a blank figure.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <filesystem>

#include <cmath>
#include <fstream>
#include <sstream>

#include "kbc/sim/report.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"

namespace {

std::string source(const char* path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

std::string write(const std::string& name, const std::string& text) {
  // One directory per process: CTest runs this file's test cases side by side, and they share names.
  const std::string dir = "/tmp/kbc_test_inputs_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/kbc_test_inputs_" + name;
  std::ofstream(path) << text;
  return path;
}

const char* arm_scenario = R"(steps: 10
sample_time: 0.01
plant: {type: two_link_arm}
servo: {type: computed_torque}
trajectory: {type: csv, path: kbc_test_inputs_arm.csv}
predictor: {type: self_tuning, horizon: 1}
controller:
  rules: RULES
  parameters: {K: 0.6, eps: 0.0001, a0: -1, b0: 1, N: 60, delta: 0.001}
)";

std::string with_rules(std::string text) {
  text.replace(text.find("RULES"), 5, source("rules/paper.yaml"));
  return text;
}

}  // namespace

TEST_CASE("a CSV trajectory's columns go to the axes their header names, in any order", "[scenario][csv]") {
  std::ostringstream table;
  table << "q2,k,q1\n";
  for (int k = 0; k <= 11; ++k) table << -0.01 * k << "," << k << "," << 0.5 + 0.01 * k << "\n";
  write("arm.csv", table.str());
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(write("arm.yaml", with_rules(arm_scenario)), {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  REQUIRE(scenario->subsystem->axis_name(0) == "q1");
  for (long k = 0; k <= 11; ++k) {
    CHECK(scenario->trajectory->value(0, k) ==
          Approx(0.5 + 0.01 * static_cast<double>(k)));  // q1, not the first column
    CHECK(scenario->trajectory->value(1, k) == Approx(-0.01 * static_cast<double>(k)));
  }
}

TEST_CASE("a t column must be k times the sample time", "[scenario][csv]") {
  std::ostringstream table;
  table << "t,q1,q2\n";
  for (int k = 0; k <= 11; ++k) table << 0.01 * k << ",0.1,0.2\n";  // sample time 0.01: fits
  write("arm.csv", table.str());
  const std::string path = write("arm.yaml", with_rules(arm_scenario));
  kbc::Diagnostics fits;
  CHECK(kbc::sim::load_scenario(path, {}, fits));
  INFO(fits.format());
  kbc::Diagnostics twice;  // the same table read with sample_time 0.02: t is half of what it must be
  CHECK_FALSE(kbc::sim::load_scenario(path, {{"sample_time", "0.02"}}, twice));
  CHECK_THAT(twice.format(), Catch::Contains("kbc_test_inputs_arm.csv:3:1: error: t = 0.01 where 0.02 was expected"));
}

TEST_CASE("a trajectory is checked over the samples the run reads, with --steps and --set applied", "[scenario]") {
  // A ramp of slope 1e97 reaches 9e97 at k = 9 and 1e101 at k = 10000.
  const std::string path = write("ramp.yaml",
                                 "steps: 9\n"
                                 "plant: {type: arx, a: [0.45181, 0.47546], b: [-0.04560, -0.00404]}\n"
                                 "servo: {type: proportional, kp: -20.9}\n"
                                 "trajectory: {type: ramp, slope: 1e97}\n"
                                 "predictor: {type: self_tuning, horizon: 1}\n"
                                 "controller: {rules: " +
                                     source("rules/paper.yaml") + "}\n");
  kbc::Diagnostics fine;
  auto scenario = kbc::sim::load_scenario(path, {}, fine);
  INFO(fine.format());
  REQUIRE_FALSE(fine.has_errors());
  kbc::Diagnostics longer;
  CHECK_FALSE(kbc::sim::load_scenario(path, {{"steps", "10000"}}, longer));
  CHECK_THAT(
      longer.format(),
      Catch::Contains(
          path +
          ":4:13: error: trajectory: its values over the 10001 samples the run reads reach 1.0000000000000001e+101"));
  kbc::Diagnostics further;  // the horizon counts too: 2 more samples
  CHECK_FALSE(kbc::sim::load_scenario(path, {{"steps", "10000"}, {"predictor.horizon", "3"}}, further));
  CHECK_THAT(further.format(), Catch::Contains("over the 10003 samples"));
}

TEST_CASE("a plant whose servo alone overflows after the samples loading checks is refused when the run starts",
          "[scenario]") {
  // X(k) = 1.01 X(k-1), X(0) = 1: beyond 1e100 at k = 23141, after the 10000 samples loading simulates.
  const std::string path = write("growing.yaml",
                                 "steps: 30000\n"
                                 "plant: {type: arx, a: [1.01], b: [0], initial_output: 1}\n"
                                 "servo: {type: proportional, kp: -20.9}\n"
                                 "trajectory: {type: step, amplitude: 1}\n"
                                 "predictor: {type: self_tuning, horizon: 1}\n"
                                 "controller: {rules: " +
                                     source("rules/paper.yaml") + "}\n");
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(path, {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  CHECK_FALSE(kbc::sim::run_scenario(*scenario, {}, d));
  CHECK_THAT(d.format(), Catch::Contains(path + ":2:8: error: plant: the servo alone (Xr = Xd) gives X = "));
  CHECK_THAT(d.format(), Catch::Contains("at k = 23141"));
  kbc::Diagnostics shorter;  // cut to 10000 samples, loading sees all of them: fine
  CHECK(kbc::sim::load_scenario(path, {{"steps", "10000"}}, shorter));
}

namespace {

// The plant of `inner`, except that the second state it makes (the controlled run's: the runner makes the
// baseline's first) outputs +inf on axis 0 from sample `from` on.
class DivergesInTheControlledRun final : public kbc::Subsystem {
 public:
  DivergesInTheControlledRun(std::shared_ptr<const kbc::Subsystem> inner, long from)
      : inner_(std::move(inner)), from_(from) {}
  int axes() const override { return inner_->axes(); }
  std::string axis_name(int axis) const override { return inner_->axis_name(axis); }
  std::unique_ptr<kbc::SubsystemState> make_state() const override {
    auto s = std::make_unique<State>();
    s->inner = inner_->make_state();
    s->diverges = ++states_made_ == 2;
    return s;
  }
  void output(const kbc::SubsystemState& state, double* outputs) const override {
    const auto& s = static_cast<const State&>(state);
    inner_->output(*s.inner, outputs);
    if (s.diverges && s.k >= from_) outputs[0] = INFINITY;
  }
  void step(kbc::SubsystemState& state, const double* references) const override {
    auto& s = static_cast<State&>(state);
    inner_->step(*s.inner, references);
    ++s.k;
  }

 private:
  struct State final : kbc::SubsystemState {
    std::unique_ptr<kbc::SubsystemState> inner;
    long k = 0;
    bool diverges = false;
    std::unique_ptr<kbc::SubsystemState> clone() const override {
      auto c = std::make_unique<State>();
      c->inner = inner->clone();
      c->k = k;
      c->diverges = diverges;
      return c;
    }
    void assign(const kbc::SubsystemState& other) override {
      const auto& o = static_cast<const State&>(other);
      inner->assign(*o.inner);
      k = o.k;
      diverges = o.diverges;
    }
  };
  std::shared_ptr<const kbc::Subsystem> inner_;
  long from_;
  mutable int states_made_ = 0;
};

}  // namespace

TEST_CASE("a plant output that is not finite in the controlled run is a fault in the summary, and no figure is blank",
          "[scenario]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_sine.yaml"), {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  scenario->subsystem = std::make_shared<DivergesInTheControlledRun>(scenario->subsystem, 150);
  auto report = kbc::sim::run_scenario(*scenario, {}, d);
  REQUIRE(report);
  CHECK(report->plant_fault.sample == 150);
  CHECK(report->plant_fault.axes == std::vector<int>{0});
  CHECK(report->fault_counts.at("plant_output") == 1);
  const kbc::sim::AxisSeries& y = report->axes[0];
  for (double figure : {y.ms_baseline, y.ms_kbc, y.ms_kbc_after_warmup, y.error_bound.rms_prediction_error,
                        y.error_bound.rms_tracking_error, y.error_bound.worst_violation})
    CHECK(std::isfinite(figure));
  CHECK(y.ms_kbc == Approx(kbc::sim::mean_square_error(y.output, y.desired, 1, 150)));
  std::ostringstream text;
  kbc::sim::print_summary_table(text, *report);
  CHECK_THAT(text.str(),
             Catch::Contains("fault: the plant's output on y was not finite (or beyond +-1e100) at k = 150"));
  CHECK_THAT(kbc::sim::summary_json(*report), Catch::Contains("\"plant_fault\": {\n    \"sample\": 150"));
}
