// Matching: a changed fact's or parameter's instantiations, joined pattern by pattern, onto the agenda.
#include <algorithm>
#include <cmath>

#include "rules/engine_plan.hpp"

namespace kbc {

using detail::check;
using detail::holds;
using detail::Test;

// --- Matching -------------------------------------------------------------------------------

bool Engine::stage_holds(const Rule& r, int position, const double* const* slots, const double* parameters) const {
  const auto& tests = plan_->rules[static_cast<std::size_t>(&r - rules_->rules.data())].stage[position];
  for (const Test& t : tests)
    if (!holds(t, slots, parameters)) return false;
  return true;
}

void Engine::add_activation(int rule) {
  const Plan::RulePlan& rp = plan_->rules[rule];
  const int n = rp.patterns;
  Activation* a = agenda_.begin_add();
  if (!a) {
    capacity_exceeded_ = true;
    return;
  }
  a->rule = rule;
  a->salience = rp.salience;
  a->group = rp.group;
  a->fact_count = n;
  for (int i = 0; i < n; ++i) {
    a->facts[i] = binding_[i];
    a->recency[i] = memory_.stamp(binding_[i]);
  }
  for (int i = 1; i < n; ++i)  // newest first; at most max_patterns_per_rule stamps
    for (int j = i; j > 0 && a->recency[j - 1] < a->recency[j]; --j) std::swap(a->recency[j - 1], a->recency[j]);
  agenda_.end_add();
}

// The live facts that pattern `position` of `rule` can bind: those of its template whose own conditions hold
// (its pass bit), in template order. `visit(fact)` is called for each; distinctness is the caller's.
template <class Visit>
void Engine::for_each_candidate(int rule, int position, Visit&& visit) {
  const Plan::RulePlan& rp = plan_->rules[rule];
  const int t = rp.templates[position];
  const int bit = rp.bits[position];
  const int words = plan_->templates[t].words;
  const std::uint64_t* pass = pass_[t].data();
  const int first = template_first_[t];
  for (FactId fact : memory_.facts_of(t))
    if (bit < 0 || ((pass[static_cast<std::size_t>(fact - first) * words + (bit >> 6)] >> (bit & 63)) & 1)) visit(fact);
}

// Binds patterns from `position` on; `fixed_position` is already bound to `fixed_fact` (in
// binding_ and bound_slots_), whose own conditions hold. A pattern's own conditions are its pass
// bit; the conditions that join it to earlier patterns are tested here.
void Engine::extend(int rule, int position, int fixed_position, FactId fixed_fact) {
  const Plan::RulePlan& rp = plan_->rules[rule];
  if (position == rp.patterns) {
    add_activation(rule);
    return;
  }
  const double* parameters = parameters_.data();
  auto joined = [&]() {  // the conditions that join this pattern to the earlier ones
    for (const Test& test : rp.beta[position])
      if (!check(test, bound_slots_.data(), parameters)) return false;
    return true;
  };
  auto go_on = [&]() {  // the patterns after this one; after the last, the activation
    if (position + 1 == rp.patterns) add_activation(rule);
    else extend(rule, position + 1, fixed_position, fixed_fact);
  };
  if (position == fixed_position) {
    for (int q = 0; q < position; ++q)
      if (binding_[q] == fixed_fact) return;  // facts in a tuple are distinct
    if (joined()) go_on();
    return;
  }
  for_each_candidate(rule, position, [&](FactId fact) {
    for (int q = 0; q < position; ++q)
      if (binding_[q] == fact) return;  // facts in a tuple are distinct
    if (fixed_position > position && fact == fixed_fact) return;
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (joined()) go_on();
  });
}

// extend(rule, 0, fixed_position, fixed_fact) for a rule of two patterns, without the recursion: the
// other pattern's partners in the same order. Its join conditions are all beta[1] (a condition that
// reads one pattern is an own condition, so beta[0] is empty).
void Engine::extend_pair(int rule, int fixed_position, FactId fixed_fact) {
  const Plan::RulePlan& rp = plan_->rules[rule];
  const int other = 1 - fixed_position;
  const double* parameters = parameters_.data();
  for_each_candidate(rule, other, [&](FactId fact) {
    if (fact == fixed_fact) return;  // facts in a tuple are distinct
    binding_[other] = fact;
    bound_slots_[other] = memory_.slots(fact);
    for (const Test& test : rp.beta[1])
      if (!check(test, bound_slots_.data(), parameters)) return;
    add_activation(rule);
  });
}

void Engine::match_fact(FactId fact) {
  agenda_.remove_with_fact(fact);
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  const int local = local_of(fact);
  changed_slots_[fact] = 0;
  auto start = [&](int ref) {
    const Plan::Ref& rf = tp.refs[ref];
    binding_[rf.position] = fact;
    const Plan::RulePlan& rp = plan_->rules[rf.rule];
    if (rp.patterns == 1) {  // its conditions are its own and its gate: they hold
      add_activation(rf.rule);
      return;
    }
    bound_slots_[rf.position] = memory_.slots(fact);
    if (rp.patterns == 2) extend_pair(rf.rule, rf.position, fact);
    else extend(rf.rule, 0, rf.position, fact);
  };
  // The patterns whose own conditions it passes (its pass bits), and those without own conditions: of
  // rules whose gate is open (a gated-off rule's bits are stale).
  const int* list = passing_[t].data() + static_cast<std::size_t>(local) * tp.bit_ref.size();
  for (int i = 0; i < passing_size_[t][local]; ++i)
    if (gate_[tp.refs[tp.bit_ref[list[i]]].rule]) start(tp.bit_ref[list[i]]);
  for (int ref : tp.open)
    if (gate_[tp.refs[ref].rule]) start(ref);
}

// A parameter a rule's conditions read has changed: add instantiations that hold now but did not
// before, drop those that held before but do not now; those that hold throughout keep their state.
void Engine::match_rule_for_parameters(int rule) {
  const Rule& r = rules_->rules[rule];
  const int n = static_cast<int>(r.patterns.size());
  std::array<std::size_t, max_patterns_per_rule> index{};
  int position = 0;
  while (position >= 0) {
    const auto& facts = memory_.facts_of(r.patterns[position].template_index);
    if (index[position] >= facts.size()) {
      index[position] = 0;
      --position;
      if (position >= 0) ++index[position];
      continue;
    }
    const FactId fact = facts[index[position]];
    bool usable = !is_changed_[fact];  // tuples with changed facts were just matched afresh
    for (int q = 0; q < position && usable; ++q) usable = binding_[q] != fact;
    if (!usable) {
      ++index[position];
      continue;
    }
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (position + 1 < n) {
      ++position;
      continue;
    }
    bool held = true, holds_now = true;
    for (int p = 0; p < n; ++p) {
      held = held && stage_holds(r, p, bound_slots_.data(), settled_parameters_.data());
      holds_now = holds_now && stage_holds(r, p, bound_slots_.data(), parameters_.data());
    }
    if (holds_now && !held && !agenda_.contains(rule, binding_.data(), n)) add_activation(rule);
    if (held && !holds_now) agenda_.remove(rule, binding_.data(), n);
    ++index[position];
  }
}

void Engine::settle() {
  if (any_parameter_changed_)
    for (std::size_t p = 0; p < parameters_.size(); ++p)
      if (parameter_changed_[p]) refresh_alpha_for_parameter(static_cast<int>(p));
  // Every changed fact's pass bits first: a join reads the bits of the other changed facts.
  // (A fact a host function retracted during a firing may have been written after: it is skipped.)
  for (FactId fact : changed_)
    if (is_changed_[fact] && memory_.alive(fact)) update_alpha(fact);
  for (FactId fact : changed_)
    if (is_changed_[fact] && memory_.alive(fact)) match_fact(fact);
  if (any_parameter_changed_) {
    for (std::size_t p = 0; p < parameters_.size(); ++p) {
      if (!parameter_changed_[p]) continue;
      for (int rule : plan_->rules_by_parameter[p]) match_rule_for_parameters(rule);
      parameter_changed_[p] = 0;
    }
    settled_parameters_ = parameters_;  // same size: no allocation
    any_parameter_changed_ = false;
  }
  for (FactId fact : changed_) is_changed_[fact] = 0;
  changed_.clear();
}

}  // namespace kbc
