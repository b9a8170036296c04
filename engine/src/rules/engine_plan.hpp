// Engine::Plan, the rule base compiled for matching (internal to the engine; built by engine_plan.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "kbc/rules/engine.hpp"
#include "rules/engine_compiled.hpp"

namespace kbc {

struct Engine::Plan {
  struct Step {  // an action, compactly: what execute() needs for a set_slot
    ActionKind kind = ActionKind::halt;
    std::uint8_t pattern = 0;
    std::int32_t slot = 0;
    // The first of a run of `length` set_slot actions: RulePlan::programs[program] runs them all (computes and
    // stores each value in turn); -1: none.
    std::int32_t program = -1, length = 0;
  };
  struct RulePlan {
    std::vector<detail::Test> gate;                // conditions on parameters only
    std::vector<std::vector<detail::Test>> stage;  // every condition of each stage, cheapest first
    std::vector<std::vector<detail::Test>> beta;   // the stage's conditions that read an earlier pattern too
    std::vector<int> ref;                          // per position: its reference in the template's plan
    std::vector<int> gate_parameters;
    int patterns = 0, salience = 0, group = 0;
    std::vector<const Expression*> values;  // per action (an assertion: per slot), in order
    std::vector<Step> steps;                // per action
    std::vector<Expression> programs;       // runs of set_slot actions as one program each (Step::program)
    std::vector<int> templates, bits;       // per position: its template and pass bit
  };
  struct Ref {
    int rule = 0, position = 0;
    int bit = -1;             // -1: no own conditions, the pattern passes every live fact
    std::vector<int> alpha;   // its own conditions: indexes into TemplatePlan::alpha, cheapest first
    std::uint32_t reads = 0;  // slots its own conditions read
  };
  struct TemplatePlan {
    std::vector<Ref> refs;
    std::vector<int> bit_ref;         // bit -> reference
    int words = 0;                    // 64-bit words of pass bits per fact
    std::vector<detail::Test> alpha;  // distinct own conditions of the template's patterns, cheapest first
    std::vector<int> ref_rule, ref_bit, ref_conds_begin, ref_conds;  // per reference (flat): rule, bit, own conditions
    std::vector<std::uint32_t> ref_reads;
    std::vector<std::uint64_t> slot_readers;  // per slot: the own conditions (ids below 64) that read it
    std::vector<int> open;                    // references without own conditions
  };
  // A group whose rules can run without the agenda (engine_direct.cpp): each of its forward rules has
  // one pattern, and actions that only set slots of that fact or parameters, call the host or halt.
  // Its rules are numbered by position, in the order the agenda would prefer them on one fact.
  struct DirectGroup {
    bool direct = false;
    int words = 0;                           // 64-bit words of a mask of positions
    std::vector<int> rule, salience, ref;    // by position: salience high to low, then file order
    std::vector<std::uint64_t> need;         // by position: its own conditions, as a mask of their ids
    std::vector<char> need_fits;             // by position: every one of its own conditions' ids is below 64
    bool one_word = false;                   // at most 64 positions, and need_fits for every one
    std::vector<std::uint64_t> of_template;  // [template * words + word]: the positions whose pattern is of it
    // [template][own condition * words + word]: the positions that have that condition.
    std::vector<std::vector<std::uint64_t>> needed_by;
  };
  std::vector<RulePlan> rules;
  std::vector<TemplatePlan> templates;
  std::vector<DirectGroup> direct_groups;  // per group
  std::vector<int> direct_position;        // per rule: its position in its group if that is direct, else -1
  int direct_words = 0;                    // the most words of any direct group
  std::vector<std::vector<std::pair<int, int>>> alpha_by_parameter;       // parameter -> (template, reference)
  std::vector<std::vector<std::pair<int, int>>> conditions_by_parameter;  // parameter -> (template, own condition)
  std::vector<std::vector<int>> gates_by_parameter;                       // parameter -> rules
  std::vector<std::vector<int>> rules_by_parameter;                       // parameter -> forward rules reading it

  explicit Plan(const RuleBase& base);
  void plan_direct_groups(const RuleBase& base);  // engine_plan_direct.cpp
  static void plan_programs(const Rule& r, RulePlan& rp);
};

}  // namespace kbc
