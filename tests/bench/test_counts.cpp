// Counts, not times (the CI check): on the paper's scenarios the control step makes no heap
// allocation after warm-up, its firings and iterations stay within the rule base's bounds, and it
// decides exactly as the hand-written search of tools/bench/src/bench_hand.cpp does - with several axes
// and with many rules that never match too. The measuring loop is `kbc bench`'s own (run_bench);
// allocations are counted by the allocation hook that the kbc binary has too
// (tools/bench/alloc_counter/alloc_counter.cpp).
#include <sched.h>

#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>
#include <string>

#include "alloc_counter.hpp"
#include "bench.hpp"
#include "bench_hand.hpp"

namespace {

std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

kbc::sim::Scenario scenario(const std::string& name, const std::string& predictor) {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(source("scenarios/" + name + ".yaml"), {{"predictor.type", predictor}}, d);
  INFO(d.format());
  REQUIRE(s);
  return *s;
}

// What these tests run kbc bench with: 50 steps of warm-up, no runner, the rule file loaded once.
kbc::bench::BenchOptions options_for(long steps) {
  kbc::bench::BenchOptions options;
  options.steps = steps;
  options.warmup = 50;
  options.runner = false;
  options.load_repeats = 1;
  return options;
}

kbc::bench::BenchReport bench(const kbc::sim::Scenario& s, const kbc::bench::BenchOptions& options) {
  kbc::Diagnostics d;
  auto report = kbc::bench::run_bench(s, options, d);
  INFO(d.format());
  REQUIRE(report);
  return *report;
}

kbc::bench::BenchReport bench(const kbc::sim::Scenario& s, long steps, int axes = 0, int irrelevant = 0) {
  kbc::bench::BenchOptions options = options_for(steps);
  options.axes = axes;
  options.irrelevant = irrelevant;
  return bench(s, options);
}

// What every paper scenario must show.
void check_paper_counts(const kbc::bench::BenchReport& r) {
  INFO(r.scenario << " (" << r.predictor << ", " << r.axes << " axes, " << r.rules << " rules)");
  REQUIRE(r.has_hand_written);
  CHECK(r.allocations_counted);
  CHECK(r.engine.allocations == 0);
  CHECK(r.hand_written.allocations == 0);
  CHECK(r.reference_mismatches == 0);
  CHECK(r.firing_mismatches == 0);
  CHECK(r.max_reference_difference == 0.0);  // the same arithmetic in the same order: the same bits
  CHECK(r.firing_cap_samples == 0);
  CHECK(r.fault_samples == 0);
  CHECK(r.engine.iterations_max <= r.iteration_bound * r.axes);
  CHECK(r.engine.firings_max <= r.firing_bound * r.axes);
  CHECK(r.engine.firings_per_step > 3.0 * r.axes);  // the search really ran: start, iterations, stop, learn
  CHECK(r.engine.firings_per_step == Approx(r.hand_written.firings_per_step));
  CHECK(r.engine.iterations_per_step == Approx(r.hand_written.iterations_per_step));
  CHECK(kbc::bench::check_counts(r).empty());
}

}  // namespace

TEST_CASE("the control step allocates nothing after warm-up and decides as the hand-written search", "[counts]") {
  const std::string name = GENERATE(as<std::string>{}, "paper_linear_sine", "paper_linear_step", "paper_linear_noise",
                                    "paper_robot_accurate_sine");
  const std::string predictor = GENERATE(as<std::string>{}, "self_tuning", "oracle");
  check_paper_counts(bench(scenario(name, predictor), 600));
}

TEST_CASE("the inaccurate arm with coupling: outputs, the prior and the offset allocates nothing after warm-up",
          "[counts][coupling]") {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(
      source("scenarios/paper_robot_inaccurate_sine.yaml"),
      {{"predictor.coupling", "outputs"}, {"predictor.offset", "true"}, {"predictor.prior", "nominal"}}, d);
  INFO(d.format());
  REQUIRE(s);
  check_paper_counts(bench(*s, 600));
}

