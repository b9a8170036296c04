// Learned knowledge survives a run: saved, loaded into a new run, and rejected when it does not fit.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "kbc/sim/learned.hpp"
#include "kbc/sim/runner.hpp"

namespace {
std::string source(const char* path) { return std::string(KBC_SOURCE_DIR) + "/" + path; }

kbc::sim::Scenario learned_sine() {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(source("scenarios/paper_linear_sine_learned.yaml"), {}, d);
  INFO(d.format());
  REQUIRE(s);
  return *s;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = std::string("/tmp/kbc_test_") + name;
  std::ofstream(path) << text;
  return path;
}
}  // namespace

TEST_CASE("what the rules learned in one run is saved and, loaded, starts the next run from it", "[learned]") {
  const auto scenario = learned_sine();
  const std::string path = "/tmp/kbc_test_learned.yaml";
  std::vector<double> saved_values;
  kbc::sim::RunOptions save;
  save.after_run = [&](kbc::Controller& c) {
    REQUIRE(kbc::sim::save_learned(path, c, scenario.parameters));
    for (int s = 0; s < 7; ++s) saved_values.push_back(c.engine().slot(c.learned_facts()[0], s));
  };
  kbc::Diagnostics d;
  REQUIRE(kbc::sim::run_scenario(scenario, save, d));
  REQUIRE(saved_values.at(2) > 100);  // count: it learned from most samples

  auto knowledge = kbc::sim::load_learned(path, *scenario.rules, scenario.parameters, 1, d);
  INFO(d.format());
  REQUIRE(knowledge);
  REQUIRE(knowledge->facts.size() == 1);
  for (std::size_t s = 0; s < saved_values.size(); ++s)
    CHECK(knowledge->facts[0][s] == saved_values[s]);  // exact round trip

  kbc::sim::RunOptions load;
  double count_at_start = -1;
  load.before_step = [&](long k, kbc::Controller& c) {
    if (k != 0) return;
    kbc::sim::apply_learned(*knowledge, c);
    count_at_start = c.engine().slot(c.learned_facts()[0], 2);
  };
  REQUIRE(kbc::sim::run_scenario(scenario, load, d));
  CHECK(count_at_start == saved_values[2]);
}

TEST_CASE("parameters the rules changed are saved with the learned facts", "[learned]") {
  kbc::Diagnostics d;
  auto scenario = kbc::sim::load_scenario(source("scenarios/paper_linear_slow_K.yaml"), {}, d);
  INFO(d.format());
  REQUIRE(scenario);
  const std::string path = "/tmp/kbc_test_learned_K.yaml";
  double final_K = 0;
  kbc::sim::RunOptions save;
  save.after_run = [&](kbc::Controller& c) {
    REQUIRE(kbc::sim::save_learned(path, c, scenario->parameters));
    final_K = c.engine().parameter(*c.engine().rules().find_parameter("K"));
  };
  REQUIRE(kbc::sim::run_scenario(*scenario, save, d));
  auto knowledge = kbc::sim::load_learned(path, *scenario->rules, scenario->parameters, 1, d);
  REQUIRE(knowledge);
  REQUIRE(knowledge->parameters.size() >= 1);
  const int K = *scenario->rules->find_parameter("K");
  bool found = false;
  for (const auto& [p, v] : knowledge->parameters)
    if (p == K) {
      found = true;
      CHECK(v == final_K);
    }
  CHECK(found);
}

