// Live reload keeps the summary right: per-rule firing counts and `counter:` totals survive any
// sequence of reloads (rules removed, added, renamed), each count under the name it was earned by,
// and they add up to the firings; the watcher loads only a complete, settled file and says when the
// file is gone.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "kbc/sim/runner.hpp"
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

std::unique_ptr<kbc::Controller> sine_controller(const kbc::sim::Scenario& scenario) {
  kbc::ControllerOptions options = scenario.controller;
  options.functions.emplace_back("ask_operator", [](const double* args, int) { return args[2]; });
  kbc::Diagnostics d;
  auto c = kbc::Controller::create(scenario.rules, kbc::sim::make_predictor(scenario), scenario.subsystem->axes(),
                                   scenario.parameters, options, d);
  INFO(d.format());
  REQUIRE(c);
  return c;
}
}  // namespace

TEST_CASE("rule counts stay per rule name across reloads that remove, add and rename rules", "[reload]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml", {}, d);
  REQUIRE(scenario);
  const std::string original = paper_rules();
  const std::string removed = without_rule(original, "remember_best");  // every later rule's index shifts down
  const std::string added = removed + done_rule;
  const std::string renamed_too = renamed(added, "converged", "converged_within_eps");
  const std::map<long, std::shared_ptr<const kbc::RuleBase>> reloads = {
      {60, rules_from(removed)},
      {120, rules_from(added)},
      {180, rules_from(renamed_too)},
      {240, rules_from(removed)}};  // it ends on fewer rules than it started

  // What fired, read independently from each sample's trace, under the name and counter of the rule
  // base that ran it: the agenda's firings, and the goal rules that backward chaining fired (the
  // proofs they ended; a run's firing count, report.firings, leaves those out).
  std::map<std::string, std::uint64_t> fired, counted;
  std::uint64_t proved = 0;
  kbc::sim::RunOptions options;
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
  auto report = kbc::sim::run_scenario(*scenario, options, d);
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
  // The removed rule kept what it earned before sample 60; the renamed one earned
  // under each name; the added rule counted each searched sample from 120 on (one axis).
  CHECK(report->rules_fired.at("remember_best") > 0);
  CHECK(report->rules_fired.at("converged") > 0);
  CHECK(report->rules_fired.at("converged_within_eps") > 0);
  CHECK(report->rules_fired.at("note_search_done") == 120);
  CHECK(report->counters.at("searches_done") == 120);
  const std::uint64_t by_rule =
      std::accumulate(report->rules_fired.begin(), report->rules_fired.end(), std::uint64_t{0},
                      [](std::uint64_t sum, const auto& entry) { return sum + entry.second; });
  const std::uint64_t firings = std::accumulate(report->firings.begin(), report->firings.end(), std::uint64_t{0});
  CHECK(proved > 0);
  CHECK(by_rule == firings + proved);
}

namespace {
struct WatchedCopy {  // a copy of rules/paper.yaml to edit, a controller on the sine, a watcher with a test clock
  // One directory per process: CTest runs the watcher's test cases side by side.
  std::string dir = "/tmp/kbc_test_watch_" + std::to_string(::getpid()), path = dir + "/paper.yaml";
  std::optional<kbc::sim::Scenario> scenario;
  std::unique_ptr<kbc::Controller> controller;
  double now = 0;
  std::optional<kbc::RuleWatcher> watcher;
  std::ostringstream messages;
  WatchedCopy() {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    write(paper_rules());
    kbc::Diagnostics d;
    scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml", {}, d);
    REQUIRE(scenario);
    controller = sine_controller(*scenario);
    watcher.emplace(path, 0.1, [this] { return now; });
  }
  void write(const std::string& text) { std::ofstream(path, std::ios::binary) << text; }
  bool poll_at(double t, long sample) {
    now = t;
    return watcher->poll(*controller, sample, messages);
  }
  bool running(const std::string& rule) const {
    for (const auto& r : controller->engine().rules().rules)
      if (r.name == rule) return true;
    return false;
  }
};
}  // namespace

TEST_CASE("the watcher loads a rule file only once it is complete and unchanged for the settle time", "[reload]") {
  WatchedCopy w;
  const std::string original = paper_rules(), edited = original + done_rule;
  // Half written: a prefix that parses (it ends before the rule `timeout`), without the new rule.
  const std::string prefix = edited.substr(0, edited.find("  - name: timeout"));
  {
    kbc::Diagnostics d;
    INFO(d.format());
    REQUIRE(kbc::RuleBase::load_string(prefix, "prefix.yaml", d));
  }
  w.write(prefix);
  CHECK_FALSE(w.poll_at(0.0, 10));   // a change seen: recorded, not loaded
  CHECK_FALSE(w.poll_at(0.05, 11));  // unchanged, but not yet for the settle time
  w.write(edited);                   // the rest arrives
  CHECK_FALSE(w.poll_at(0.2, 12));   // changed again: waits once more
  CHECK_FALSE(w.poll_at(0.25, 13));
  CHECK(w.watcher->accepted() == 0);
  CHECK(w.running("timeout"));  // the prefix never ran
  CHECK(w.poll_at(0.35, 14));   // complete and settled
  CHECK(w.watcher->accepted() == 1);
  CHECK(w.running("note_search_done"));
  CHECK(w.running("timeout"));
  CHECK_THAT(w.messages.str(), Catch::Contains("reloaded before sample 14"));
  CHECK_FALSE(w.poll_at(10.0, 15));  // nothing new

  // The same size and modification time, other content (a rewrite within the file clock's tick):
  // the content hash tells them apart.
  std::string same_size = edited;
  same_size.replace(same_size.find("note_search_done"), 16, "note_search_fine");
  const auto stamp = std::filesystem::last_write_time(w.path);
  w.write(original + done_rule + "#\n");
  std::filesystem::last_write_time(w.path, stamp + std::chrono::seconds(1));
  CHECK_FALSE(w.poll_at(11.0, 16));
  w.write(same_size + "#\n");
  std::filesystem::last_write_time(w.path, stamp + std::chrono::seconds(1));
  CHECK_FALSE(w.poll_at(11.2, 17));  // same stamp, other hash: not settled
  CHECK(w.watcher->accepted() == 1);
  CHECK(w.poll_at(11.4, 18));
  CHECK(w.running("note_search_fine"));
  CHECK(w.watcher->accepted() == 2);
  CHECK(w.watcher->rejected() == 0);
}

TEST_CASE("the watcher reports a deleted rule file once, keeps the old rules, and loads the file when it is back",
          "[reload]") {
  WatchedCopy w;
  std::filesystem::remove(w.path);
  CHECK_FALSE(w.poll_at(0.0, 5));
  CHECK_FALSE(w.poll_at(1.0, 6));
  const std::string said = w.messages.str();
  CHECK_THAT(said,
             Catch::Contains(w.path + ": deleted or unreadable before sample 5; the previous rule base keeps running"));
  CHECK(said.find("deleted") == said.rfind("deleted"));  // once
  CHECK(w.running("timeout"));
  CHECK(w.controller->engine().rules().rules.size() == w.scenario->rules->rules.size());
  w.write(paper_rules() + done_rule);
  CHECK_FALSE(w.poll_at(2.0, 7));
  CHECK(w.poll_at(2.2, 8));
  CHECK(w.running("note_search_done"));
  CHECK(w.watcher->accepted() == 1);
}
