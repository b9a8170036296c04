// Compiled rule bases: a rule file's conditions and actions generated as C++ (`kbc compile`), linked
// into a program and used by the engine in place of its evaluators, with the same results bit for bit.
//
// The engine's matching, agenda, direct groups, refraction and backward chaining stay as they are; what
// is compiled is what each rule computes: whether a one-pattern rule's conditions hold on a fact, which of
// a template's patterns a fact passes (their own conditions, for the pass bits matching keeps), and its
// actions when they are only slot and parameter writes, function calls and halts. A compiled rule base is
// keyed by the fingerprint of the rule base it came from (its templates, parameters, functions, groups and
// every rule's patterns, conditions and actions, not its names or docs): the engine uses it only for a rule
// base with the same fingerprint, so a knowledge engineer who edits the YAML simply gets the interpreter
// until the program is rebuilt. See rules/README.md, "Compiled rule bases".
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/expression.hpp"

namespace kbc {

class RuleBase;
class CompiledFiring;  // kbc/rules/compiled_firing.hpp: what a compiled action writes through

struct CompiledRule {
  // The rule's conditions on the slots of the facts bound to its patterns (`slots[pattern]`), all of
  // them, in file order; null when the rule has more than one pattern or is a goal rule.
  bool (*holds)(const double* const* slots, const double* parameters) noexcept = nullptr;
  // The rule's actions; null when one of them asserts, retracts or proves (the interpreter runs those).
  void (*fire)(CompiledFiring& firing) noexcept = nullptr;
};

// A group whose forward rules each match one fact and change only it and parameters (a direct group,
// engine_direct.cpp) and that has at most 64 of them: its rules in the order the agenda prefers them on
// one fact (salience, then file order), and the first of them, among `candidates` (bit i: rules[i]),
// whose conditions hold on the fact's slots.
using CompiledBest = int (*)(const double* const* slots, const double* parameters, std::uint64_t candidates) noexcept;
struct CompiledGroup {
  int size = 0;  // 0: the group is not compiled
  const int* rules = nullptr;
  CompiledBest best = nullptr;
};

// A template's own conditions on one fact, all at once: those of each forward rule's pattern on the
// template that read that pattern's fact alone (not only parameters: those are the rule's gate). Its
// patterns with own conditions are numbered in rule-base order (a rule's patterns in order); bit i of the
// result is set when pattern i is among `candidates` and each of its own conditions holds on `slots`
// (every entry the fact's slots). Null when there are more than 64 such patterns. (Conditions call no
// host function, the loader sees to it, so testing one more often than the interpreter does is unseen.)
using CompiledAlpha = std::uint64_t (*)(const double* const* slots, const double* parameters,
                                        std::uint64_t candidates) noexcept;
struct CompiledTemplate {
  int patterns = 0;  // its patterns with own conditions
  CompiledAlpha alpha = nullptr;
};

struct CompiledRuleBase {
  const char* name = "";          // the rule base's name
  std::uint64_t fingerprint = 0;  // rule_base_fingerprint() of the rule base it was generated from
  int rule_count = 0;
  const CompiledRule* rules = nullptr;  // rule_count of them, in the rule base's order
  int group_count = 0;
  const CompiledGroup* groups = nullptr;  // group_count of them, in the rule base's order
  int template_count = 0;
  const CompiledTemplate* templates = nullptr;  // template_count of them, in the rule base's order
  // template_count of them: Engine::indexed_slots() of the rule base, as the actions were compiled for it
  // (a write to an indexed slot goes through the index, any other in place). An engine that indexes
  // other slots (another version's matching) runs the rule base interpreted; null: never run.
  const std::uint32_t* indexed_slots = nullptr;
};

// What the compiled form depends on, hashed (64-bit FNV-1a). Names, docs and locations are left out.
std::uint64_t rule_base_fingerprint(const RuleBase& rules);

// The C++ source of `rules` compiled: one translation unit defining `extern const kbc::CompiledRuleBase
// SYMBOL` at global scope (SYMBOL a C++ identifier). Deterministic. Units for different symbols can be
// concatenated into one file.
std::string generate_compiled_rules(const RuleBase& rules, std::string_view symbol);

// One expression compiled: what generate_compiled_rules() makes of each condition and value, on the
// slots of the facts bound to the patterns, the parameters and the host functions. The same result as
// evaluate(), bit for bit, and the same host calls.
using CompiledExpression = double (*)(const double* const* slots, const double* parameters,
                                      const HostCall* host) noexcept;
// A translation unit defining `extern const kbc::CompiledExpression SYMBOL[]`, expressions[i] at i.
std::string generate_compiled_expressions(const std::vector<const Expression*>& expressions, std::string_view symbol);

}  // namespace kbc
