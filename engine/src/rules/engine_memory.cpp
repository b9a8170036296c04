// Working memory as matching sees it: facts, parameters, pass bits (alpha memories), gates.
#include <algorithm>
#include <cmath>

#include "rules/engine_plan.hpp"

namespace kbc {

using detail::check;
using detail::holds;
using detail::Test;

// --- Matching state -------------------------------------------------------------------------

void Engine::set_pass(int template_index, int local, int ref, bool pass) {
  const Plan::TemplatePlan& tp = plan_->templates[template_index];
  const int bit = tp.refs[ref].bit;
  std::uint64_t& word = pass_[template_index][static_cast<std::size_t>(local) * tp.words + bit / 64];
  const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
  if (((word & mask) != 0) == pass) return;
  word ^= mask;
  int* list = passing_[template_index].data() + static_cast<std::size_t>(local) * tp.bit_ref.size();
  int& size = passing_size_[template_index][local];
  if (pass) {
    list[size++] = bit;
  } else {
    int i = 0;
    while (list[i] != bit) ++i;
    list[i] = list[--size];
  }
}

// Whether a fact passes a pattern's own conditions, tested cheapest first.
bool Engine::alpha_holds(int template_index, int ref, const double* slots) const {
  const Plan::TemplatePlan& tp = plan_->templates[template_index];
  const double* const all[max_patterns_per_rule] = {slots, slots, slots, slots};  // one pattern: any position is it
  for (int i = tp.ref_conds_begin[ref]; i < tp.ref_conds_begin[ref + 1]; ++i)
    if (!check(tp.alpha[tp.ref_conds[i]], all, parameters_.data())) return false;
  return true;
}

// Recomputes which patterns a changed fact passes: only those whose own conditions read a slot that
// changed are tested again.
void Engine::update_alpha(FactId fact) {
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  const std::uint32_t changed = changed_slots_[fact];  // cleared by match_fact
  if (tp.words == 0) return;
  const int local = local_of(fact);
  const double* slots = memory_.slots(fact);
  const double* const all[max_patterns_per_rule] = {slots, slots, slots, slots};
  const double* parameters = parameters_.data();
  std::uint64_t* row = pass_[t].data() + static_cast<std::size_t>(local) * tp.words;
  if (const CompiledAlpha passes = compiled_alpha_[t]) {
    // Every pattern's own conditions at once, natively; a gated-off rule's bits wait until its gate opens.
    const std::uint64_t frozen = frozen_[t][0], old = row[0];
    const std::uint64_t fresh = passes(all, parameters, ~frozen) | (old & frozen);
    for (std::uint64_t diff = old ^ fresh; diff; diff &= diff - 1) {
      const int bit = __builtin_ctzll(diff);
      set_pass(t, local, tp.bit_ref[bit], (fresh >> bit) & 1);
    }
    return;
  }
  const int* rule_of = tp.ref_rule.data();
  const int* bit_of = tp.ref_bit.data();
  const std::uint32_t* reads = tp.ref_reads.data();
  const char* gate = gate_.data();
  const std::size_t bits = tp.bit_ref.size();
  int* list = passing_[t].data() + static_cast<std::size_t>(local) * bits;
  int& size = passing_size_[t][local];
  std::vector<int>& fresh = scratch_refs_;
  fresh.clear();
  auto passes = [&](int ref) {
    // Nothing it reads changed, or a gated-off rule's bit, which waits until its gate opens: as it was.
    if (!gate[rule_of[ref]] || (reads[ref] & changed) == 0)
      return ((row[bit_of[ref] >> 6] >> (bit_of[ref] & 63)) & 1) != 0;
    for (int i = tp.ref_conds_begin[ref]; i < tp.ref_conds_begin[ref + 1]; ++i)
      if (!check(tp.alpha[tp.ref_conds[i]], all, parameters)) return false;
    return true;
  };
  for (int ref : tp.bit_ref)
    if (passes(ref)) fresh.push_back(bit_of[ref]);
  for (int i = 0; i < size; ++i) row[list[i] >> 6] &= ~(std::uint64_t{1} << (list[i] & 63));
  for (int bit : fresh) row[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  std::copy(fresh.begin(), fresh.end(), list);
  size = static_cast<int>(fresh.size());
}

// Retests one pattern's own conditions on every live fact of its template.
void Engine::refresh_alpha(int template_index, int ref) {
  for (FactId fact : memory_.facts_of(template_index))
    set_pass(template_index, local_of(fact), ref, alpha_holds(template_index, ref, memory_.slots(fact)));
}

// A parameter that own conditions read has changed: retest the patterns that have them.
void Engine::refresh_alpha_for_parameter(int parameter) {
  for (const auto& [t, ref] : plan_->alpha_by_parameter[parameter])
    if (gate_[plan_->templates[t].refs[ref].rule]) refresh_alpha(t, ref);
}

// A rule of a one-word direct group whose gate shut (or opened): its position is closed (open) there.
void Engine::close_direct_position(int rule, bool closed) {
  const int position = plan_->direct_position[rule];
  const int group = plan_->rules[rule].group;
  if (position < 0 || plan_->direct_groups[group].words != 1) return;
  const std::uint64_t bit = std::uint64_t{1} << position;
  direct_closed_of_[group] = closed ? direct_closed_of_[group] | bit : direct_closed_of_[group] & ~bit;
}

void Engine::update_gates(int parameter) {
  for (int rule : plan_->gates_by_parameter[parameter]) {
    bool gate = true;
    for (const Test& t : plan_->rules[rule].gate) gate = gate && holds(t, nullptr, parameters_.data());
    if (gate == static_cast<bool>(gate_[rule])) continue;
    gate_[rule] = gate;
    close_direct_position(rule, !gate);
    const Rule& r = rules_->rules[rule];
    if (r.is_goal_rule()) continue;
    for (std::size_t p = 0; p < r.patterns.size(); ++p) {
      const int t = r.patterns[p].template_index;
      const int ref = plan_->rules[rule].ref[p];
      const int bit = plan_->templates[t].refs[ref].bit;
      if (bit < 0) continue;
      frozen_[t][bit / 64] ^= std::uint64_t{1} << (bit % 64);
      if (gate) refresh_alpha(t, ref);  // its bits are stale
    }
  }
}

// --- Facts and parameters -------------------------------------------------------------------

FactId Engine::assert_fact(int template_index) {
  if (direct_firing_ != no_fact) direct_disturbed_ = true;  // from a host function: engine_direct.cpp re-matches
  const FactId fact = memory_.assert_fact(template_index);
  if (fact == no_fact) {
    capacity_exceeded_ = true;
    return no_fact;
  }
  changed_slots_[fact] = ~0u;  // every slot is new
  mark_changed(fact);
  return fact;
}

void Engine::retract(FactId fact) {
  if (!memory_.alive(fact)) return;
  if (direct_firing_ != no_fact) direct_disturbed_ = true;
  agenda_.remove_with_fact(fact);
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  std::fill_n(pass_[t].data() + static_cast<std::size_t>(local_of(fact)) * tp.words, tp.words, std::uint64_t{0});
  passing_size_[t][local_of(fact)] = 0;
  memory_.retract(fact);
  is_changed_[fact] = 0;  // a stale entry in changed_ is skipped by settle()
}

void Engine::set_slot(FactId fact, int slot, double value) {
  if (!memory_.alive(fact)) return;  // a retracted (or never asserted) fact: nothing to write or match
  if (direct_firing_ != no_fact && fact != direct_firing_) direct_disturbed_ = true;
  date_writes(fact, write_at(memory_.slots(fact)[slot], slot, value));  // a host's write: dated at once
}

void Engine::set_parameter(int index, double value) {
  if (same_value(parameters_[index], value)) return;
  parameters_[index] = value;
  parameter_changed_[index] = 1;
  any_parameter_changed_ = true;
  update_gates(index);
}

}  // namespace kbc
