// Incremental matching, forward chaining and firing (see engine.hpp for the semantics).
//
// What makes matching cheap, without changing what matches (each is exact, never a heuristic):
// - A condition `x op y`, where x and y are a slot, a parameter or a constant (under abs() or a
//   minus), is compared natively; any other condition runs on the expression machine. Conditions
//   have no side effects (they cannot call the host), so they are tested cheapest first.
// - Conditions that read parameters only are a rule's gate, evaluated when a parameter changes; a
//   rule whose gate is false is not matched at all.
// - Conditions that read one pattern only (its "own" conditions) are tested once per change of a
//   fact, shared by every pattern of that template with the same condition, and the outcome is kept
//   as one bit per (fact, pattern): a join tests the bit instead of the conditions.
// - A rule's run of slot writes is one program; a group of one-pattern rules that only write their
//   fact runs without the agenda (engine_direct.cpp).
// - The agenda keeps a heap per group and, per fact, the list of activations that contain it.
//
// This file holds construction, firing and run(); the rest is in engine_compiled.hpp/.cpp (conditions
// and values compiled), engine_plan.hpp/.cpp (the Plan), engine_memory.cpp (facts, pass bits, gates)
// and engine_match.cpp (matching).
#include "kbc/rules/engine.hpp"

#include <algorithm>
#include <cmath>

#include "kbc/rules/compiled_firing.hpp"
#include "rules/engine_plan.hpp"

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

using detail::holds;
using detail::Test;

Engine::Engine(std::shared_ptr<const RuleBase> rules, EngineOptions options)
    : rules_(std::move(rules)),
      options_(options),
      memory_(*rules_, options.facts_per_template),
      agenda_(options.agenda_capacity) {
  const RuleBase& base = *rules_;
  plan_ = std::make_shared<const Plan>(base);
  use_compiled(base);
  for (const auto& p : base.parameters) parameters_.push_back(p.value);
  settled_parameters_ = parameters_;
  parameter_changed_.assign(parameters_.size(), 0);
  // Until the host binds them, host functions return NaN (conditions on NaN are false): calling
  // an empty std::function would throw inside run().
  host_.functions.assign(base.functions.size(), [](const double*, int) { return std::nan(""); });
  host_.calls = host_calls_of(host_.functions.data(), host_.functions.size());  // never resized
  host_.bound.assign(base.functions.size(), 0);
  rules_by_goal_.resize(base.goals.size());
  for (std::size_t r = 0; r < base.rules.size(); ++r)
    if (base.rules[r].is_goal_rule()) rules_by_goal_[base.rules[r].concludes].push_back(static_cast<int>(r));
  for (auto& goal_rules : rules_by_goal_)
    std::stable_sort(goal_rules.begin(), goal_rules.end(),
                     [&](int a, int b) { return base.rules[a].salience > base.rules[b].salience; });
  proof_stack_.reserve(options_.max_proof_depth + 1);
  changed_.reserve(memory_.capacity());
  is_changed_.assign(memory_.capacity(), 0);
  rule_firings_.assign(base.rules.size(), 0);
  agenda_.prepare(static_cast<int>(base.groups.size()), memory_.capacity());

  // Matching state: no facts yet, so every pattern of every rule is empty.
  const std::size_t templates = base.templates.size();
  template_first_.assign(templates, 0);
  for (FactId f = memory_.capacity() - 1; f >= 0; --f) template_first_[memory_.template_of(f)] = f;
  const std::size_t per_template = static_cast<std::size_t>(std::max(options_.facts_per_template, 0));
  pass_.resize(templates);
  passing_.resize(templates);
  passing_size_.resize(templates);
  frozen_.resize(templates);
  for (std::size_t t = 0; t < templates; ++t) {
    const Plan::TemplatePlan& tp = plan_->templates[t];
    pass_[t].assign(per_template * tp.words, 0);
    passing_[t].assign(per_template * tp.bit_ref.size(), 0);
    passing_size_[t].assign(per_template, 0);
    frozen_[t].assign(tp.words, 0);
  }
  std::size_t bits = 0;
  for (const auto& tp : plan_->templates) bits = std::max(bits, tp.bit_ref.size());
  scratch_refs_.reserve(bits);
  changed_slots_.assign(memory_.capacity(), 0);
  direct_words_ = plan_->direct_words;
  direct_fact_.assign(memory_.capacity(), {});
  direct_masks_.assign(static_cast<std::size_t>(memory_.capacity()) * 3 * direct_words_, 0);
  direct_facts_.reserve(memory_.capacity());
  direct_heap_.reserve(memory_.capacity());
  gate_.assign(base.rules.size(), 1);
  direct_closed_of_.assign(base.groups.size(), 0);
  for (std::size_t r = 0; r < base.rules.size(); ++r) {
    bool gate = true;
    for (const Test& t : plan_->rules[r].gate) gate = gate && holds(t, nullptr, parameters_.data());
    gate_[r] = gate;
    close_direct_position(static_cast<int>(r), !gate);
    if (base.rules[r].is_goal_rule() || gate) continue;
    for (std::size_t p = 0; p < base.rules[r].patterns.size(); ++p) {
      const int t = base.rules[r].patterns[p].template_index;
      const int bit = plan_->templates[t].refs[plan_->rules[r].ref[p]].bit;
      if (bit >= 0) frozen_[t][bit / 64] |= std::uint64_t{1} << (bit % 64);
    }
  }
}

