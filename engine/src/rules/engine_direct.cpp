// Direct groups: a group whose rules each match one fact and change nothing but that fact and
// parameters, fired without the agenda.
//
// The agenda's order among such activations is: salience, then the fact's stamp (newest first), then
// the rule's position in the file, then the fact id. So each fact's best activation is the first of
// the group's rules, by salience and then file order (the Plan's positions), that holds on it and has
// not fired since the fact last changed; and the next firing is the best fact's best activation, by
// salience and then stamp (stamps are unique, so the rule and fact-id ties never arise between facts).
// Only the fact that fired can change, so after a firing only its best activation is looked for
// again. A condition's outcome is kept until a slot it reads changes; one found false rules out every
// rule of the group that has it. The rules are tested in order until one holds; in a group of at most
// 64 rules whose conditions are among the template's first 64, with bit operations only.
//
// The other groups' matching of the facts the group changes (pass bits, joins, their activations)
// waits until the group ends, or until a firing changes a parameter (or the host changes something
// else), and is then done once by settle(): the same agenda the firings one by one would have left,
// because what settle() adds for a changed fact depends only on the facts and parameters then, except
// for refraction, which direct_flush() restores by removing the activations that have fired since
// their fact last changed. tests/engine/test_direct_groups.cpp compares both ways on random rule bases.
// The exception is an agenda that overflows (capacity_exceeded): the flush briefly holds the fired
// activations it then removes, the firings one by one hold others, so the two may lose different ones.
#include <algorithm>

#include "rules/engine_plan.hpp"

