// A rule engine loaded with rules/paper.yaml and an affine predictor X̂ = y0 + g c, for tests of the
// paper's rules and search.
#pragma once

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "kbc/rules/engine.hpp"

struct PaperSearch {
  std::shared_ptr<const kbc::RuleBase> rules;
  std::unique_ptr<kbc::Engine> engine;
  double y0 = 0, gain = 1;
  int predictions = 0;
  kbc::FactId sample = kbc::no_fact, node = kbc::no_fact;

  PaperSearch() {
    kbc::Diagnostics diagnostics;
    rules = kbc::RuleBase::load_file(std::string(KBC_SOURCE_DIR) + "/rules/paper.yaml", diagnostics);
    INFO(diagnostics.format());
    REQUIRE(rules);
    engine = std::make_unique<kbc::Engine>(rules);
    engine->bind_function("predict", [this](const double* args, int) {
      ++predictions;
      return y0 + gain * args[1];
    });
    sample = engine->assert_fact(tpl("sample"));
    node = engine->assert_fact(tpl("node"));
    engine->set_tracing(true);
  }
  int tpl(const char* name) const { return *rules->find_template(name); }
  int slot(const char* tname, const char* sname) const { return *rules->templates[tpl(tname)].slot(sname); }
  double node_slot(const char* s) const { return engine->slot(node, slot("node", s)); }
  void set_node(const char* s, double v) { engine->set_slot(node, slot("node", s), v); }
  void set_sample(const char* s, double v) { engine->set_slot(sample, slot("sample", s), v); }
  void set_parameter(const char* p, double v) { engine->set_parameter(*rules->find_parameter(p), v); }
  // A new sample k whose target is `target`; runs the groups.
  kbc::RunResult sample_at(long k, double target) {
    set_sample("k", static_cast<double>(k));
    set_sample("target", target);
    return engine->run();
  }
  std::vector<std::string> fired() const {
    std::vector<std::string> names;
    for (const auto& f : engine->trace().firings()) names.push_back(rules->rules[f.rule].name);
    return names;
  }
  // The node's slot `s` after each firing of the last run.
  std::vector<double> node_after_each(const char* s, const std::vector<std::string>& only = {}) const {
    std::vector<double> out;
    const auto& trace = engine->trace();
    const int n = static_cast<int>(rules->templates[tpl("node")].slots.size());
    for (const auto& f : trace.firings()) {
      const std::string& name = rules->rules[f.rule].name;
      if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
      std::size_t at = f.values;
      for (int i = 0; i < f.fact_count; ++i) {
        const int slots = static_cast<int>(engine->memory().slot_count(f.facts[i]));
        if (f.facts[i] == node) out.push_back(trace.values()[at + slots + slot("node", s)]);
        at += 2 * static_cast<std::size_t>(slots);
        (void)n;
      }
    }
    return out;
  }
};
