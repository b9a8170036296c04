// Incremental matching, forward chaining and firing (see engine.hpp for the semantics).
#include "kbc/rules/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace kbc {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::finished: return "finished";
    case RunStatus::halted: return "halted";
    case RunStatus::firing_cap: return "firing_cap";
    case RunStatus::capacity_exceeded: return "capacity_exceeded";
    case RunStatus::deadline: return "deadline";
  }
  return "unknown";
}

Engine::Engine(std::shared_ptr<const RuleBase> rules, EngineOptions options)
    : rules_(std::move(rules)),
      options_(options),
      memory_(*rules_, options.facts_per_template),
      agenda_(options.agenda_capacity) {
  const RuleBase& base = *rules_;
  for (const auto& p : base.parameters) parameters_.push_back(p.value);
  settled_parameters_ = parameters_;
  parameter_changed_.assign(parameters_.size(), 0);
  // Until the host binds them, host functions return NaN (conditions on NaN are false): calling
  // an empty std::function would throw inside run().
  host_.assign(base.functions.size(), [](const double*, int) { return std::nan(""); });
  host_bound_.assign(base.functions.size(), 0);
  patterns_by_template_.resize(base.templates.size());
  rules_by_parameter_.resize(base.parameters.size());
  rules_by_goal_.resize(base.goals.size());
  for (std::size_t r = 0; r < base.rules.size(); ++r) {
    if (base.rules[r].is_goal_rule()) {  // tried by prove(), never on the agenda
      rules_by_goal_[base.rules[r].concludes].push_back(static_cast<int>(r));
      continue;
    }
    for (std::size_t p = 0; p < base.rules[r].patterns.size(); ++p)
      patterns_by_template_[base.rules[r].patterns[p].template_index].push_back({static_cast<int>(r), static_cast<int>(p)});
    for (int param : base.rules[r].parameters_read) rules_by_parameter_[param].push_back(static_cast<int>(r));
  }
  for (auto& goal_rules : rules_by_goal_)
    std::stable_sort(goal_rules.begin(), goal_rules.end(),
                     [&](int a, int b) { return base.rules[a].salience > base.rules[b].salience; });
  proof_stack_.reserve(options_.max_proof_depth + 1);
  changed_.reserve(memory_.capacity());
  is_changed_.assign(memory_.capacity(), 0);
  rule_firings_.assign(base.rules.size(), 0);
}

bool Engine::bind_function(std::string_view name, HostFunction function, std::string* error) {
  auto index = rules_->find_function(name);
  if (!index) {
    if (error) *error = "the rule base declares no function '" + std::string(name) + "'";
    return false;
  }
  if (!function) {
    if (error) *error = "function '" + std::string(name) + "' bound to nothing";
    return false;
  }
  host_[*index] = std::move(function);
  host_bound_[*index] = 1;
  return true;
}

std::vector<std::string> Engine::unbound_functions() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < host_.size(); ++i)
    if (!host_bound_[i]) out.push_back(rules_->functions[i].name);
  return out;
}

FactId Engine::assert_fact(int template_index) {
  const FactId fact = memory_.assert_fact(template_index);
  if (fact == no_fact) {
    capacity_exceeded_ = true;
    return no_fact;
  }
  mark_changed(fact);
  return fact;
}

void Engine::retract(FactId fact) {
  if (!memory_.alive(fact)) return;
  agenda_.remove_with_fact(fact);
  memory_.retract(fact);
  is_changed_[fact] = 0;  // a stale entry in changed_ is skipped by settle()
}

namespace {
bool same_value(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || a == b; }
}  // namespace

void Engine::set_slot(FactId fact, int slot, double value) {
  double& current = memory_.slots(fact)[slot];
  if (same_value(current, value)) return;
  current = value;
  memory_.touch(fact);  // recency is the time of the latest change, not of the first in a batch
  mark_changed(fact);
}

void Engine::set_parameter(int index, double value) {
  if (same_value(parameters_[index], value)) return;
  parameters_[index] = value;
  parameter_changed_[index] = 1;
  any_parameter_changed_ = true;
}

void Engine::mark_changed(FactId fact) {
  if (is_changed_[fact]) return;
  is_changed_[fact] = 1;
  changed_.push_back(fact);
}

void Engine::set_tracing(bool on) {
  if (on) trace_.enable(options_.trace_capacity); else trace_.disable();
}

bool Engine::stage_holds(const Rule& r, int position, const double* const* slots, const double* parameters) const {
  EvalContext context;
  context.facts = slots;
  context.parameters = parameters;
  for (int c : r.stage_conditions[position]) {
    const double v = evaluate(r.conditions[c].test, context);
    if (!(v != 0.0) || v != v) return false;
  }
  return true;
}

void Engine::add_activation(int rule) {
  const Rule& r = rules_->rules[rule];
  Activation a;
  a.rule = rule;
  a.salience = r.salience;
  a.group = r.group;
  a.fact_count = static_cast<int>(r.patterns.size());
  for (int i = 0; i < a.fact_count; ++i) {
    a.facts[i] = binding_[i];
    a.recency[i] = memory_.stamp(binding_[i]);
  }
  for (int i = 1; i < a.fact_count; ++i)  // newest first; at most max_patterns_per_rule stamps
    for (int j = i; j > 0 && a.recency[j - 1] < a.recency[j]; --j) std::swap(a.recency[j - 1], a.recency[j]);
  if (!agenda_.add(a)) capacity_exceeded_ = true;
}