// The index of the declared function `name`, to be bound to something `callable` (false: to nothing), or none.
std::optional<std::size_t> Engine::function_to_bind(std::string_view name, bool callable, std::string* error) const {
  auto index = rules_->find_function(name);
  if (!index) {
    if (error) *error = "the rule base declares no function '" + std::string(name) + "'";
    return std::nullopt;
  }
  if (!callable) {
    if (error) *error = "function '" + std::string(name) + "' bound to nothing";
    return std::nullopt;
  }
  return static_cast<std::size_t>(*index);
}

bool Engine::bind_function(std::string_view name, HostFunction function, std::string* error) {
  const auto index = function_to_bind(name, static_cast<bool>(function), error);
  if (!index) return false;
  host_.functions[*index] = std::move(function);
  host_.calls[*index] = HostCall::of(host_.functions[*index]);
  host_.bound[*index] = 1;
  return true;
}

bool Engine::bind_function(std::string_view name, HostCall call, std::string* error) {
  const auto index = function_to_bind(name, call.function != nullptr, error);
  if (!index) return false;
  host_.calls[*index] = call;
  host_.bound[*index] = 1;
  return true;
}

std::vector<std::string> Engine::unbound_functions() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < host_.functions.size(); ++i)
    if (!host_.bound[i]) out.push_back(rules_->functions[i].name);
  return out;
}

void Engine::set_tracing(bool on) {
  if (on) trace_.enable(options_.trace_capacity);
  else trace_.disable();
}

// --- Firing ---------------------------------------------------------------------------------

void Engine::fire_traced(int rule, const FactId* facts, int fact_count) {
  Firing* record = trace_.begin_firing(memory_, rule, facts, fact_count);  // null past the trace's capacity
  current_firing_ = record ? static_cast<int>(trace_.firings().size()) - 1 : -1;
  execute(rule, facts, fact_count);
  if (record) trace_.end_firing(memory_, *record);
}

void Engine::write_parameter(int parameter, double value) {
  if (rules_->parameters[parameter].admits(value)) set_parameter(parameter, value);
  else ++rejected_parameter_writes_;
}

// Runs a rule's actions with its patterns bound to `facts` (one per pattern): compiled, if they are.
void Engine::execute(int rule, const FactId* facts, int fact_count) {
  if (compiled_rules_) {
    if (const auto fire = compiled_rules_[rule].fire) {
      std::array<double*, max_patterns_per_rule> slots;  // only the first fact_count are read
      for (int i = 0; i < fact_count; ++i) slots[i] = memory_.slots(facts[i]);
      CompiledFiring firing(*this, facts, slots.data());
      fire(firing);
      return;
    }
  }
  interpret(rule, facts, fact_count);
}