TEST_CASE("a learned file that does not fit the rule base is rejected with located errors", "[learned]") {
  const auto scenario = learned_sine();
  struct Case {
    const char* name;
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"other_rules.yaml", "kbc_learned: 1\nrule_base: other\nfacts: []\n",
       ":2:12: error: learned with rule base 'other'"},
      {"slots.yaml", "kbc_learned: 1\ntemplate: experience\nslots: [axis, k]\nfacts:\n  - [0, 1]\n",
       ":3:8: error: slots do not fit template 'experience'"},
      {"axis.yaml",
       "kbc_learned: 1\ntemplate: experience\nslots: [axis, k, count, last_c, last_dc, err_hold, err_trend]\nfacts:\n  "
       "- [3, 1, 1, 1, 1, 1, 1]\n",
       ":5:5: error: learned fact for axis 3"},
      {"parameter.yaml", "kbc_learned: 1\nparameters: {K: 1.5}\nfacts: []\n",
       ":2:17: error: parameter K = 1.5 is outside its range (0, 1)"},
      {"unknown.yaml", "kbc_learned: 1\nparameters: {Kay: 0.5}\nfacts: []\n",
       ":2:14: error: the rule base has no parameter 'Kay'"},
      {"nan.yaml", "kbc_learned: 1\nparameters: {K: .nan}\nfacts: []\n", "must be a finite number"},
  };
  for (const auto& c : cases) {
    kbc::Diagnostics d;
    const std::string path = write(c.name, c.text);
    INFO(c.name);
    CHECK_FALSE(kbc::sim::load_learned(path, *scenario.rules, scenario.parameters, 1, d));
    CHECK_THAT(d.format(), Catch::Contains(c.message));
    CHECK(d.failure() == kbc::LoadFailure::invalid);
  }
  kbc::Diagnostics missing;
  CHECK_FALSE(
      kbc::sim::load_learned("/tmp/kbc_test_no_such_file.yaml", *scenario.rules, scenario.parameters, 1, missing));
  CHECK(missing.failure() == kbc::LoadFailure::missing);
}

TEST_CASE(
    "a learned file is held to the checks a scenario's values get: ranges, requirements, slot ranges, one fact per "
    "axis",
    "[learned]") {
  const auto scenario = learned_sine();
  const std::string header =
      "kbc_learned: 1\ntemplate: experience\nslots: [axis, k, count, last_c, last_dc, err_hold, err_trend]\n";
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const Case cases[] = {
      // a0 = 50 is inside a0's range (any number) but not below b0 = 30: the run would start with a0 > b0.
      {"a0_above_b0.yaml", "kbc_learned: 1\nparameters: {a0: 50}\nfacts: []\n",
       ":2:18: error: requirement 'a0 < b0' does not hold (a0 = 50, b0 = 30)"},
      // The scenario sets a0 (its file is where a0 was set); the learned b0 is what breaks the requirement.
      {"b0_below_a0.yaml", "kbc_learned: 1\nparameters: {b0: -40}\nfacts: []\n",
       ":2:18: error: requirement 'a0 < b0' does not hold (a0 = -30, b0 = -40)"},
      {"negative_count.yaml", header + "facts:\n  - [0, 1, -3, 1, 1, 1, 1]\n",
       ":5:12: error: learned fact: slot 'count' = -3 is outside its range [0, inf), whole numbers"},
      {"fractional_count.yaml", header + "facts:\n  - [0, 1, 2.5, 1, 1, 1, 1]\n",
       ":5:12: error: learned fact: slot 'count' = 2.5 is outside its range [0, inf), whole numbers"},
      {"negative_error.yaml", header + "facts:\n  - [0, 1, 3, 1, 1, -0.5, 1]\n",
       ":5:21: error: learned fact: slot 'err_hold' = -0.5 is outside its range [0, inf)"},
      {"duplicate_axis.yaml", header + "facts:\n  - [0, 1, 3, 1, 1, 1, 1]\n  - [0, 2, 4, 1, 1, 1, 1]\n",
       ":6:5: error: a second learned fact for axis 0 (the first is at line 5)"},
  };
  for (const auto& c : cases) {
    kbc::Diagnostics d;
    const std::string path = write(c.name, c.text);
    INFO(c.name);
    CHECK_FALSE(kbc::sim::load_learned(path, *scenario.rules, scenario.parameters, 1, d));
    CHECK_THAT(d.format(), Catch::Contains(path + c.message));
    CHECK(d.failure() == kbc::LoadFailure::invalid);
  }
  // The same values, valid: loaded.
  kbc::Diagnostics d;
  const std::string ok = write("valid.yaml", "kbc_learned: 1\nparameters: {a0: -50, b0: 40}\n" + header.substr(15) +
                                                 "facts:\n  - [0, 1, 3, 1, 1, 0.5, 0]\n");
  auto knowledge = kbc::sim::load_learned(ok, *scenario.rules, scenario.parameters, 1, d);
  INFO(d.format());
  REQUIRE(knowledge);
  CHECK(knowledge->facts.size() == 1);
  CHECK(knowledge->parameters.size() == 2);
}