// Binds patterns from `position` on; `fixed_position` (or -1) is already bound to `fixed_fact`.
void Engine::extend(int rule, int position, int fixed_position, FactId fixed_fact) {
  const Rule& r = rules_->rules[rule];
  if (position == static_cast<int>(r.patterns.size())) {
    add_activation(rule);
    return;
  }
  auto bind = [&](FactId fact) {
    for (int q = 0; q < position; ++q)
      if (binding_[q] == fact) return;  // facts in a tuple are distinct
    if (fixed_position > position && fact == fixed_fact) return;
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (stage_holds(r, position, bound_slots_.data(), parameters_.data())) extend(rule, position + 1, fixed_position, fixed_fact);
  };
  if (position == fixed_position) {
    bind(fixed_fact);
    return;
  }
  for (FactId fact : memory_.facts_of(r.patterns[position].template_index)) bind(fact);
}

void Engine::match_fact(FactId fact) {
  agenda_.remove_with_fact(fact);
  for (const PatternRef& ref : patterns_by_template_[memory_.template_of(fact)]) extend(ref.rule, 0, ref.position, fact);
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
    if (!usable) { ++index[position]; continue; }
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (position + 1 < n) { ++position; continue; }
    bool held = true, holds = true;
    for (int p = 0; p < n; ++p) {
      held = held && stage_holds(r, p, bound_slots_.data(), settled_parameters_.data());
      holds = holds && stage_holds(r, p, bound_slots_.data(), parameters_.data());
    }
    if (holds && !held && !agenda_.contains(rule, binding_.data(), n)) add_activation(rule);
    if (held && !holds) agenda_.remove(rule, binding_.data(), n);
    ++index[position];
  }
}

void Engine::settle() {
  for (FactId fact : changed_)
    if (is_changed_[fact]) match_fact(fact);
  if (any_parameter_changed_) {
    for (std::size_t p = 0; p < parameters_.size(); ++p) {
      if (!parameter_changed_[p]) continue;
      for (int rule : rules_by_parameter_[p]) match_rule_for_parameters(rule);
      parameter_changed_[p] = 0;
    }
    settled_parameters_ = parameters_;  // same size: no allocation
    any_parameter_changed_ = false;
  }
  for (FactId fact : changed_) is_changed_[fact] = 0;
  changed_.clear();
}

void Engine::fire(const Activation& activation) {
  ++rule_firings_[activation.rule];
  Firing* record = trace_.enabled() ? trace_.begin_firing(memory_, activation.rule, activation.facts.data(),
                                                          activation.fact_count)
                                    : nullptr;
  current_firing_ = record ? static_cast<int>(trace_.firings().size()) - 1 : -1;
  execute(rules_->rules[activation.rule], activation.facts.data());
  if (record) trace_.end_firing(memory_, *record);
}

// Runs a rule's actions with its patterns bound to `facts`.
void Engine::execute(const Rule& r, const FactId* facts) {
  std::array<const double*, max_patterns_per_rule> slots{};
  for (std::size_t i = 0; i < r.patterns.size(); ++i) slots[i] = memory_.slots(facts[i]);
  EvalContext context;
  context.facts = slots.data();
  context.parameters = parameters_.data();
  context.host = host_.data();
  for (const Action& action : r.actions) {
    switch (action.kind) {
      case ActionKind::set_slot:
        set_slot(facts[action.pattern], action.slot, evaluate(action.value, context));
        break;
      case ActionKind::set_parameter: {
        const double value = evaluate(action.value, context);
        if (rules_->parameters[action.parameter].admits(value)) set_parameter(action.parameter, value);
        else ++rejected_parameter_writes_;
        break;
      }
      case ActionKind::assert_fact: {
        const FactId fact = assert_fact(action.template_index);
        if (fact == no_fact) break;
        for (const auto& [slot, value] : action.slot_values) memory_.slots(fact)[slot] = evaluate(value, context);
        break;
      }
      case ActionKind::retract: retract(facts[action.pattern]); break;
      case ActionKind::call: (void)evaluate(action.value, context); break;
      case ActionKind::halt: halted_ = true; break;
      case ActionKind::prove: {
        std::array<FactId, max_patterns_per_rule> arguments{};
        const int count = static_cast<int>(action.goal.argument_patterns.size());
        for (int i = 0; i < count; ++i) arguments[i] = facts[action.goal.argument_patterns[i]];
        (void)prove_goal(action.goal.goal, arguments.data(), count, 0);
        break;
      }
    }
  }
}

RunResult Engine::run() noexcept {
  RunResult result;
  halted_ = false;
  capacity_exceeded_ = false;
  if (trace_.enabled()) trace_.clear();
  settle();
  const int groups = static_cast<int>(rules_->groups.size());
  for (int group = 0; group < groups && !halted_; ++group) {
    for (;;) {
      const int next = agenda_.next(group);
      if (next < 0) break;
      if (result.firings >= options_.max_firings_per_run) {  // only a firing left undone hits the cap
        result.status = RunStatus::firing_cap;
        return result;
      }
      if (deadline_expired_ && deadline_expired_(deadline_context_)) {  // the host's clock says time is up
        result.status = RunStatus::deadline;
        return result;
      }
      const Activation activation = agenda_.take(next);
      fire(activation);
      ++result.firings;
      settle();
      if (halted_) break;
    }
  }
  if (capacity_exceeded_) result.status = RunStatus::capacity_exceeded;
  else if (halted_) result.status = RunStatus::halted;
  return result;
}

}  // namespace kbc