// The same, by the rule's plan: each value evaluated on the expression machine (evaluate()).
void Engine::interpret(int rule, const FactId* facts, int fact_count) {
  std::array<double*, max_patterns_per_rule> slots;  // only the first fact_count are read
  for (int i = 0; i < fact_count; ++i) slots[i] = memory_.slots(facts[i]);
  const Rule& r = rules_->rules[rule];
  const Plan::RulePlan& rp = plan_->rules[rule];
  std::array<std::uint32_t, max_patterns_per_rule> written{};  // per pattern, in the current run of writes
  EvalContext context;
  context.facts = slots.data();
  context.parameters = parameters_.data();
  context.host = host_.calls.data();
  context.targets = slots.data();
  context.written = written.data();
  const Expression* const* value = rp.values.data();
  const Plan::Step* step = rp.steps.data();
  const Plan::Step* const last = step + rp.steps.size();
  auto date = [&]() {
    for (int i = 0; i < fact_count; ++i) {
      date_writes(facts[i], written[i]);
      written[i] = 0;
    }
  };
  for (; step != last; ++step) {
    if (step->program >= 0) {  // a run of set_slot actions, in one program
      (void)evaluate(rp.programs[step->program], context);
      value += step->length;
      step += step->length - 1;
      continue;
    }
    if (step->kind == ActionKind::set_slot) {  // the common case, without touching the Action
      const double v = evaluate(**value++, context);
      written[step->pattern] |= write_at(slots[step->pattern][step->slot], step->slot, v);
      continue;
    }
    date();
    const Action& action = r.actions[static_cast<std::size_t>(step - rp.steps.data())];
    switch (action.kind) {
      case ActionKind::set_slot: break;
      case ActionKind::set_parameter: {
        write_parameter(action.parameter, evaluate(**value++, context));
        break;
      }
      case ActionKind::assert_fact: {
        const FactId fact = assert_fact(action.template_index);
        for (const auto& sv : action.slot_values) {
          const Expression& v = **value++;
          if (fact != no_fact) write_slot(fact, sv.first, evaluate(v, context));
        }
        break;
      }
      case ActionKind::retract:
        ++value;
        retract(facts[action.pattern]);
        break;
      case ActionKind::call: (void)evaluate(**value++, context); break;
      case ActionKind::halt:
        ++value;
        halted_ = true;
        break;
      case ActionKind::prove: {
        ++value;
        std::array<FactId, max_patterns_per_rule> arguments{};
        const int count = static_cast<int>(action.goal.argument_patterns.size());
        for (int i = 0; i < count; ++i) arguments[i] = facts[action.goal.argument_patterns[i]];
        (void)prove_goal(action.goal.goal, arguments.data(), count, 0);
        break;
      }
    }
  }
  date();
}

RunResult Engine::run() noexcept {
  RunResult result;
  halted_ = false;
  capacity_exceeded_ = false;
  if (trace_.enabled()) trace_.clear();
  settle();
  run_groups(result);
  if (result.status == RunStatus::finished) {
    if (capacity_exceeded_) result.status = RunStatus::capacity_exceeded;
    else if (halted_) result.status = RunStatus::halted;
  }
  return result;
}

void Engine::run_groups(RunResult& result) {
  const int groups = static_cast<int>(rules_->groups.size());
  for (int group = 0; group < groups && !halted_; ++group) {
    if (options_.direct_groups && plan_->direct_groups[group].direct) {
      if (!run_direct(group, result)) return;
      continue;
    }
    for (;;) {
      const int next = agenda_.next(group);
      if (next < 0) break;
      if (result.firings >= options_.max_firings_per_run) {  // only a firing left undone hits the cap
        result.status = RunStatus::firing_cap;
        return;
      }
      if (deadline_expired_ && deadline_expired_(deadline_context_)) {  // the host's clock says time is up
        result.status = RunStatus::deadline;
        return;
      }
      const Activation activation = agenda_.take(next);
      fire(activation.rule, activation.facts.data(), activation.fact_count);
      ++result.firings;
      settle();
      if (halted_) break;
    }
  }
}

}  // namespace kbc