TEST_CASE("the issue's sine: amplitude 10, period 100, oracle: about 10 iterations and 17 firings per step",
          "[counts]") {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(
      source("scenarios/paper_linear_sine.yaml"),
      {{"predictor.type", "oracle"}, {"trajectory.amplitude", "10"}, {"trajectory.period", "100"}}, d);
  REQUIRE(s);
  const auto r = bench(*s, 2000);
  check_paper_counts(r);
  // The decision tree's depth on this trajectory (N = 60 is never reached: no timeout).
  CHECK(r.engine.iterations_per_step == Approx(10.28).margin(0.2));
  CHECK(r.engine.iterations_max <= 15);
  CHECK(r.engine.firings_per_step == Approx(17.28).margin(0.3));
  CHECK(r.engine.predictions_per_step == Approx(r.engine.iterations_per_step + 1));
}

TEST_CASE("several axes: the same decisions per axis, no allocation", "[counts]") {
  const int axes = GENERATE(2, 8, 32);
  const auto one = bench(scenario("paper_linear_sine", "oracle"), 300, 1);
  const auto many = bench(scenario("paper_linear_sine", "oracle"), 300, axes);
  check_paper_counts(many);
  INFO(axes << " axes");
  CHECK(many.engine.firings_per_step == Approx(axes * one.engine.firings_per_step));
  CHECK(many.engine.iterations_per_step == Approx(axes * one.engine.iterations_per_step));
}

TEST_CASE("rules that never match never fire, change nothing and allocate nothing", "[counts]") {
  const int factor = GENERATE(10, 100);
  const auto plain = bench(scenario("paper_linear_sine", "self_tuning"), 300);
  const auto crowded = bench(scenario("paper_linear_sine", "self_tuning"), 300, 0, factor);
  INFO(factor << "x irrelevant rules");
  CHECK(crowded.irrelevant_rules == factor * plain.rules);
  check_paper_counts(crowded);
  CHECK(crowded.engine.firings_per_step == Approx(plain.engine.firings_per_step));
  CHECK(crowded.engine.iterations_per_step == Approx(plain.engine.iterations_per_step));
}

TEST_CASE("the irrelevant rules are what they say: other templates, groups, bands, joins", "[counts]") {
  std::string why;
  const std::string text = kbc::bench::with_irrelevant_rules(
      "kbc: 1\nname: x\ntemplates:\n  sample: {axis: 0, k: -1, desired: 0, target: 0}\n  node: {axis: 0, e: 0, c: 0, "
      "best_c: 0, done: 1, back: 0}\ngroups: [start, search]\nrules:\n  - name: r\n    group: search\n    match: "
      "{n: node}\n    then:\n      - set: {n.c: 1}\n",
      1, 5, why);
  INFO(why);
  REQUIRE(!text.empty());
  kbc::Diagnostics d;
  auto rules = kbc::RuleBase::load_string(text, "irrelevant.yaml", d);
  INFO(d.format() << text);
  REQUIRE(rules);
  CHECK(rules->rules.size() == 6);
  CHECK(rules->find_template("bench_other"));
  CHECK(rules->groups.back() == "bench_idle");
  CHECK(kbc::bench::with_irrelevant_rules("kbc: 1\nrules:\n  - name: r\n", 1, 1, why).empty());
}

TEST_CASE("kbc bench --realtime measures the same counts, says what took effect and puts the thread back", "[counts]") {
  const int policy_before = sched_getscheduler(0);
  cpu_set_t cpus_before;
  REQUIRE(sched_getaffinity(0, sizeof cpus_before, &cpus_before) == 0);
  kbc::bench::BenchOptions options = options_for(3000);
  options.realtime = true;
  const auto report = bench(scenario("paper_linear_sine", "oracle"), options);
  check_paper_counts(report);
  const auto& rt = report.realtime;
  CHECK(rt.requested);
  // Each measure either took effect or is reported as not having done so.
  const auto warned = [&](const std::string& call) {
    for (const auto& w : rt.warnings)
      if (w.find(call) != std::string::npos) return true;
    return false;
  };
  CHECK((rt.mlockall || warned("mlockall")));
  CHECK((rt.sched_fifo || warned("pthread_setschedparam")));
  CHECK((rt.cpu >= 0 || warned("sched_")));
  CHECK(rt.involuntary_switches >= 0);  // measured
  CHECK(rt.pauses >= 0);
  CHECK(kbc::bench::bench_json(report).find("\"realtime\": {\"mlockall\"") != std::string::npos);
  // back as it was
  CHECK(sched_getscheduler(0) == policy_before);
  cpu_set_t cpus_after;
  REQUIRE(sched_getaffinity(0, sizeof cpus_after, &cpus_after) == 0);
  CHECK(CPU_EQUAL(&cpus_before, &cpus_after));
}

