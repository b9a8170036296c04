// The engine's state apart from its description: copies and checkpoints (engine.hpp, state_io.hpp).
// visit_state() names every member that changes while the engine runs; what the constructor derives from the
// rule base and the options (the plan, the compiled rules' hooks, the goal rules' order, the templates' first
// facts, the direct groups' layout) is made again by the constructor and not written. A member added to the
// matching state must be added here too: the copy and checkpoint tests (test_state.cpp) compare whole runs.
#include "kbc/rules/engine.hpp"

#include "engine_plan.hpp"

namespace kbc {

Engine::HostBindings& Engine::HostBindings::operator=(const HostBindings& other) {
  if (this == &other) return *this;
  functions = other.functions;
  calls = other.calls;
  bound = other.bound;
  for (std::size_t i = 0; i < calls.size(); ++i)  // a call into other's function calls this one's copy instead
    if (i < other.functions.size() && calls[i].context == static_cast<const void*>(&other.functions[i]))
      calls[i] = HostCall::of(functions[i]);
  return *this;
}

// A fresh engine of the same rule base and options (every buffer reserved as the constructor reserves it),
// sharing the plan, then other's state read into it: assigning into reserved vectors keeps their capacity,
// which a plain member-wise copy would not (the agenda and the trace are full when their vector is).
Engine::Engine(const Engine& other) : Engine(other.rules_, other.options_) {
  plan_ = other.plan_;
  host_ = other.host_;
  deadline_expired_ = other.deadline_expired_;
  deadline_context_ = other.deadline_context_;
  StateWriter out;
  other.save_state(out);
  StateReader in(out.data().data(), out.data().size());
  load_state(in);
}

Engine& Engine::operator=(const Engine& other) {
  if (this != &other) *this = Engine(other);
  return *this;
}

void Engine::save_state(StateWriter& out) const { const_cast<Engine*>(this)->visit_state(out); }

bool Engine::load_state(StateReader& in) {
  visit_state(in);
  if (in.ok() && !proof_stack_.empty()) in.fail("a proof in progress");
  return in.ok();
}

namespace {

// FNV-1a (state_io.hpp) over each parameter's name, default, bounds and flags, in declaration order.
std::uint64_t parameters_declaration_hash(const RuleBase& rules) {
  std::uint64_t h = fnv1a_offset;
  for (const ParameterSpec& p : rules.parameters) {
    h = fnv1a(p.name.data(), p.name.size() + 1, h);
    for (double v : {p.value, p.low, p.high}) h = fnv1a(&v, sizeof v, h);
    const unsigned char flags = static_cast<unsigned char>(p.low_open | p.high_open << 1 | p.integer << 2);
    h = fnv1a(&flags, 1, h);
  }
  return h;
}

}  // namespace

template <class Archive>
void Engine::visit_state(Archive& a) {
  // The shape first: a state of another rule base or other options is refused before anything is read into it.
  std::array<std::uint64_t, 5> shape = {rules_->templates.size(), rules_->rules.size(), rules_->parameters.size(),
                                        static_cast<std::uint64_t>(memory_.capacity()),
                                        static_cast<std::uint64_t>(options_.agenda_capacity)};
  const auto expected = shape;
  a.field(shape);
  if constexpr (Archive::reading) {
    if (a.ok() && shape != expected) return a.fail("the engine's state is of another rule base or other options");
  }
  // The parameters' declarations too (defaults and ranges are not in the rule base's fingerprint): a state of a
  // rule base whose parameters were declared otherwise holds values the engine's own declarations may refuse.
  std::uint64_t declared = parameters_declaration_hash(*rules_);
  const std::uint64_t declared_here = declared;
  a.field(declared);
  if constexpr (Archive::reading) {
    if (a.ok() && declared != declared_here)
      return a.fail("the engine's state is of a rule base whose parameters are declared otherwise (defaults, ranges)");
  }
  a.field(options_.max_firings_per_run);
  bool tracing = trace_.enabled();
  a.field(tracing);
  if constexpr (Archive::reading) {
    if (!a.ok()) return;
    set_tracing(tracing);  // the trace's buffers reserved before its records are read into them
  }
  memory_.visit_state(a);
  agenda_.visit_state(a);
  trace_.visit_state(a);
  a.field(parameters_);
  a.field(settled_parameters_);
  a.field(parameter_changed_);
  a.field(any_parameter_changed_);
  a.field(changed_);
  a.field(is_changed_);
  a.field(rule_firings_);
  std::uint64_t proofs = proof_stack_.size();  // empty between runs: only its size
  a.field(proofs);
  if constexpr (Archive::reading) {
    if (a.ok() && proofs != 0) return a.fail("a proof in progress");
  }
  a.field(current_firing_);
  a.field(rejected_parameter_writes_);
  a.field(capacity_exceeded_);
  a.field(halted_);
  a.field(binding_);
  a.field(gate_);
  a.field(pass_);
  a.field(frozen_);
  a.field(changed_slots_);
  a.field(passing_);
  a.field(passing_size_);
  a.field(scratch_refs_);
  a.field(direct_fact_);
  a.field(direct_masks_);
  a.field(direct_firing_);
  a.field(direct_disturbed_);
  a.field(direct_closed_);
  a.field(direct_closed_of_);
  a.field(direct_facts_);
  a.field(direct_heap_);
}

template void Engine::visit_state(StateWriter&);
template void Engine::visit_state(StateReader&);

}  // namespace kbc