namespace kbc {

using detail::check;

namespace {
inline std::uint64_t bit_of(int position) { return std::uint64_t{1} << (position % 64); }
}  // namespace

// The fact's best activation in the group, as a position; -1 when it has none. The outcomes of the
// fact's own conditions (ids below 64) are kept in its DirectFact until a slot they read changes.
int Engine::direct_best(int group, FactId fact) {
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  DirectFact& state = direct_fact_[fact];
  std::uint64_t valid = state.valid, value = state.value;
  const double* slots = memory_.slots(fact);
  const double* const all[max_patterns_per_rule] = {slots, slots, slots, slots};
  const double* parameters = parameters_.data();
  std::uint64_t* active = direct_mask(fact, active_mask);
  std::uint64_t* excluded = direct_mask(fact, excluded_mask);
  const std::uint64_t* mine = g.of_template.data() + static_cast<std::size_t>(t) * g.words;
  if (g.one_word) {  // bit by bit: the first candidate's first unknown condition, until one passes
    const std::uint64_t* needed = g.needed_by[t].data();
    int found = -1;
    for (std::uint64_t candidates = mine[0] & ~excluded[0] & ~direct_closed_; candidates;) {
      const int position = __builtin_ctzll(candidates);
      const std::uint64_t need = g.need[position];
      if (const std::uint64_t known_false = need & valid & ~value) {  // rules out every rule that has it
        candidates &= ~needed[__builtin_ctzll(known_false)];
        continue;
      }
      const std::uint64_t missing = need & ~valid;
      if (!missing) {
        found = position;
        break;
      }
      const int id = __builtin_ctzll(missing);  // cheapest first
      const std::uint64_t b = std::uint64_t{1} << id;
      valid |= b;
      if (check(tp.alpha[id], all, parameters)) {
        value |= b;
      } else {
        value &= ~b;
        candidates &= ~needed[id];
      }
    }
    state.valid = valid;
    state.value = value;
    return found;
  }
  auto rule_out = [&](int id) {  // a false condition: no rule of the group that has it holds
    const std::uint64_t* needed = g.needed_by[t].data() + static_cast<std::size_t>(id) * g.words;
    for (int w = 0; w < g.words; ++w) excluded[w] |= needed[w];
  };
  auto condition = [&](int id) {
    if (id >= 64) return check(tp.alpha[id], all, parameters);
    const std::uint64_t b = std::uint64_t{1} << id;
    if (!(valid & b)) {
      valid |= b;
      if (check(tp.alpha[id], all, parameters)) value |= b;
      else value &= ~b;
    }
    return (value & b) != 0;
  };
  auto holds = [&](int position) {
    if (!gate_[g.rule[position]]) return false;
    if (g.need_fits[position]) {
      const std::uint64_t need = g.need[position];
      if (const std::uint64_t known_false = need & valid & ~value) {
        rule_out(__builtin_ctzll(known_false));
        return false;
      }
      for (std::uint64_t missing = need & ~valid; missing; missing &= missing - 1) {  // cheapest first
        const int id = __builtin_ctzll(missing);
        if (!condition(id)) {
          rule_out(id);
          return false;
        }
      }
      return true;
    }
    const int ref = g.ref[position];
    for (int i = tp.ref_conds_begin[ref]; i < tp.ref_conds_begin[ref + 1]; ++i)
      if (!condition(tp.ref_conds[i])) {
        rule_out(tp.ref_conds[i]);
        return false;
      }
    return true;
  };
  int found = -1;
  for (int w = 0; w < g.words && found < 0; ++w)
    for (std::uint64_t open = mine[w] & ~excluded[w]; open; open = mine[w] & ~excluded[w]) {
      const int position = w * 64 + __builtin_ctzll(open);
      const std::uint64_t m = bit_of(position);
      if ((active[w] & m) || holds(position)) {
        active[w] |= m;
        found = position;
        break;
      }
      excluded[w] |= m;
    }
  state.valid = valid;
  state.value = value;
  return found;
}

bool Engine::direct_before(int group, FactId a, FactId b) const {
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  const int pa = direct_fact_[a].best, pb = direct_fact_[b].best;
  if (g.salience[pa] != g.salience[pb]) return g.salience[pa] > g.salience[pb];
  return memory_.stamp(a) > memory_.stamp(b);  // distinct facts have distinct stamps: the agenda's rule
}  // and fact-id ties cannot arise between them

// Moves a fact whose best activation changed to its place in the heap.
void Engine::direct_sift(int group, FactId fact) {
  int at = direct_fact_[fact].heap_at;
  auto place = [&](int i, FactId f) {
    direct_heap_[i] = f;
    direct_fact_[f].heap_at = i;
  };
  while (at > 0 && direct_before(group, fact, direct_heap_[(at - 1) / 2])) {
    place(at, direct_heap_[(at - 1) / 2]);
    at = (at - 1) / 2;
  }
  const int n = static_cast<int>(direct_heap_.size());
  for (;;) {
    int child = 2 * at + 1;
    if (child >= n) break;
    if (child + 1 < n && direct_before(group, direct_heap_[child + 1], direct_heap_[child])) ++child;
    if (!direct_before(group, direct_heap_[child], fact)) break;
    place(at, direct_heap_[child]);
    at = child;
  }
  place(at, fact);
}

void Engine::direct_pop(int group) {
  direct_fact_[direct_heap_[0]].heap_at = -1;
  const FactId last = direct_heap_.back();
  direct_heap_.pop_back();
  if (direct_heap_.empty()) return;
  direct_heap_[0] = last;
  direct_fact_[last].heap_at = 0;
  direct_sift(group, last);
}

void Engine::direct_admit(FactId fact, int words) {
  DirectFact& state = direct_fact_[fact];
  if (state.member) return;
  state.member = 1;
  state.valid = state.value = 0;
  direct_facts_.push_back(fact);
  std::uint64_t* const active = direct_mask(fact, active_mask);
  std::uint64_t* const excluded = direct_mask(fact, excluded_mask);
  std::uint64_t* const fired = direct_mask(fact, fired_mask);
  if (words == 1) {  // the common case, without the three memset calls the loop compiles to
    active[0] = fired[0] = 0;
    excluded[0] = ~std::uint64_t{0};
  } else {
    std::fill_n(active, words, std::uint64_t{0});
    std::fill_n(excluded, words, ~std::uint64_t{0});
    std::fill_n(fired, words, std::uint64_t{0});
  }
}

// The group's activations, from the agenda (where they stay until they fire or settle() replaces them).
void Engine::direct_enter(int group) {
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  direct_facts_.clear();
  direct_heap_.clear();
  direct_closed_ = g.words == 1 ? direct_closed_of_[group] : 0;  // one word: the positions whose gate is shut
  for (int item : agenda_.heaps_[group]) {
    const Activation& a = agenda_.items_[item];
    const FactId fact = a.facts[0];
    direct_admit(fact, g.words);  // at its first activation
    const int position = plan_->direct_position[a.rule];
    direct_mask(fact, active_mask)[position / 64] |= bit_of(position);
    direct_mask(fact, excluded_mask)[position / 64] &= ~bit_of(position);
  }
  for (FactId fact : direct_facts_) {
    direct_fact_[fact].best = direct_best(group, fact);  // >= 0: it has an activation
    if (direct_fact_[fact].best < 0) continue;
    direct_fact_[fact].heap_at = static_cast<int>(direct_heap_.size());
    direct_heap_.push_back(fact);
    if (direct_heap_.size() > 1) direct_sift(group, fact);
  }
}

// The matching the group's firings left waiting, and refraction for the facts it changed.
void Engine::direct_flush(int group) {
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  for (FactId fact : direct_facts_)  // an unchanged fact's firings were taken off the agenda as they fired
    if (!is_changed_[fact])
      for (int w = 0; w < g.words; ++w) direct_mask(fact, fired_mask)[w] = 0;
  settle();
  for (FactId fact : direct_facts_) {
    direct_fact_[fact].member = 0;
    direct_fact_[fact].heap_at = -1;
    const std::uint64_t* fired = direct_mask(fact, fired_mask);
    for (int w = 0; w < g.words; ++w)
      for (std::uint64_t left = fired[w]; left; left &= left - 1) {
        const int position = w * 64 + __builtin_ctzll(left);
        agenda_.remove(g.rule[position], &fact, 1);
      }
  }
  direct_facts_.clear();
  direct_heap_.clear();
}

// Fires the group until it has no activation left (true), or the run must stop (false, status set).
bool Engine::run_direct(int group, RunResult& result) {
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  direct_enter(group);
  while (!direct_heap_.empty()) {
    const FactId fact = direct_heap_[0];
    DirectFact& state = direct_fact_[fact];
    const int position = state.best;
    const int rule = g.rule[position];
    if (result.firings >= options_.max_firings_per_run) {
      direct_flush(group);
      result.status = RunStatus::firing_cap;
      return false;
    }
    if (deadline_expired_ && deadline_expired_(deadline_context_)) {
      direct_flush(group);
      result.status = RunStatus::deadline;
      return false;
    }
    direct_take(fact, rule);
    const std::uint64_t stamp = memory_.stamp(fact);
    const std::uint32_t written_before = changed_slots_[fact];  // the slots this firing writes, apart from those
    changed_slots_[fact] = 0;                                   // written before
    direct_firing_ = fact;
    fire(rule, &fact, 1);
    direct_firing_ = no_fact;
    ++result.firings;
    const std::uint32_t written = changed_slots_[fact];
    changed_slots_[fact] |= written_before;
    std::uint64_t* const active = direct_mask(fact, active_mask);
    const bool changed = memory_.stamp(fact) != stamp;  // then every rule may fire on it again
    if (changed) {
      const auto& readers = plan_->templates[memory_.template_of(fact)].slot_readers;
      for (std::uint32_t left = written; left; left &= left - 1) {
        const auto slot = static_cast<std::size_t>(__builtin_ctz(left));
        if (slot < readers.size()) state.valid &= ~readers[slot];
      }
    }
    direct_refract(active, position, changed);
    // Anything beyond this fact's slots (a parameter, a halt, a host function writing another fact,
    // asserting or retracting): match it all now, then carry on from the agenda.
    if (any_parameter_changed_ || halted_ || direct_disturbed_) {
      direct_disturbed_ = false;
      direct_flush(group);
      if (halted_) return true;
      direct_enter(group);
      continue;
    }
    const int best = direct_best(group, fact);
    state.best = best;
    if (best < 0) direct_pop(group);
    else if (direct_heap_.size() > 1) direct_sift(group, fact);  // one fact (one axis) is in its place
  }
  direct_flush(group);
  return true;
}

}  // namespace kbc
