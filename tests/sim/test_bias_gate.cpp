// The self-tuning predictor's bias gate (predictor.bias_gate): an offset on kbc's reading alone (the servo's
// own sensor fine) is found as a jump after which the model from before it predicts the readings less the
// jump; the offset is taken out, and the true output tracks Xd, not Xd less the offset.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

#include "alloc_counter.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "kbc/sim/explain.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

kbc::sim::RunReport run(const std::string& scenario, const std::vector<kbc::sim::Override>& overrides = {},
                        const kbc::sim::RunOptions& options = {}) {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(scenario, overrides, d);
  INFO(d.format());
  REQUIRE(s);
  auto r = kbc::sim::run_scenario(*s, options, d);
  INFO(d.format());
  REQUIRE(r);
  return *r;
}

// The paper's loop, the move of the fresh held-out bias cases, a bias of `value` on kbc's reading.
std::vector<kbc::sim::Override> bias(long from, long to, double value, bool gate) {
  return {{"steps", "300"},
          {"trajectory",
           "{type: segments, pieces: [{type: hold, samples: 20}, {type: move, to: 8, samples: 30}, {type: hold, "
           "samples: 60}, {type: move, to: -8, samples: 60}, {type: hold, samples: 130}]}"},
          {"faults", "[{kind: sensor_bias, from: " + std::to_string(from) + ", to: " + std::to_string(to) +
                         ", value: " + std::to_string(value) + "}]"},
          {"predictor.bias_gate", gate ? "true" : "false"}};
}
}  // namespace

TEST_CASE("a bias on kbc's reading that starts at rest: the true output over the fault no worse than the servo's",
          "[faults][bias_gate]") {
  const auto gated = run(source("scenarios/paper_linear_sine.yaml"), bias(80, 140, 2.0, true));
  REQUIRE(gated.fault_outcomes.size() == 1);
  const auto& o = gated.fault_outcomes[0];
  INFO("MS over the fault " << o.ms_kbc << " against the servo alone " << o.ms_baseline);
  CHECK(o.ms_kbc <= o.ms_baseline);
  CHECK(gated.axes[0].ms_kbc < gated.axes[0].ms_baseline);
  // What it decided shows in the trace: the offset taken out during the fault, none after its end is found.
  const auto& s = gated.axes[0];
  CHECK(std::fabs(s.reading_offset[130] - 2.0) < 1e-3);
  CHECK(std::fabs(s.reading_offset[200]) < 1e-3);
  // Found at the trial's end, 8 readings after the jump, no sooner.
  for (long k = 0; k < 80 + kbc::bias_trial_samples; ++k) CHECK(s.reading_offset[k] == 0.0);
  CHECK(std::fabs(s.reading_offset[80 + kbc::bias_trial_samples] - 2.0) < 1e-3);
  // Without the gate the model relearns with the bias in it and holds the true output off Xd.
  const auto plain = run(source("scenarios/paper_linear_sine.yaml"), bias(80, 140, 2.0, false));
  REQUIRE(plain.fault_outcomes.size() == 1);
  CHECK(plain.fault_outcomes[0].ms_kbc > plain.fault_outcomes[0].ms_baseline);
  for (long k = 0; k <= plain.steps; ++k) CHECK(plain.axes[0].reading_offset[k] == 0.0);
}

TEST_CASE("a bias on kbc's reading that starts mid-move and ends at rest: no worse than the servo over the fault",
          "[faults][bias_gate]") {
  const auto gated = run(source("scenarios/paper_linear_sine.yaml"), bias(130, 220, -1.5, true));
  REQUIRE(gated.fault_outcomes.size() == 1);
  const auto& o = gated.fault_outcomes[0];
  INFO("MS over the fault " << o.ms_kbc << " against the servo alone " << o.ms_baseline);
  CHECK(o.ms_kbc <= o.ms_baseline);
  CHECK(std::fabs(gated.axes[0].reading_offset[200] + 1.5) < 1e-3);
  CHECK(std::fabs(gated.axes[0].reading_offset[260]) < 1e-3);
}

TEST_CASE("the bias gate's trials and the offset's removal allocate nothing in the step",
          "[faults][bias_gate][allocation]") {
  std::size_t allocations = 0;
  kbc::sim::RunOptions options;
  options.before_step = [&](long k, kbc::Controller&) {
    if (k < 30) return;  // warm-up
    allocations -= alloc_counter::count();
    alloc_counter::arm(true);  // only the step is counted
  };
  options.after_step = [&](long k, kbc::Controller&) {
    if (k < 30) return;
    alloc_counter::arm(false);
    allocations += alloc_counter::count();
  };
  const auto report = run(source("scenarios/paper_linear_sine.yaml"), bias(80, 140, 2.0, true), options);
  CHECK(std::fabs(report.axes[0].reading_offset[130] - 2.0) < 1e-3);  // a trial confirmed, another at the end
  CHECK(allocations == 0);
}

TEST_CASE("kbc explain names the offset the bias gate takes out of the reading", "[faults][bias_gate][explain]") {
  std::ostringstream out;
  kbc::sim::RunOptions options;
  options.stop_after = 100;
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k != 100) return;
    kbc::sim::ExplainRequest request;
    request.step = k;
    kbc::sim::explain_sample(out, c, request, "y", 8.0, 8.0, c.last_output(0));
  };
  run(source("scenarios/paper_linear_sine.yaml"), bias(80, 140, 2.0, true), options);
  CHECK_THAT(out.str(), Catch::Contains("reading offset: the predictor's bias gate takes 2"));
}
