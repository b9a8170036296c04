// kbc explain: the firings of one sample with the values they saw, and why a rule did not fire.
#include <catch2/catch.hpp>
#include <sstream>

#include "kbc/sim/explain.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string explain(long step, std::optional<std::string> why_not = std::nullopt) {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml", {}, d);
  REQUIRE(scenario);
  std::ostringstream out;
  kbc::sim::RunOptions options;
  options.stop_after = step;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == step) c.engine().set_tracing(true);
  };
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k != step) return;
    kbc::sim::ExplainRequest request;
    request.step = step;
    request.why_not = why_not;
    kbc::sim::explain_sample(out, c, request, "y", scenario->trajectory->value(0, k),
                             scenario->trajectory->value(0, k + 1), c.last_output(0));
  };
  REQUIRE(kbc::sim::run_scenario(*scenario, options, d));
  return out.str();
}
}  // namespace

TEST_CASE("explain lists a sample's firings with the values their conditions saw, the proof and the reference",
          "[explain]") {
  const std::string text = explain(150);
  CHECK_THAT(text, Catch::Contains("1. new_sample  [group start, salience 0]"));
  CHECK_THAT(text, Catch::Contains("because n.k != s.k  (n.k = 149, s.k = 150)"));
  CHECK_THAT(text, Catch::Contains("goal start_node(node#"));
  CHECK_THAT(text, Catch::Contains("proved by start_at_root"));
  CHECK_THAT(text, Catch::Contains("converged  [group search, salience 30]"));
  CHECK_THAT(text, Catch::Contains("reference: Xr(k) = Xd(k) + c ="));
  CHECK_THAT(text, Catch::Contains("changed: n.k 149 -> 150"));
}

TEST_CASE("explain --why-not says which condition failed, with its values, at each point of the sample", "[explain]") {
  const std::string text = explain(150, "timeout");
  CHECK_THAT(text, Catch::Contains("why not 'timeout'"));
  CHECK_THAT(text, Catch::Contains("condition 3 'n.iter >= N' fails (n.iter = 0, N = 60)"));
  CHECK_THAT(text, Catch::Contains("at the end: condition 1 'n.done == 0' fails (n.done = 1)"));
}

TEST_CASE("explain before the predictor is trusted says the sample was passed through", "[explain]") {
  const std::string text = explain(2);
  CHECK_THAT(text, Catch::Contains("passed through"));
  CHECK_THAT(text, Catch::Contains("(none: no rule fired for this axis)"));
}

TEST_CASE("why-not for a goal rule says which rule proved the goal first", "[explain]") {
  kbc::Diagnostics d;
  auto scenario =
      kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine_learned.yaml", {}, d);
  REQUIRE(scenario);
  std::ostringstream out;
  kbc::sim::RunOptions options;
  options.stop_after = 150;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == 150) c.engine().set_tracing(true);
  };
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k != 150) return;
    kbc::sim::ExplainRequest request;
    request.step = 150;
    request.why_not = "start_at_root";
    kbc::sim::explain_sample(out, c, request, "y", 0, 0, c.last_output(0));
  };
  REQUIRE(kbc::sim::run_scenario(*scenario, options, d));
  CHECK_THAT(out.str(), Catch::Contains("proved first by 'start_from_experience' (salience 10 against this rule's 0"));
}
