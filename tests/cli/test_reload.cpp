// Live reload: an edited rule file is taken at a sample boundary, working memory kept; an invalid
// edit is rejected and the old rule base keeps running; no sample is skipped or run twice.
#include <catch2/catch.hpp>
#include <fstream>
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
void replace_once(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
}
}  // namespace

TEST_CASE("kbc run --watch: a valid edit takes effect at the next sample, an invalid one is rejected", "[reload]") {
  const std::string dir = "/tmp/kbc_test_reload";
  std::system(("rm -rf " + dir + " && mkdir -p " + dir + "/rules " + dir + "/scenarios").c_str());
  const std::string rules_path = dir + "/rules/paper.yaml";
  const std::string original = read(std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml");
  std::ofstream(rules_path) << original;
  std::ofstream(dir + "/scenarios/sine.yaml")
      << read(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml");

  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(dir + "/scenarios/sine.yaml", {{"steps", "300"}}, d);
  REQUIRE(scenario);
  kbc::RuleWatcher watcher(rules_path, 0);  // no settle time: a change is loaded at the second poll that sees it
  std::ostringstream messages;
  std::vector<long> stepped;
  double experience_before_reload = -1, experience_after_reload = -1;
  kbc::sim::RunOptions options;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == 100) {  // a valid edit: converge at ten times the tolerance
      std::string edited = original;
      replace_once(edited, "if: [n.done == 0, abs(n.e) <= eps]", "if: [n.done == 0, abs(n.e) <= 10 * eps]");
      std::ofstream(rules_path) << edited;
      experience_before_reload = c.engine().slot(c.learned_facts()[0], 2);
    }
    if (k == 200)
      std::ofstream(rules_path) << original.substr(0, original.size() / 2) << "\n  - [unclosed\n";  // invalid
    watcher.poll(c, k, messages);
    if (k == 101) experience_after_reload = c.engine().slot(c.learned_facts()[0], 2);
    stepped.push_back(k);
  };
  auto report = kbc::sim::run_scenario(*scenario, options, d);
  INFO(d.format() << messages.str());
  REQUIRE(report);
  CHECK(watcher.accepted() == 1);
  CHECK(watcher.rejected() == 1);
  CHECK_THAT(messages.str(), Catch::Contains("reloaded before sample 101"));
  CHECK_THAT(messages.str(), Catch::Contains("edit rejected before sample 201"));
  CHECK_THAT(messages.str(), Catch::Contains("error: YAML syntax error"));
  // Every sample ran exactly once, in order.
  REQUIRE(stepped.size() == 300);
  for (long k = 0; k < 300; ++k) CHECK(stepped[k] == k);
  // Working memory survived the reload: the experience kept counting (one more sample learned).
  CHECK(experience_before_reload > 80);
  CHECK(experience_after_reload == experience_before_reload + 1);
  CHECK(report->axes[0].output.size() == 301);
  // The edit took effect: fewer iterations after it (10x the tolerance), and it kept running after
  // the rejected edit.
  double before = 0, after = 0, after_rejected = 0;
  for (long k = 50; k < 100; ++k) before += report->axes[0].iterations[k];
  for (long k = 100; k < 150; ++k) after += report->axes[0].iterations[k];
  for (long k = 200; k < 250; ++k) after_rejected += report->axes[0].iterations[k];
  CHECK(after < before);
  CHECK(after_rejected < before);
  CHECK(after_rejected > 0);
}

TEST_CASE("a reload whose bindings do not fit is refused and leaves the running rule base alone", "[reload]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/scenarios/paper_linear_sine.yaml", {}, d);
  REQUIRE(scenario);
  auto broken = kbc::RuleBase::load_string(
      "templates: {node: {x: 0}}\ncontroller: {sample: node, answer: node}\nrules:\n"
      "  - {name: r, match: {n: node}, then: [set: {n.x: 1}]}\n",
      "broken.yaml", d);
  REQUIRE(broken);
  kbc::sim::RunOptions options;
  bool refused = false;
  std::string rules_name;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k != 10) return;
    kbc::Diagnostics why;
    refused = !c.reload(broken, why);
    rules_name = c.engine().rules().name;
    CHECK_THAT(why.format(), Catch::Contains("needs a slot 'axis'"));
  };
  auto report = kbc::sim::run_scenario(*scenario, options, d);
  REQUIRE(report);
  CHECK(refused);
  CHECK(rules_name == "paper");
  CHECK(report->axes[0].ms_baseline / report->axes[0].ms_kbc > 2.69);
}
