// Deferred activations: a one-word direct group's activations kept off the agenda until it runs.
//
// While run() is at group g and group g + 1 is a one-word direct group, match_fact() keeps a fact's
// activations of g + 1 in its DirectFact instead of on the agenda, and direct_enter(g + 1) takes them
// from there: the same activations, without adding each to the agenda only to take it off at its
// firing. They go onto the agenda, as they stand, wherever the agenda would be read or changed in
// another way first: a parameter's change (set_parameter(); its matching reads the agenda), and the end
// of a run that stops before g + 1; a fact matched again (a host's prove() during a firing settles)
// drops them, as the agenda's. A host function that reads the agenda during a run may miss them, and
// those the running group took (DirectFact::virtual_active). They take no room on the agenda, so an
// agenda that overflows may lose other activations than without them (EngineOptions).
#include "rules/engine_plan.hpp"

namespace kbc {

void Engine::defer(FactId fact, int position) {
  DirectFact& state = direct_fact_[fact];
  state.deferred |= (std::uint64_t{1} << position);
  if (!state.listed) {
    if (deferred_.empty()) deferred_group_ = deferring_;
    state.listed = true;
    deferred_.push_back(fact);  // capacity reserved: every fact
  }
}

void Engine::add_direct_activations(int group, FactId fact, std::uint64_t positions) {
  if (!memory_.alive(fact)) return;  // retracted meanwhile
  const Plan::DirectGroup& g = plan_->direct_groups[group];
  const FactId bound = binding_[0];  // (a host function may change a parameter in the middle of a match)
  binding_[0] = fact;
  for (; positions; positions &= positions - 1) add_activation(g.rule[__builtin_ctzll(positions)]);
  binding_[0] = bound;
}

void Engine::undefer_all() {
  for (FactId fact : deferred_) {
    DirectFact& state = direct_fact_[fact];
    state.listed = false;
    add_direct_activations(deferred_group_, fact, state.deferred);
    state.deferred = 0;
  }
  deferred_.clear();
  deferred_group_ = -1;
}

void Engine::take_deferred(int group) {
  if (deferred_.empty() || group != deferred_group_) return;
  for (FactId fact : deferred_) {
    DirectFact& state = direct_fact_[fact];
    state.listed = false;
    const std::uint64_t positions = state.deferred;
    state.deferred = 0;
    if (!positions || !memory_.alive(fact)) continue;
    direct_admit(fact, 1);  // none of the agenda's activations is of it (match_fact() removed them)
    direct_mask(fact, active_mask)[0] |= positions;
    direct_mask(fact, excluded_mask)[0] &= ~positions;
    state.virtual_active = positions;
  }
  deferred_.clear();
  deferred_group_ = -1;
}

}  // namespace kbc
