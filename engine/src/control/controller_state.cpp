// The controller's state apart from its description: clone() and checkpoints (controller.hpp, state_io.hpp).
// visit_state() names every member that step() changes; what create() derives from the rule base (the slots,
// the guarded parameters) is made again by create() and not written.
#include "kbc/control/controller.hpp"

#include <algorithm>

#include "kbc/rules/state_io.hpp"

namespace kbc {

std::unique_ptr<Controller> Controller::clone() const { return clone({}); }

std::unique_ptr<Controller> Controller::clone(std::vector<std::pair<std::string, HostFunction>> functions) const {
  std::unique_ptr<Controller> copy(new Controller(*this));
  if (!copy->predictor_state_.state) return nullptr;
  copy->stepping_ = false;  // a clone made by a host function during a step is not itself stepping
  for (auto& [name, function] : functions) {
    auto bound = std::find_if(copy->functions_.begin(), copy->functions_.end(),
                              [&name = name](const auto& f) { return f.first == name; });
    if (bound == copy->functions_.end()) return nullptr;
    bound->second = std::move(function);
  }
  Diagnostics ignored;  // the same functions bound the same way: the original's bindings succeeded
  copy->bind_functions(copy->engine_, ignored);  // predict and the guarded host functions now call the copy
  copy->arm_deadline(copy->engine_);
  return copy;
}

void Controller::save_state(StateWriter& out) const {
  if (!const_cast<Controller*>(this)->visit_state(out))
    out.fail("the predictor '" + predictor_->name() + "' cannot save its state");
}

bool Controller::load_state(StateReader& in) {
  if (stepping_) {
    in.fail("load_state during a step (from a host function): a state is loaded between two steps only");
    return false;
  }
  if (!visit_state(in)) {
    in.fail("the predictor's state does not fit the predictor '" + predictor_->name() + "'");
    return false;
  }
  // Every fact the controller binds must be one of the engine's live facts of its template.
  auto fits = [&](const std::vector<FactId>& facts, int tpl) {
    if (tpl < 0) return facts.empty();
    if (static_cast<int>(facts.size()) != axes_) return false;
    for (FactId f : facts)
      if (!engine_.memory().alive(f) || engine_.memory().template_of(f) != tpl) return false;
    return true;
  };
  if (!fits(sample_facts_, slots_.sample_template) || !fits(answer_facts_, slots_.answer_template) ||
      !fits(learned_facts_, slots_.learned_template) || !fits(monitor_facts_, slots_.monitor.tpl))
    in.fail("the controller's facts do not fit its rule base");
  return in.ok();
}

// The per-axis vectors keep their sizes (axes, or axes × ahead_ring); false when the predictor's state could
// not be saved or loaded.
template <class Archive>
bool Controller::visit_state(Archive& a) {
  std::uint64_t axes = static_cast<std::uint64_t>(axes_);
  a.field(axes);
  // The predictor's configuration (Predictor::configuration()) as a hash: a state of a predictor with other
  // options (another horizon, iteration, forgetting) would load and then step otherwise.
  std::uint64_t predictor = fnv1a(predictor_->configuration());
  const std::uint64_t predictor_here = predictor;
  a.field(predictor);
  if constexpr (Archive::reading) {
    a.expect(axes, static_cast<std::size_t>(axes_), "the controller's axes");
    if (a.ok() && predictor != predictor_here)
      a.fail("the state is of a predictor configured otherwise than '" + predictor_->configuration() + "'");
    if (!a.ok()) return true;
    if (!engine_.load_state(a)) return true;
  } else {
    engine_.save_state(a);
  }
  a.field(sample_facts_);
  a.field(answer_facts_);
  a.field(learned_facts_);
  a.field(monitor_facts_);
  a.field(predictions_);
  a.field(last_predictions_);
  const std::size_t n = static_cast<std::size_t>(axes_);
  auto per_axis = [&](auto& values, std::size_t size) {
    a.field(values);
    if constexpr (Archive::reading) a.expect(values.size(), size, "a per-axis value of the controller");
  };
  per_axis(desired_, n);
  per_axis(applied_, n);
  per_axis(outputs_, n);
  per_axis(expected_, n);
  per_axis(ready_, n);
  per_axis(reports_, n);
  per_axis(observed_, n);
  per_axis(predictor_fault_, n);
  per_axis(predicted_ahead_, n * ahead_ring);
  per_axis(prior_augments_, n);
  per_axis(prior_changes_, n);
  per_axis(reversals_, n);
  per_axis(binding_lost_, n);
  a.field(host_failures_);
  a.field(deadline_);
  a.field(last_run_);
  a.field(first_sample_);
  per_axis(parameters_before_, settable_parameters_.size());
  a.field(rejected_writes_before_);
  if (!a.ok()) return true;  // the archive says what went wrong
  if constexpr (Archive::reading) return predictor_state_.state->load(a);
  else return predictor_state_.state->save(a);
}

template bool Controller::visit_state(StateWriter&);
template bool Controller::visit_state(StateReader&);

}  // namespace kbc
