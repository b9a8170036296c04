// Backward chaining: proving a goal by the rules that conclude it (see engine.hpp).
#include <algorithm>

#include "kbc/rules/engine.hpp"

namespace kbc {

bool Engine::prove(int goal, const FactId* arguments, int count) noexcept {
  if (goal < 0 || goal >= static_cast<int>(rules_->goals.size())) return false;
  if (count < 0 || count > max_patterns_per_rule || (count > 0 && !arguments)) return false;
  // The host's array may change while the goal rules act (a retraction reorders facts_of(), say): the
  // proof, its frame and its trace read a copy.
  std::array<FactId, max_patterns_per_rule> copy{};
  std::copy_n(arguments, count, copy.begin());
  if (direct_firing_ != no_fact) direct_disturbed_ = true;  // matched mid-firing: engine_direct.cpp re-matches
  settle();
  current_firing_ = -1;
  const bool proved = prove_goal(goal, copy.data(), count, 0);
  settle();
  return proved;
}

bool Engine::prove_goal(int goal, const FactId* arguments, int count, int depth) {
  const int firing = current_firing_;
  auto finish = [&](ProofStep::Outcome outcome, int rule) {
    if (trace_.enabled()) {  // the step is built only for the trace
      ProofStep step;
      step.goal = goal;
      step.depth = depth;
      step.firing = firing;
      step.argument_count = count;
      for (int i = 0; i < count; ++i) step.arguments[i] = arguments[i];  // at most max_patterns_per_rule
      step.outcome = outcome;
      step.rule = rule;
      trace_.add_proof(step);
    }
    return outcome == ProofStep::Outcome::proved;
  };
  if (depth > options_.max_proof_depth) return finish(ProofStep::Outcome::too_deep, -1);
  for (const ProofFrame& frame : proof_stack_)
    if (frame.goal == goal && frame.count == count && std::equal(arguments, arguments + count, frame.arguments))
      return finish(ProofStep::Outcome::cycle, -1);
  for (int i = 0; i < count; ++i)
    if (!memory_.alive(arguments[i])) return finish(ProofStep::Outcome::failed, -1);

  proof_stack_.push_back({goal, count, arguments});  // capacity reserved: depth is bounded
  int proved_by = -1;
  for (int rule : rules_by_goal_[goal]) {
    if (!gate_[rule]) continue;  // a condition on parameters alone is false (its gate, kept up to date)
    std::array<FactId, max_patterns_per_rule> binding{};
    std::array<const double*, max_patterns_per_rule> slots{};
    for (int i = 0; i < count; ++i) {
      binding[i] = arguments[i];
      slots[i] = memory_.slots(arguments[i]);
    }
    const Rule& r = rules_->rules[rule];
    bool arguments_hold = true;
    for (int p = 0; p < count && arguments_hold; ++p)
      arguments_hold = stage_holds(r, p, slots.data(), parameters_.data());
    if (arguments_hold && try_goal_rule(rule, count, binding.data(), slots.data(), depth)) {
      proved_by = rule;
      break;
    }
  }
  proof_stack_.pop_back();
  return finish(proved_by >= 0 ? ProofStep::Outcome::proved : ProofStep::Outcome::failed, proved_by);
}

// Binds the goal rule's remaining patterns from `position`; at a full binding whose required
// sub-goals are proved, runs its actions. True when the rule proved its goal.
bool Engine::try_goal_rule(int rule, int position, FactId* binding, const double** slots, int depth) {
  const Rule& r = rules_->rules[rule];
  if (position == static_cast<int>(r.patterns.size())) {
    for (const GoalCall& call : r.requires) {
      std::array<FactId, max_patterns_per_rule> arguments{};
      const int count = static_cast<int>(call.argument_patterns.size());
      for (int i = 0; i < count; ++i) arguments[i] = binding[call.argument_patterns[i]];
      if (!prove_goal(call.goal, arguments.data(), count, depth + 1)) return false;
    }
    ++rule_firings_[rule];
    execute(rule, binding, static_cast<int>(r.patterns.size()));
    return true;
  }
  const auto& facts = memory_.facts_of(r.patterns[position].template_index);
  for (std::size_t i = 0; i < facts.size(); ++i) {  // by index: a failed branch's sub-proofs may assert
    const FactId fact = facts[i];
    if (std::find(binding, binding + position, fact) != binding + position) continue;
    binding[position] = fact;
    slots[position] = memory_.slots(fact);
    if (stage_holds(r, position, slots, parameters_.data()) && try_goal_rule(rule, position + 1, binding, slots, depth))
      return true;
  }
  return false;
}

}  // namespace kbc
