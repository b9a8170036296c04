// Rules cannot corrupt the loop silently: a rule that retracts a fact the controller binds is refused
// when the file loads; a bound fact gone at run time anyway (the host retracted it) makes that sample a
// fault, passed through, and the controller asserts the fact afresh; a rule that sets a parameter
// outside its range or against a `require:` check makes that sample a fault, passed through, and the
// parameters go back to the values the sample began with. The guarded samples allocate nothing.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "alloc_counter.hpp"
#include "kbc/sim/explain.hpp"
#include "kbc/sim/report.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string source(const std::string& path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// rules/paper.yaml with one more rule.
std::string paper_with(const std::string& rule) { return read(source("rules/paper.yaml")) + "\n" + rule; }

// ":LINE:COL:" (1-based) of the character at offset `at` of `text`.
std::string location_at(const std::string& text, std::size_t at) {
  REQUIRE(at < text.size());
  const long line = std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1;
  const auto line_start = text.rfind('\n', at);
  const long column = static_cast<long>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  return ":" + std::to_string(line) + ":" + std::to_string(column) + ":";
}

// The paper's sine scenario with `rules_text` as its rule base (written to a file of its own).
kbc::sim::Scenario scenario_with_rules(const std::string& rules_text) {
  // One directory per process: CTest runs this file's test cases side by side.
  const std::string dir = "/tmp/kbc_test_rule_safety_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/rules.yaml") << rules_text;
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_sine.yaml"),
                                          {{"controller.rules", dir + "/rules.yaml"}}, d);
  INFO(d.format());
  REQUIRE(scenario);
  return *scenario;
}

kbc::sim::RunReport run_with_rules(const std::string& rules_text, kbc::sim::RunOptions options = {}) {
  kbc::Diagnostics d;
  auto report = kbc::sim::run_scenario(scenario_with_rules(rules_text), options, d);
  INFO(d.format());
  REQUIRE(report);
  return *report;
}

long fault_count(const kbc::sim::RunReport& report, const std::string& kind) {
  const auto it = report.fault_counts.find(kind);
  return it == report.fault_counts.end() ? 0 : it->second;
}

// The samples of axis 0 that were not passed through, from `from` on.
long searched_from(const kbc::sim::RunReport& report, long from) {
  long searched = 0;
  for (long k = from; k < report.steps; ++k) searched += !report.axes[0].passed_through[k];
  return searched;
}

// A rule that fires once, at sample 150, after the search: `action` is its one action.
std::string at_sample_150(const std::string& name, const std::string& action) {
  return "  - name: " + name + "\n    group: learn\n    match: {s: sample}\n    if: s.k == 150\n    then:\n      - " +
         action + "\n";
}
}  // namespace

TEST_CASE("a rule that retracts a fact the controller binds is refused when the file loads, at the retract",
          "[rules][safety]") {
  struct Case {
    const char* pattern;
    const char* binding;
  };
  const Case c = GENERATE(Case{"{n: node}", "controller.answer"}, Case{"{n: sample}", "controller.sample"},
                          Case{"{n: experience}", "controller.learned"});
  const std::string text = paper_with("  - name: drop\n    group: learn\n    match: " + std::string(c.pattern) +
                                      "\n    if: n.k > 100\n    then:\n      - retract: n\n");
  kbc::Diagnostics d;
  const auto rules = kbc::RuleBase::load_string(text, "paper_drop.yaml", d);
  INFO(d.format());
  CHECK(!rules);
  const std::size_t variable = text.find("retract: n") + std::string("retract: ").size();
  CHECK_THAT(d.format(),
             Catch::Contains("paper_drop.yaml" + location_at(text, variable) + " error: rule 'drop': retract of 'n'"));
  CHECK_THAT(d.format(), Catch::Contains(c.binding));
}

TEST_CASE("a rule may still retract facts of templates the controller does not bind", "[rules][safety]") {
  std::string text = read(source("rules/paper.yaml"));
  const std::string templates = "templates:\n";
  text.insert(text.find(templates) + templates.size(), "  note: {x: 0}\n");
  text += "\n  - name: drop_note\n    group: learn\n    match: {t: note}\n    then:\n      - retract: t\n";
  kbc::Diagnostics d;
  CHECK(kbc::RuleBase::load_string(text, "paper_note.yaml", d));
  INFO(d.format());
  CHECK(!d.has_errors());
}

TEST_CASE(
    "a bound fact the host retracts makes that sample a fault passed through, and the controller asserts it afresh",
    "[safety]") {
  const std::string which = GENERATE(as<std::string>{}, "node", "sample", "experience");
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_sine.yaml"), {}, d);
  REQUIRE(scenario);
  kbc::sim::RunOptions options;
  options.before_step = [&](long k, kbc::Controller& c) {  // what no loader can see: the engine's API
    if (k != 150) return;
    const int t = *c.engine().rules().find_template(which);
    const std::vector<kbc::FactId> facts = c.engine().memory().facts_of(t);
    for (kbc::FactId f : facts) c.engine().retract(f);
  };
  const auto report = kbc::sim::run_scenario(*scenario, options, d);
  INFO(d.format());
  REQUIRE(report);
  INFO("retracted " << which << ": MS " << report->axes[0].ms_kbc << " vs servo alone " << report->axes[0].ms_baseline);
  CHECK(fault_count(*report, "retracted_binding") == 1);
  CHECK(report->axes[0].passed_through[150]);
  CHECK(report->axes[0].reference[150] == report->axes[0].desired[150]);
  CHECK(searched_from(*report, 151) > 100);  // asserted afresh: the search runs again from the next sample
  CHECK(report->axes[0].ms_kbc < report->axes[0].ms_baseline);
}

