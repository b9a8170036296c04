// Helpers for the rule-engine unit tests: a rule base loaded from a YAML string and an engine on it,
// with slots, rules and parameters looked up by name, and a `note(...)` host function that records
// its arguments so a test can see which rule fired on which facts, in order.
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <initializer_list>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kbc/rules/engine.hpp"

namespace engine_test {

// Loads `text` as a rule file named test.yaml; the test stops with the diagnostics if it does not load.
inline std::shared_ptr<const kbc::RuleBase> load_rules(const std::string& text) {
  kbc::Diagnostics diagnostics;
  auto rules = kbc::RuleBase::load_string(text, "test.yaml", diagnostics);
  INFO(diagnostics.format());
  REQUIRE(rules);
  return rules;
}

struct Bench {
  std::shared_ptr<const kbc::RuleBase> rules;
  kbc::Engine engine;
  std::vector<std::vector<double>> notes;  // the arguments of every note(...) call, in call order

  explicit Bench(const std::string& text, kbc::EngineOptions options = {})
      : rules(load_rules(text)), engine(rules, options) {
    if (rules->find_function("note"))
      engine.bind_function("note", [this](const double* args, int count) {
        notes.emplace_back(args, args + count);
        return 0.0;
      });
  }

  int tpl(const std::string& name) const {
    auto index = rules->find_template(name);
    INFO("template " << name);
    REQUIRE(index);
    return *index;
  }
  int rule(const std::string& name) const {
    auto index = rules->find_rule(name);
    INFO("rule " << name);
    REQUIRE(index);
    return *index;
  }
  int param(const std::string& name) const {
    auto index = rules->find_parameter(name);
    INFO("parameter " << name);
    REQUIRE(index);
    return *index;
  }
  int slot_of(kbc::FactId fact, const std::string& slot) const {
    auto index = rules->templates[engine.memory().template_of(fact)].slot(slot);
    INFO("slot " << slot);
    REQUIRE(index);
    return *index;
  }

  // Asserts a fact of `template_name` from the host and sets the given slots.
  kbc::FactId add(const std::string& template_name, std::initializer_list<std::pair<const char*, double>> slots = {}) {
    const kbc::FactId fact = engine.assert_fact(tpl(template_name));
    REQUIRE(fact != kbc::no_fact);
    for (const auto& [name, value] : slots) engine.set_slot(fact, slot_of(fact, name), value);
    return fact;
  }
  void set(kbc::FactId fact, const std::string& slot, double value) {
    engine.set_slot(fact, slot_of(fact, slot), value);
  }
  double get(kbc::FactId fact, const std::string& slot) const { return engine.slot(fact, slot_of(fact, slot)); }
  void set_param(const std::string& name, double value) { engine.set_parameter(param(name), value); }
  std::uint64_t fired(const std::string& rule_name) const { return engine.firing_count(rule(rule_name)); }

  // Runs and returns the notes taken during this run only.
  std::vector<std::vector<double>> run_notes() {
    notes.clear();
    last = engine.run();
    return notes;
  }
  kbc::RunResult last;
};

// Rule names of the last run's trace, in firing order.
inline std::vector<std::string> traced_rules(const Bench& bench) {
  std::vector<std::string> names;
  for (const auto& f : bench.engine.trace().firings()) names.push_back(bench.rules->rules[f.rule].name);
  return names;
}

// The last run's firings as "rule@fact ..." (rule indexes, first fact), so that a comparison of two
// engines shows where they part.
inline std::string firings(const kbc::Engine& engine) {
  std::string out;
  for (const auto& f : engine.trace().firings()) out += std::to_string(f.rule) + "@" + std::to_string(f.facts[0]) + " ";
  return out;
}
// The agenda's activations as (rule, first fact, second fact or -1), sorted.
inline std::vector<std::tuple<int, kbc::FactId, kbc::FactId>> agenda_of(const kbc::Engine& engine) {
  std::vector<std::tuple<int, kbc::FactId, kbc::FactId>> out;
  for (const auto& a : engine.agenda().items())
    out.emplace_back(a.rule, a.facts[0], a.fact_count > 1 ? a.facts[1] : -1);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace engine_test