TEST_CASE("without --realtime the JSON says so", "[counts]") {
  const auto report = bench(scenario("paper_linear_sine", "oracle"), 300);
  CHECK_FALSE(report.realtime.requested);
  CHECK(report.realtime.warnings.empty());
  CHECK(kbc::bench::bench_json(report).find("\"realtime\": null") != std::string::npos);
}

TEST_CASE("the machine floor is timed in the same loop, allocates nothing, and can be left out", "[counts]") {
  const kbc::sim::Scenario s = scenario("paper_linear_sine", "oracle");
  const auto with = bench(s, 300);
  CHECK(with.has_machine_floor);
  CHECK(with.machine_floor_allocations == 0);
  CHECK(with.machine_floor.median > 0);  // a time was taken for it (not a bound on one)
  CHECK(kbc::bench::bench_json(with).find("\"machine_floor\": {\"us_per_step\": {\"median\": ") != std::string::npos);
  kbc::bench::BenchReport bad = with;
  bad.machine_floor_allocations = 1;
  CHECK(kbc::bench::check_counts(bad).size() == kbc::bench::check_counts(with).size() + 1);

  kbc::bench::BenchOptions options = options_for(300);
  options.machine_floor = false;
  const auto without = bench(s, options);
  CHECK_FALSE(without.has_machine_floor);
  CHECK(kbc::bench::bench_json(without).find("\"machine_floor\": null") != std::string::npos);
  CHECK(without.reference_mismatches == 0);  // the other loops decide as before
}

TEST_CASE("the count check fails when it must", "[counts]") {
  SECTION("a rule that decides differently from the hand-written search is caught") {
    kbc::sim::Scenario s = scenario("paper_linear_sine", "oracle");
    std::string text;
    {
      kbc::Diagnostics d;
      std::ifstream in(source("rules/paper.yaml"));
      std::ostringstream all;
      all << in.rdbuf();
      text = all.str();
    }
    const std::string from = "n.c: n.a + (n.b - n.a) * K";
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), "n.c: n.a + (n.b - n.a) * K * 0.99");
    kbc::Diagnostics d;
    s.rules = kbc::RuleBase::load_string(text, source("rules/paper.yaml"), d);
    INFO(d.format());
    REQUIRE(s.rules);
    const auto r = bench(s, 200);
    CHECK(r.reference_mismatches > 0);
    CHECK(!kbc::bench::check_counts(r).empty());
  }
  SECTION("allocations, counts out of bounds and a firing cap are reported") {
    kbc::bench::BenchReport r;
    r.allocations_counted = true;
    r.axes = 1;
    r.iteration_bound = 60;
    r.firing_bound = 123;
    CHECK(kbc::bench::check_counts(r).empty());
    r.engine.allocations = 1;
    CHECK(kbc::bench::check_counts(r).size() == 1);
    r.engine.allocations = 0;
    r.engine.iterations_max = 61;
    CHECK(kbc::bench::check_counts(r).size() == 1);
    r.engine.iterations_max = 0;
    r.engine.firings_max = 124;
    CHECK(kbc::bench::check_counts(r).size() == 1);
    r.engine.firings_max = 0;
    r.firing_cap_samples = 1;
    CHECK(kbc::bench::check_counts(r).size() == 1);
    r.firing_cap_samples = 0;
    r.allocations_counted = false;
    CHECK(kbc::bench::check_counts(r).size() == 1);
  }
}

TEST_CASE("the hand-written search declines what it does not implement", "[counts]") {
  std::string why;
  const kbc::sim::Scenario learned = [] {
    kbc::Diagnostics d;
    auto s = kbc::sim::load_scenario(source("scenarios/paper_linear_sine_learned.yaml"), {}, d);
    REQUIRE(s);
    return *s;
  }();
  CHECK(!kbc::bench::hand_parameters(*learned.rules, learned.parameters, why));
  CHECK(why.find("learn_start") != std::string::npos);
  const kbc::sim::Scenario plain = scenario("paper_linear_sine", "oracle");
  auto p = kbc::bench::hand_parameters(*plain.rules, plain.parameters, why);
  REQUIRE(p);
  CHECK(p->K == 0.6);
  CHECK(p->N == 60);
  CHECK(p->bound_action == 3);
}