TEST_CASE(
    "a rule that breaks a parameter's premise makes that sample a fault, passed through, and the parameters are "
    "restored",
    "[safety]") {
  struct Case {
    const char* action;
    const char* parameter;
    double restored;
  };
  const Case c = GENERATE(Case{"set: {a0: 50}", "a0", -30},  // require: a0 < b0, a0 < 0 < b0
                          Case{"set: {K: 0.95}", "K", 0.6},  // in its range (0, 1); require: K <= K_high
                          Case{"set: {K: 2}", "K", 0.6},     // outside its range: the engine refuses the write
                          Case{"set: {N: 0.5}", "N", 60});   // not a whole number
  double after_run = 0;
  kbc::sim::RunOptions options;
  options.after_run = [&](kbc::Controller& controller) {
    after_run = controller.engine().parameter(*controller.engine().rules().find_parameter(c.parameter));
  };
  const auto report = run_with_rules(paper_with(at_sample_150("sabotage", c.action)), options);
  INFO(c.action << ": MS " << report.axes[0].ms_kbc << " vs servo alone " << report.axes[0].ms_baseline);
  CHECK(fault_count(report, "parameter_premise") == 1);
  CHECK(report.fault_samples == 1);
  CHECK(report.axes[0].passed_through[150]);
  CHECK(report.axes[0].reference[150] == report.axes[0].desired[150]);
  CHECK(after_run == c.restored);
  CHECK(searched_from(report, 151) > 100);
  CHECK(report.axes[0].ms_kbc < report.axes[0].ms_baseline);
}

TEST_CASE("kbc explain and the summary name the fault", "[safety][explain]") {
  const kbc::sim::Scenario scenario = scenario_with_rules(paper_with(at_sample_150("sabotage", "set: {a0: 50}")));
  std::ostringstream explained;
  kbc::sim::RunOptions options;  // as kbc explain --step 150 runs it
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == 150) c.engine().set_tracing(true);
  };
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k != 150) return;
    kbc::sim::ExplainRequest request;
    request.step = k;
    kbc::sim::explain_sample(explained, c, request, "y", scenario.trajectory->value(0, k),
                             scenario.trajectory->value(0, k + 1), c.last_output(0));
  };
  kbc::Diagnostics d;
  const auto report = kbc::sim::run_scenario(scenario, options, d);
  REQUIRE(report);
  CHECK_THAT(explained.str(), Catch::Contains("sabotage  [group learn"));
  CHECK_THAT(explained.str(), Catch::Contains("(passed through: fault parameter_premise)"));
  std::ostringstream table;
  kbc::sim::print_summary_table(table, *report);
  CHECK_THAT(table.str(), Catch::Contains("parameter_premise 1"));
  CHECK_THAT(kbc::sim::summary_json(*report), Catch::Contains("\"parameter_premise\""));
}

TEST_CASE("the rules' own parameter changes that keep the premises are no fault", "[safety]") {
  // widen_upper_bound and timeout set b0 and K; a change within the premises is kept.
  const auto report = run_with_rules(paper_with(at_sample_150("tighten", "set: {K: 0.7, b0: 40}")));
  CHECK(fault_count(report, "parameter_premise") == 0);
  CHECK(report.fault_samples == 0);
}

TEST_CASE("the guarded samples allocate nothing: a retracted bound fact and a broken premise, each sample",
          "[safety][allocation]") {
  // Every tenth sample a rule breaks a0's premise; every tenth (shifted by five) the host retracts the node.
  const std::string rule =
      "  - name: sabotage\n    group: learn\n    match: {s: sample}\n    if: s.k % 10 == 0\n"
      "    then:\n      - set: {a0: 50}\n";
  std::size_t allocations = 0;
  long guarded_samples = 0;
  kbc::sim::RunOptions options;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k < 100) return;  // warm-up
    if (k % 10 == 5) {
      const std::vector<kbc::FactId> facts = c.engine().memory().facts_of(*c.engine().rules().find_template("node"));
      for (kbc::FactId f : facts) c.engine().retract(f);
    }
    allocations -= alloc_counter::count();
    alloc_counter::arm(true);  // only the step is counted: the runner's before and after are not
  };
  options.after_step = [&](long k, kbc::Controller& c) {
    if (k < 100) return;
    alloc_counter::arm(false);
    allocations += alloc_counter::count();
    guarded_samples += c.report(0).passed_through;
  };
  const auto report = run_with_rules(paper_with(rule), options);
  CHECK(allocations == 0);
  REQUIRE(!report.axes[0].faults.empty());
  for (long k = 100; k < report.steps; ++k) {
    const std::string fault = kbc::to_string(report.axes[0].faults[k]);
    INFO("k = " << k);
    CHECK(fault == (k % 10 == 0 ? "parameter_premise" : k % 10 == 5 ? "retracted_binding" : ""));
  }
  CHECK(guarded_samples == (report.steps - 100) / 10 * 2);
}
