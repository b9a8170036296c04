// What the controller checks after the rules ran, each sample, so that rules cannot corrupt the loop
// silently: that the facts it binds are still there, and that the parameters the rules set still
// satisfy their ranges and the rule base's `require:` checks (the premises `kbc validate` certified).
// Found once per rule base by prepare_guards(); the per-sample part allocates nothing and reads only
// the parameters a rule can set and the requirements that read them.
#include "kbc/control/controller.hpp"

namespace kbc {

void Controller::prepare_guards() {
  const RuleBase& rules = engine_.rules();
  std::vector<char> settable(rules.parameters.size(), 0);
  for (const Rule& r : rules.rules)
    for (const Action& a : r.actions)
      if (a.kind == ActionKind::set_parameter) settable[static_cast<std::size_t>(a.parameter)] = 1;
  settable_parameters_.clear();
  for (std::size_t p = 0; p < settable.size(); ++p)
    if (settable[p]) settable_parameters_.push_back(static_cast<int>(p));
  guarded_requirements_.clear();
  for (std::size_t r = 0; r < rules.requirements.size(); ++r)
    for (int p : rules.requirements[r].check.parameters_used)
      if (settable[static_cast<std::size_t>(p)]) {
        guarded_requirements_.push_back(static_cast<int>(r));
        break;
      }
  parameters_before_.assign(settable_parameters_.size(), 0.0);
  binding_lost_.assign(static_cast<std::size_t>(axes_), 0);
}

void Controller::remember_parameters() {
  for (std::size_t i = 0; i < settable_parameters_.size(); ++i)
    parameters_before_[i] = engine_.parameter(settable_parameters_[i]);
  rejected_writes_before_ = engine_.rejected_parameter_writes();
}

// False when, since remember_parameters(), a rule's write fell outside a parameter's range (the engine
// refused it) or a parameter changed so that its range or a requirement no longer holds.
bool Controller::parameters_hold() const {
  if (engine_.rejected_parameter_writes() != rejected_writes_before_) return false;
  bool changed = false;
  for (std::size_t i = 0; i < settable_parameters_.size(); ++i) {
    const int p = settable_parameters_[i];
    const double value = engine_.parameter(p);
    if (value == parameters_before_[i]) continue;
    changed = true;
    if (!engine_.rules().parameters[static_cast<std::size_t>(p)].admits(value)) return false;
  }
  if (!changed) return true;
  EvalContext context;
  context.parameters = engine_.parameters().data();
  for (int r : guarded_requirements_)  // as RuleBase::check_parameters decides when the file loads
    if (evaluate(engine_.rules().requirements[static_cast<std::size_t>(r)].check, context) == 0.0) return false;
  return true;
}

// Every parameter a rule can set back at its value when the sample began: the last values that held.
void Controller::restore_parameters() {
  for (std::size_t i = 0; i < settable_parameters_.size(); ++i)
    engine_.set_parameter(settable_parameters_[i], parameters_before_[i]);
}

bool Controller::bound_facts_live(int axis) const {
  const WorkingMemory& memory = engine_.memory();
  auto live = [&](FactId fact, int axis_slot) { return memory.alive(fact) && engine_.slot(fact, axis_slot) == axis; };
  return live(sample_facts_[axis], slots_.sample_axis) && live(answer_facts_[axis], slots_.answer_axis) &&
         (slots_.learned_template < 0 || live(learned_facts_[axis], slots_.learned_axis)) &&
         (slots_.monitor.tpl < 0 || live(monitor_facts_[axis], slots_.monitor.axis));
}

// A fresh fact, at the template's defaults, for each bound fact of `axis` that is gone; one whose
// template is full stays gone, and the axis stays at fault, until there is room.
void Controller::reassert_bound_facts(int axis) {
  auto renew = [&](FactId& fact, int template_index, int axis_slot) {
    if (engine_.memory().alive(fact) && engine_.slot(fact, axis_slot) == axis) return;
    const FactId fresh = engine_.assert_fact(template_index);
    if (fresh == no_fact) return;
    engine_.set_slot(fresh, axis_slot, axis);
    fact = fresh;
  };
  renew(sample_facts_[axis], slots_.sample_template, slots_.sample_axis);
  renew(answer_facts_[axis], slots_.answer_template, slots_.answer_axis);
  if (slots_.learned_template >= 0) renew(learned_facts_[axis], slots_.learned_template, slots_.learned_axis);
  if (slots_.monitor.tpl >= 0) renew(monitor_facts_[axis], slots_.monitor.tpl, slots_.monitor.axis);
}

}  // namespace kbc
