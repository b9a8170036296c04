// Live reload keeps the summary right: per-rule firing counts and `counter:` totals survive any
// sequence of reloads (rules removed, added, renamed), each count under the name it was earned by,
// and they add up to the firings.
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "runner.hpp"
#include "watch.hpp"

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
std::string paper_rules() { return read(std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml"); }
// The rule `name`'s block in paper.yaml, from its "- name:" line to the next rule's.
std::string without_rule(std::string text, const std::string& name) {
  const auto from = text.find("  - name: " + name + "\n");
  REQUIRE(from != std::string::npos);
  const auto to = text.find("  - name: ", from + 1);
  REQUIRE(to != std::string::npos);
  return text.erase(from, to - from);
}
std::string renamed(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find("  - name: " + from + "\n");
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size() + 11, "  - name: " + to + "\n");
}
// A rule that fires once per searched sample and axis (after the search, in the learn group).
const std::string done_rule =
    "  - name: note_search_done\n    group: learn\n    counter: searches_done\n    match: {n: node}\n"
    "    if: [n.done == 1]\n    then:\n      - set: {n.back: n.back}\n";

std::shared_ptr<const kbc::RuleBase> rules_from(const std::string& text) {
  kbc::Diagnostics d;
  auto rules = kbc::RuleBase::load_string(text, "paper_edited.yaml", d);
  INFO(d.format());
  REQUIRE(rules);
  return rules;
}

}  // namespace

TEST_CASE("rule counts stay per rule name across reloads that remove, add and rename rules", "[reload]") {
  kbc::Diagnostics d;
  auto scenario = kbc::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml", {}, d);
  REQUIRE(scenario);
  const std::string original = paper_rules();
  const std::string removed = without_rule(original, "remember_best");  // every later rule's index shifts down
  const std::string added = removed + done_rule;
  const std::string renamed_too = renamed(added, "converged", "converged_within_eps");
  const std::map<long, std::shared_ptr<const kbc::RuleBase>> reloads = {
      {60, rules_from(removed)}, {120, rules_from(added)}, {180, rules_from(renamed_too)}, {240, rules_from(original)}};

  // What fired, read independently from each sample's trace, under the name and counter of the rule
  // base that ran it: the agenda's firings, and the goal rules that backward chaining fired (the
  // proofs they ended; a run's firing count, report.firings, leaves those out).
  std::map<std::string, std::uint64_t> fired, counted;
  std::uint64_t proved = 0;
  kbc::RunOptions options;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == 0) c.engine().set_tracing(true);
    if (reloads.count(k)) {
      kbc::Diagnostics why;
      CHECK(c.reload(reloads.at(k), why));
      INFO(why.format());
    }
  };
  options.after_step = [&](long, kbc::Controller& c) {
    const auto& rules = c.engine().rules().rules;
    REQUIRE(c.engine().trace().dropped() == 0);
    auto count = [&](int rule) {
      ++fired[rules[rule].name];
      if (!rules[rule].counter.empty()) ++counted[rules[rule].counter];
    };
    for (const kbc::Firing& f : c.engine().trace().firings()) count(f.rule);
    for (const kbc::ProofStep& p : c.engine().trace().proofs())
      if (p.outcome == kbc::ProofStep::Outcome::proved) ++proved, count(p.rule);
  };
  auto report = kbc::run_scenario(*scenario, options, d);
  INFO(d.format());
  REQUIRE(report);

  for (const auto& [name, count] : fired) {
    INFO("rule " << name);
    CHECK(report->rules_fired[name] == count);
  }
  for (const auto& [name, count] : report->rules_fired) {
    INFO("rule " << name);
    CHECK(fired[name] == count);
  }
  for (const auto& [name, count] : counted) {
    INFO("counter " << name);
    CHECK(report->counters[name] == count);
  }
  // The removed rule kept what it earned before sample 60 and again from 240; the renamed one earned
  // under each name; the added rule counted each searched sample from 120 on (one axis).
  CHECK(report->rules_fired.at("remember_best") > 0);
  CHECK(report->rules_fired.at("converged") > 0);
  CHECK(report->rules_fired.at("converged_within_eps") > 0);
  CHECK(report->rules_fired.at("note_search_done") == 120);
  CHECK(report->counters.at("searches_done") == 120);
  const std::uint64_t by_rule = std::accumulate(report->rules_fired.begin(), report->rules_fired.end(), std::uint64_t{0},
                                                [](std::uint64_t sum, const auto& entry) { return sum + entry.second; });
  const std::uint64_t firings = std::accumulate(report->firings.begin(), report->firings.end(), std::uint64_t{0});
  CHECK(proved > 0);
  CHECK(by_rule == firings + proved);
}
