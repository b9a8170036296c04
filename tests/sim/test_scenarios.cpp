// The paper's linear example end to end: every scenario improves on the servo alone by at least the
// paper's factor (4.55485 / 1.69398 = 2.69), and runs are deterministic.
#include <catch2/catch.hpp>
#include <string>

#include "kbc/sim/runner.hpp"

namespace {
kbc::sim::RunReport run(const std::string& name, const std::vector<kbc::sim::Override>& overrides = {}) {
  kbc::Diagnostics diagnostics;
  auto scenario =
      kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/" + name + ".yaml", overrides, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(scenario);
  auto report = kbc::sim::run_scenario(*scenario, {}, diagnostics);
  INFO(diagnostics.format());
  REQUIRE(report);
  return *report;
}
}  // namespace

TEST_CASE("every paper_linear scenario with the self-tuning predictor improves MS by at least the paper's 2.69",
          "[scenario]") {
  for (const char* name :
       {"paper_linear_step", "paper_linear_ramp", "paper_linear_parabola", "paper_linear_sine", "paper_linear_noise"}) {
    const auto report = run(name);
    REQUIRE(report.predictor == "self_tuning");
    const auto& axis = report.axes.at(0);
    INFO(name << ": MS baseline " << axis.ms_baseline << ", MS kbc " << axis.ms_kbc);
    CHECK(axis.ms_baseline / axis.ms_kbc >= 2.69);
    CHECK(report.counters.count("timeouts") == 1);
    CHECK(report.fault_samples == 0);
    CHECK(report.firing_cap_samples == 0);
  }
}

TEST_CASE("the oracle predictor tracks the sine to within eps: MS of order eps^2, and identical on every run",
          "[scenario]") {
  const std::vector<kbc::sim::Override> oracle = {
      {"predictor.type", "oracle"}, {"trajectory.amplitude", "10"}, {"trajectory.period", "100"}, {"steps", "20000"}};
  const auto first = run("paper_linear_sine", oracle);
  const auto second = run("paper_linear_sine", oracle);
  const auto& axis = first.axes.at(0);
  CHECK(axis.ms_kbc <= 0.01 * 0.01);
  CHECK(axis.ms_kbc == second.axes.at(0).ms_kbc);  // bit for bit
  CHECK(first.iterations_mean == second.iterations_mean);
  CHECK(first.passthrough_samples == 0);
}

TEST_CASE("with noise in the plant the controlled MS after warm-up stays near the minimum-variance bound sigma^2",
          "[scenario]") {
  const auto report = run("paper_linear_noise");
  const double sigma2 = 0.1 * 0.1;
  const auto& axis = report.axes.at(0);
  INFO("MS after warm-up / sigma^2 = " << axis.ms_kbc_after_warmup / sigma2);
  CHECK(axis.ms_kbc_after_warmup >= 0.8 * sigma2);  // nothing acting through r can beat sigma^2 (d = 1)
  CHECK(axis.ms_kbc_after_warmup <= 1.5 * sigma2);
}

TEST_CASE("the search never makes the servo worse while the predictor is untrusted: those samples pass Xd through",
          "[scenario]") {
  const auto report = run("paper_linear_sine");
  const auto& axis = report.axes.at(0);
  REQUIRE(axis.warmup_samples > 0);
  for (long k = 0; k <= axis.warmup_samples; ++k) CHECK(axis.output[k] == axis.baseline_output[k]);
  for (long k = 0; k < axis.warmup_samples; ++k) CHECK(axis.reference[k] == axis.desired[k]);
}

TEST_CASE("augmented_samples counts the samples whose reference kbc moved off Xd, and only those", "[scenario]") {
  const auto report = run("paper_linear_sine");
  const auto& axis = report.axes.at(0);
  long moved = 0;
  for (long k = 0; k < report.steps; ++k) moved += axis.reference[k] != axis.desired[k];
  CHECK(axis.augmented_samples == moved);
  CHECK(axis.augmented_samples > 0);
  CHECK(axis.augmented_samples <= report.steps - axis.warmup_samples);  // never before the model is trusted
}

TEST_CASE("the two-link arm: every joint of every robot scenario improves on the servo alone", "[scenario][robot]") {
  for (const char* model : {"accurate", "inaccurate"}) {
    for (const char* trajectory : {"step", "ramp", "parabola", "sine"}) {
      const std::string name = std::string("paper_robot_") + model + "_" + trajectory;
      const auto report = run(name);
      REQUIRE(report.axes.size() == 2);
      for (const auto& axis : report.axes) {
        const double improvement = axis.ms_baseline / axis.ms_kbc;
        INFO(name << " " << axis.name << ": MS " << axis.ms_baseline << " -> " << axis.ms_kbc << " (x" << improvement
                  << ")");
        CHECK(improvement > 1.5);
        const bool smooth = std::string(trajectory) != "step";
        // The paper's factors: x32 with the accurate model, x9.2 with the inaccurate one, on every joint.
        if (smooth) CHECK(improvement >= (std::string(model) == "accurate" ? 32.0 : 9.2));
      }
    }
  }
}

TEST_CASE("the oracle of a two-link arm predicts each joint with the other at its expected reference",
          "[scenario][robot]") {
  const auto report = run("paper_robot_inaccurate_ramp", {{"predictor.type", "oracle"}});
  for (const auto& axis : report.axes) {
    INFO(axis.name << ": MS " << axis.ms_baseline << " -> " << axis.ms_kbc);
    CHECK(axis.ms_baseline / axis.ms_kbc >= 1000);  // with the other joint held at Xd instead: x15 on q2
  }
}
