// Shared by the fuzz targets: the input bound, how a finding is reported, and a short run of the
// engine on a loaded rule base so that the evaluator, matching and backward chaining get fuzzed too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "kbc/rules/compiled.hpp"
#include "kbc/rules/engine.hpp"
#include "kbc/rules/rule_base.hpp"
extern const kbc::CompiledRuleBase fuzz_paper_rules;  // tests/fuzz/CMakeLists.txt: rules/paper.yaml compiled

namespace kbc::fuzz {

// Larger inputs are skipped: they only slow the fuzzer down (the loaders' own limits are tested in
// tests/bad). Matches -max_len=65536 in tools/fuzz.
inline constexpr std::size_t max_input_bytes = 64 * 1024;

// A loader or compiler that throws is a finding: they must report diagnostics instead.
[[noreturn]] inline void exception_finding(const char* target, const char* what) {
  std::fprintf(stderr, "%s: FINDING: exception escaped: %s\n", target, what);
  std::abort();
}

// Runs a loaded rule base for a few firings: one fact per template with its default slots, every
// declared host function bound, then every goal proved once with those facts, then a changed slot
// in each fact and a changed parameter, and another run, then every slot set to 0, -1 or 1 and a third. Returns what
// happened (statuses, firings, the rules and facts of every traced firing, every live fact's slots, the parameters), so
// that two engines can be compared. Set KBC_FUZZ_NO_ENGINE=1 to skip it.
inline std::vector<double> exercise_one_engine(const std::shared_ptr<const RuleBase>& rules, bool direct_groups,
                                               bool compiled = false) {
  EngineOptions options;
  if (compiled) options.compiled = {&fuzz_paper_rules};
  options.facts_per_template = 4;
  options.agenda_capacity = 64;
  options.max_firings_per_run = 16;
  options.trace_capacity = 16;
  options.max_proof_depth = 4;
  options.direct_groups = direct_groups;
  Engine engine(rules, options);
  for (const auto& f : rules->functions)
    engine.bind_function(f.name, [](const double* args, int count) {
      double sum = 0.5;
      for (int i = 0; i < count; ++i) sum += args[i];
      return sum;
    });
  engine.set_tracing(true);
  std::vector<double> transcript;
  auto record = [&](const RunResult& r) {
    transcript.push_back(static_cast<double>(r.status));
    transcript.push_back(r.firings);
    for (const auto& f : engine.trace().firings()) {
      transcript.push_back(f.rule);
      for (int i = 0; i < f.fact_count; ++i) transcript.push_back(f.facts[i]);
    }
    for (FactId fact = 0; fact < engine.memory().capacity(); ++fact)
      if (engine.memory().alive(fact))
        for (int s = 0; s < engine.memory().slot_count(fact); ++s) transcript.push_back(engine.slot(fact, s));
    for (double p : engine.parameters()) transcript.push_back(p);
  };
  std::vector<FactId> facts;
  for (std::size_t t = 0; t < rules->templates.size(); ++t) facts.push_back(engine.assert_fact(static_cast<int>(t)));
  record(engine.run());
  for (std::size_t g = 0; g < rules->goals.size(); ++g) {
    std::vector<FactId> arguments;
    bool alive = true;  // a rule may have retracted one; proving with a dead fact is the host's mistake
    for (int t : rules->goals[g].argument_templates) {
      arguments.push_back(facts[t]);
      alive = alive && engine.memory().alive(facts[t]);
    }
    if (alive) engine.prove(static_cast<int>(g), arguments.data(), static_cast<int>(arguments.size()));
  }
  for (std::size_t t = 0; t < facts.size(); ++t)
    if (engine.memory().alive(facts[t]) && !rules->templates[t].slots.empty())
      engine.set_slot(facts[t], 0, engine.slot(facts[t], 0) + 1.0);
  if (!rules->parameters.empty()) engine.set_parameter(0, engine.parameter(0) * 0.5);
  record(engine.run());
  // Slot 0 of every live fact (often a key, as rules/paper.yaml's axis) to 0, the others to -1, 0 or 1 by
  // slot and template, so that rules waiting on keys and flags (`n.k != s.k`, `n.done == 0`) fire too;
  // and a third run.
  for (FactId fact = 0; fact < engine.memory().capacity(); ++fact)
    if (engine.memory().alive(fact))
      for (int s = 0; s < engine.memory().slot_count(fact); ++s)
        engine.set_slot(fact, s, s == 0 ? 0.0 : (s + engine.memory().template_of(fact)) % 3 - 1.0);
  record(engine.run());
  return transcript;
}

inline bool same_transcript(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// The engine with its direct groups and with every group through the agenda must do the same
// (compared bit for bit, NaN included): a difference is a finding. So must a rule base that has the
// fingerprint of rules/paper.yaml compiled (a mutant of it whose names, docs or
// parameter defaults changed) run compiled and interpreted.
inline void exercise_engine(const std::shared_ptr<const RuleBase>& rules, const char* target) {
  static const bool skip = std::getenv("KBC_FUZZ_NO_ENGINE") != nullptr;
  if (!rules || skip) return;
  const std::vector<double> direct = exercise_one_engine(rules, true), agenda = exercise_one_engine(rules, false);
  if (!same_transcript(direct, agenda)) {
    std::fprintf(stderr, "%s: FINDING: direct groups and the agenda disagree\n", target);
    std::abort();
  }
  EngineOptions with_shipped;
  with_shipped.compiled = {&fuzz_paper_rules};
  if (!Engine(rules, with_shipped).compiled()) return;
  if (!same_transcript(exercise_one_engine(rules, true, true), direct) ||
      !same_transcript(exercise_one_engine(rules, false, true), direct)) {
    std::fprintf(stderr, "%s: FINDING: the compiled rules and the interpreter disagree\n", target);
    std::abort();
  }
}

}  // namespace kbc::fuzz
