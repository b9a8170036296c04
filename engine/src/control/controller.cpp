// One sample's data flow: observe, write facts, run the groups, read the augments.
#include "kbc/control/controller.hpp"

#include <cmath>

#include "yaml/yaml_reader.hpp"  // did_you_mean

namespace kbc {

const char* to_string(StepStatus status) {
  switch (status) {
    case StepStatus::ok: return "ok";
    case StepStatus::passthrough: return "passthrough";
    case StepStatus::firing_cap: return "firing_cap";
    case StepStatus::fault: return "fault";
  }
  return "unknown";
}

const char* to_string(Fault fault) {
  switch (fault) {
    case Fault::none: return "";
    case Fault::measurement: return "measurement";
    case Fault::predictor: return "predictor";
    case Fault::host_function: return "host_function";
    case Fault::runaway: return "runaway";
    case Fault::deadline: return "deadline";
    case Fault::engine_capacity: return "engine_capacity";
    case Fault::retracted_binding: return "retracted_binding";
    case Fault::parameter_premise: return "parameter_premise";
  }
  return "unknown";
}

namespace {
// Resolves `controller.<key>` to a template (kind "template") or one of its slots.
class BindingResolver {
 public:
  BindingResolver(const RuleBase& rules, Diagnostics& diagnostics) : rules_(rules), diagnostics_(diagnostics) {}
  int template_of(const char* key) {
    const Binding* b = rules_.find_binding(key);
    if (!b) {
      diagnostics_.error({rules_.source_file, 1, 1}, std::string("the rule base has no 'controller.") + key +
                                                         "' entry, which the knowledge-based controller needs");
      return -1;
    }
    auto t = rules_.find_template(b->value);
    if (!t)
      diagnostics_.error(b->where, std::string("controller.") + key + ": unknown template '" + b->value + "'" +
                                       yaml::did_you_mean(b->value, yaml::names_of(rules_.templates)));
    return t.value_or(-1);
  }
  // A slot of `tpl`: named by the binding `key` if present, else `fallback` (when not optional).
  int slot(int tpl, const char* key, const char* fallback, bool required) {
    if (tpl < 0) return -1;
    const Binding* b = rules_.find_binding(key);
    const std::string name = b ? b->value : std::string(fallback ? fallback : "");
    if (name.empty()) return -1;
    auto s = rules_.templates[tpl].slot(name);
    if (!s && (required || b)) {
      diagnostics_.error(b ? b->where : rules_.templates[tpl].where,
                         "template '" + rules_.templates[tpl].name + "' needs a slot '" + name + "' (controller." +
                             key + ")" + yaml::did_you_mean(name, rules_.templates[tpl].slots));
    }
    return s.value_or(-1);
  }

 private:
  const RuleBase& rules_;
  Diagnostics& diagnostics_;
};
}  // namespace

std::optional<Controller::Slots> Controller::resolve(const RuleBase& rules, Diagnostics& diagnostics) {
  Diagnostics local;
  Slots s;
  BindingResolver bind(rules, local);
  s.sample_template = bind.template_of("sample");
  s.sample_axis = bind.slot(s.sample_template, "sample_axis", "axis", true);
  s.sample_k = bind.slot(s.sample_template, "sample_k", "k", true);
  s.sample_desired = bind.slot(s.sample_template, "sample_desired", "desired", true);
  s.sample_target = bind.slot(s.sample_template, "sample_target", "target", true);
  s.answer_template = bind.template_of("answer");
  s.answer_axis = bind.slot(s.answer_template, "answer_axis", "axis", true);
  s.answer_augment = bind.slot(s.answer_template, "augment", "c", true);
  s.answer_iterations = bind.slot(s.answer_template, "iterations", nullptr, false);
  s.answer_error = bind.slot(s.answer_template, "error", nullptr, false);
  s.answer_best = bind.slot(s.answer_template, "best", nullptr, false);
  if (rules.find_binding("learned")) {
    s.learned_template = bind.template_of("learned");
    s.learned_axis = bind.slot(s.learned_template, "learned_axis", "axis", true);
  }
  if (rules.find_binding("monitor")) {
    auto& m = s.monitor;
    m.tpl = bind.template_of("monitor");
    m.axis = bind.slot(m.tpl, "monitor_axis", "axis", true);
    m.k = bind.slot(m.tpl, "monitor_k", "k", false);
    m.error = bind.slot(m.tpl, "monitor_error", "error", false);
    m.error_ms = bind.slot(m.tpl, "monitor_error_ms", "error_ms", false);
    m.servo_error = bind.slot(m.tpl, "monitor_servo_error", "servo_error", false);
    m.servo_ms = bind.slot(m.tpl, "monitor_servo_ms", "servo_ms", false);
    m.surprise = bind.slot(m.tpl, "monitor_surprise", "surprise", false);
    m.surprise_ms = bind.slot(m.tpl, "monitor_surprise_ms", "surprise_ms", false);
    m.surprise_slow_ms = bind.slot(m.tpl, "monitor_surprise_slow_ms", "surprise_slow_ms", false);
    m.gain_beyond = bind.slot(m.tpl, "monitor_gain_beyond", "gain_beyond", false);
    m.zero = bind.slot(m.tpl, "monitor_zero", "zero", false);
    m.reversals = bind.slot(m.tpl, "monitor_reversals", "reversals", false);
    m.gain = bind.slot(m.tpl, "monitor_gain", "gain", false);
    m.trusted = bind.slot(m.tpl, "monitor_trusted", "trusted", false);
    m.c = bind.slot(m.tpl, "monitor_c", "c", false);
    m.dc_ms = bind.slot(m.tpl, "monitor_dc_ms", "dc_ms", false);
    m.pass = bind.slot(m.tpl, "monitor_pass", "pass", false);
    m.direction = bind.slot(m.tpl, "monitor_direction", "direction", false);
    m.state = bind.slot(m.tpl, "monitor_state", "state", false);
  }
  const Binding* predict_binding = rules.find_binding("predict");
  s.predict_name = predict_binding ? predict_binding->value : "predict";
  if (auto f = rules.find_function(s.predict_name)) {
    if (rules.functions[*f].arity != 2)
      local.error(rules.functions[*f].where, "function '" + s.predict_name + "' must take 2 arguments (axis, augment)");
  } else if (predict_binding) {
    local.error(predict_binding->where, "controller.predict: the rule base declares no function '" + s.predict_name +
                                            "'" + yaml::did_you_mean(s.predict_name, yaml::names_of(rules.functions)));
  }
  diagnostics.append(local);
  if (local.has_errors()) return std::nullopt;
  return s;
}

// Binds predict and the host's functions into `engine`; false (with diagnostics) if one is missing.
bool Controller::bind_functions(Engine& engine, Diagnostics& diagnostics) {
  engine.bind_function(slots_.predict_name,
                       HostCall{&Controller::predict_call, this});  // the hot call: no std::function
  for (const auto& [name, function] : functions_) {
    std::string why;
    // Whatever the host's function throws stops here, inside the step, and becomes a fault.
    auto guarded = [this, f = function](const double* args, int count) {
      try {
        return f(args, count);
      } catch (...) {
        ++host_failures_;
        return std::nan("");
      }
    };
    if (!engine.bind_function(name, guarded, &why)) diagnostics.warning({engine.rules().source_file, 0, 0}, why);
  }
  std::vector<std::string> provided{slots_.predict_name};
  for (const auto& function : functions_) provided.push_back(function.first);
  for (const auto& missing : engine.unbound_functions())
    diagnostics.error(engine.rules().functions[*engine.rules().find_function(missing)].where,
                      "function '" + missing + "' is declared but the controller provides no such host function" +
                          yaml::did_you_mean(missing, provided));
  return engine.unbound_functions().empty();
}

std::unique_ptr<Controller> Controller::create(std::shared_ptr<const RuleBase> rules,
                                               std::shared_ptr<const Predictor> predictor, int axes,
                                               const std::vector<ParameterValue>& parameters,
                                               const ControllerOptions& options, Diagnostics& diagnostics) {
  Diagnostics local;
  auto slots = resolve(*rules, local);
  if (parameters.size() != rules->parameters.size())
    local.error({rules->source_file, 0, 0}, "internal: parameter values do not match the rule base");
  else rules->check_parameters(parameters, local);
  if (axes < 1 || axes > options.engine.facts_per_template)
    local.error({rules->source_file, 0, 0},
                "the controller supports 1 to " + std::to_string(options.engine.facts_per_template) + " axes");
  diagnostics.append(local);
  if (local.has_errors() || !slots) return nullptr;

  std::unique_ptr<Controller> c(new Controller(std::move(rules), std::move(predictor), axes, options, *slots));
  for (std::size_t i = 0; i < parameters.size(); ++i)
    c->engine_.set_parameter(static_cast<int>(i), parameters[i].value);
  c->prepare_guards();
  if (!c->bind_functions(c->engine_, diagnostics)) return nullptr;
  c->arm_deadline(c->engine_);
  return c;
}

bool Controller::reload(std::shared_ptr<const RuleBase> rules, Diagnostics& diagnostics) {
  if (stepping_) {
    diagnostics.error({rules ? rules->source_file : std::string(), 0, 0},
                      "reload during a step (from a host function): a rule base is replaced between two steps only");
    return false;
  }
  Diagnostics local;
  auto slots = resolve(*rules, local);
  if (!slots) {
    diagnostics.append(local);
    return false;
  }
  Engine next(rules, options_.engine);
  const RuleBase& old_rules = engine_.rules();
  // Parameters: a value the old rule base had (the scenario's, or what its rules learned) is kept
  // where the new one admits it, unless the edit changed that parameter's default; new parameters
  // start at their defaults.
  std::vector<ParameterValue> values = rules->default_parameters();
  for (std::size_t p = 0; p < rules->parameters.size(); ++p) {
    auto old = old_rules.find_parameter(rules->parameters[p].name);
    if (!old || old_rules.parameters[*old].value != rules->parameters[p].value) continue;
    if (rules->parameters[p].admits(engine_.parameter(*old))) values[p].value = engine_.parameter(*old);
  }
  if (!rules->check_parameters(values, local)) {
    diagnostics.append(local);
    return false;
  }
  for (std::size_t p = 0; p < values.size(); ++p) next.set_parameter(static_cast<int>(p), values[p].value);
  // Facts: each live fact whose template the new rule base still has (by name) moves over, with the
  // values of the slots it still has; per-axis facts keep their roles.
  std::vector<FactId> moved(engine_.memory().capacity(), no_fact);
  for (std::size_t t = 0; t < old_rules.templates.size(); ++t) {
    const Template& old_t = old_rules.templates[t];
    auto new_t = rules->find_template(old_t.name);
    if (!new_t) continue;
    for (FactId f : engine_.memory().facts_of(static_cast<int>(t))) {
      const FactId g = next.assert_fact(*new_t);
      if (g == no_fact) continue;
      for (std::size_t k = 0; k < old_t.slots.size(); ++k)
        if (auto slot = rules->templates[*new_t].slot(old_t.slots[k]))
          next.set_slot(g, *slot, engine_.slot(f, static_cast<int>(k)));
      moved[f] = g;
    }
  }
  auto per_axis = [&](const std::vector<FactId>& old_facts, int tpl, int axis_slot) {
    std::vector<FactId> out;
    for (int axis = 0; axis < axes_; ++axis) {
      FactId f = axis < static_cast<int>(old_facts.size()) ? moved[old_facts[axis]] : no_fact;
      if (f != no_fact && next.memory().template_of(f) != tpl) f = no_fact;
      if (f == no_fact) {  // a role the old rule base did not have: a fresh fact
        f = next.assert_fact(tpl);
        next.set_slot(f, axis_slot, axis);
      }
      out.push_back(f);
    }
    return out;
  };
  std::swap(slots_, *slots);  // bind_functions reads the new predict name
  if (!bind_functions(next, local)) {
    std::swap(slots_, *slots);
    diagnostics.append(local);
    return false;
  }
  auto samples = per_axis(sample_facts_, slots_.sample_template, slots_.sample_axis);
  auto answers = per_axis(answer_facts_, slots_.answer_template, slots_.answer_axis);
  std::vector<FactId> learned, monitors;
  if (slots_.learned_template >= 0) learned = per_axis(learned_facts_, slots_.learned_template, slots_.learned_axis);
  if (slots_.monitor.tpl >= 0) monitors = per_axis(monitor_facts_, slots_.monitor.tpl, slots_.monitor.axis);
  const bool tracing = engine_.trace().enabled();
  arm_deadline(next);
  if (options_.before_reload) options_.before_reload(engine_);
  engine_ = std::move(next);
  prepare_guards();
  engine_.set_tracing(tracing);
  sample_facts_ = std::move(samples);
  answer_facts_ = std::move(answers);
  learned_facts_ = std::move(learned);
  monitor_facts_ = std::move(monitors);
  diagnostics.append(local);
  return true;
}

Controller::Controller(std::shared_ptr<const RuleBase> rules, std::shared_ptr<const Predictor> predictor, int axes,
                       const ControllerOptions& options, const Slots& slots)
    : engine_(std::move(rules), options.engine),
      predictor_(std::move(predictor)),
      predictor_state_(predictor_->make_state()),
      axes_(axes),
      slots_(slots),
      functions_(options.functions),
      options_(options),
      desired_(axes, 0.0),
      applied_(axes, 0.0),
      outputs_(axes, 0.0),
      expected_(axes, 0.0),
      ready_(axes, 0),
      reports_(axes),
      output_low_(options.output_low),
      output_high_(options.output_high),
      observed_(axes, 0.0),
      predictor_fault_(axes, 0),
      prior_augments_(axes, 0.0),
      prior_changes_(axes, 0.0),
      reversals_(axes, 0) {
  predicted_ahead_.assign(static_cast<std::size_t>(axes) * ahead_ring, std::nan(""));
  for (int axis = 0; axis < axes; ++axis) {
    const FactId sample = engine_.assert_fact(slots_.sample_template);
    engine_.set_slot(sample, slots_.sample_axis, axis);
    sample_facts_.push_back(sample);
    const FactId answer = engine_.assert_fact(slots_.answer_template);
    engine_.set_slot(answer, slots_.answer_axis, axis);
    answer_facts_.push_back(answer);
    if (slots_.learned_template >= 0) {
      const FactId learned = engine_.assert_fact(slots_.learned_template);
      engine_.set_slot(learned, slots_.learned_axis, axis);
      learned_facts_.push_back(learned);
    }
    if (slots_.monitor.tpl >= 0) {
      const FactId monitor = engine_.assert_fact(slots_.monitor.tpl);
      engine_.set_slot(monitor, slots_.monitor.axis, axis);
      monitor_facts_.push_back(monitor);
    }
  }
}

double Controller::predict(const double* args, int count) noexcept {
  if (count != 2) return std::nan("");
  const double axis_value = args[0];
  if (!(axis_value >= 0 && axis_value < axes_)) return std::nan("");
  const int axis = static_cast<int>(axis_value);  // in range, so the conversion is exact for a whole number
  if (axis != axis_value) return std::nan("");
  ++predictions_;
  const double predicted = predictor_->predict(*predictor_state_, axis, desired_[axis] + direction(axis) * args[1]);
  if (!std::isfinite(predicted)) predictor_fault_[axis] = 1;
  return predicted;
}

double Controller::predict_call(void* self, const double* args, int count) {
  return static_cast<Controller*>(self)->predict(args, count);
}

bool Controller::deadline_passed(void* self) {
  auto* c = static_cast<Controller*>(self);
  return c->options_.clock() > c->deadline_;
}

void Controller::arm_deadline(Engine& engine) {
  if (options_.clock && options_.time_budget > 0) engine.set_deadline_check(&Controller::deadline_passed, this);
}

// -1 when the supervision rules turned this axis's search around (the loop's gain is negative), else 1.
double Controller::direction(int axis) const {
  if (slots_.monitor.direction < 0) return 1.0;
  return engine_.slot(monitor_facts_[axis], slots_.monitor.direction) < 0 ? -1.0 : 1.0;
}

// What the supervision rules read of the loop, written before they run. Mean squares are exponentially
// weighted over about 1 / (1 − monitor_weight) samples; a value that cannot be measured this sample
// (a bad measurement, an estimate the predictor cannot make) leaves its slots as they were.
void Controller::write_monitor(int axis, long k) {
  const Slots::Monitor& m = slots_.monitor;
  if (m.tpl < 0) return;
  const FactId f = monitor_facts_[axis];
  auto put = [&](int slot, double v) {
    if (slot >= 0 && std::isfinite(v)) engine_.set_slot(f, slot, v);
  };
  auto mean_square = [&](int slot, double v, double weight = monitor_weight) {
    if (slot >= 0 && std::isfinite(v)) engine_.set_slot(f, slot, weight * engine_.slot(f, slot) + (1 - weight) * v * v);
  };
  const double x = observed_[axis], xd = desired_[axis];
  put(m.k, static_cast<double>(k));
  put(m.trusted, ready_[axis] ? 1.0 : 0.0);
  put(m.error, x - xd);
  mean_square(m.error_ms, x - xd);
  const double servo = predictor_->servo_alone(*predictor_state_, axis);
  reports_[axis].servo_alone = servo;
  put(m.servo_error, servo - xd);
  mean_square(m.servo_ms, servo - xd);
  const double surprise =
      x - predicted_ahead_[static_cast<std::size_t>(axis) * ahead_ring + static_cast<std::size_t>(k % ahead_ring)];
  put(m.surprise, surprise);
  mean_square(m.surprise_ms, surprise);
  mean_square(m.surprise_slow_ms, surprise, monitor_slow_weight);
  if (m.gain >= 0) {
    reports_[axis].gain = predictor_->sensitivity(*predictor_state_, axis);
    put(m.gain, reports_[axis].gain);
  }
  if (m.gain_beyond >= 0) put(m.gain_beyond, predictor_->sensitivity_beyond(*predictor_state_, axis));
  if (m.zero >= 0) put(m.zero, predictor_->zero_radius(*predictor_state_, axis));
  const double c = reports_[axis].augment, change = c - prior_augments_[axis];
  put(m.c, c);
  mean_square(m.dc_ms, change);
  // Chatter: each change of c turns back the last one and is larger than it.
  const bool reversed = change * prior_changes_[axis] < 0 && std::fabs(change) > std::fabs(prior_changes_[axis]);
  reversals_[axis] = reversed ? reversals_[axis] + 1 : 0;
  put(m.reversals, reversals_[axis]);
  prior_changes_[axis] = change;
  prior_augments_[axis] = c;
}

bool Controller::measurement_ok(double value) const {
  return std::isfinite(value) && value >= output_low_ && value <= output_high_;
}

StepStatus Controller::step(const SampleInput& input, double* references) noexcept {
  struct Stepping {  // reload() and load_state() refuse while it is set: a host function must not swap the engine
    bool& on;
    explicit Stepping(bool& flag) : on(flag) { on = true; }
    ~Stepping() { on = false; }
  } stepping(stepping_);
  for (int axis = 0; axis < axes_; ++axis) {
    desired_[axis] = input.desired[axis];
    outputs_[axis] = input.outputs[axis];
    observed_[axis] = measurement_ok(input.outputs[axis]) ? input.outputs[axis] : std::nan("");  // teaches nothing
    predictor_fault_[axis] = 0;
  }
  predictor_->observe(*predictor_state_, observed_.data(), first_sample_ ? observed_.data() : applied_.data());
  first_sample_ = false;
  for (int axis = 0; axis < axes_; ++axis) expected_[axis] = input.desired[axis] + reports_[axis].augment;
  predictor_->expect(*predictor_state_, expected_.data());
  predictor_->expect_outputs(*predictor_state_, input.target);
  predictor_->begin_sample(*predictor_state_, input.desired);
  for (int axis = 0; axis < axes_; ++axis) {
    ready_[axis] = predictor_->ready(*predictor_state_, axis) && std::isfinite(input.desired[axis]) &&
                   std::isfinite(input.target[axis]) && !std::isnan(observed_[axis]);
    if (!ready_[axis]) continue;  // its facts stay untouched: the rules see no new sample on this axis
    const FactId sample = sample_facts_[axis];
    engine_.set_slot(sample, slots_.sample_desired, input.desired[axis]);
    engine_.set_slot(sample, slots_.sample_target, input.target[axis]);
    engine_.set_slot(sample, slots_.sample_k, static_cast<double>(input.k));
  }
  for (int axis = 0; axis < axes_; ++axis) write_monitor(axis, input.k);
  predictions_ = 0;
  const int host_failures_before = host_failures_;
  remember_parameters();
  if (options_.clock && options_.time_budget > 0) deadline_ = options_.clock() + options_.time_budget;
  last_run_ = engine_.run();
  last_predictions_ = predictions_;
  // What the rules did to the loop's premises: a parameter outside them is undone, the sample passed through.
  const bool premises_broken = !parameters_hold();
  if (premises_broken) restore_parameters();
  for (int axis = 0; axis < axes_; ++axis) binding_lost_[axis] = !bound_facts_live(axis);
  StepStatus status = StepStatus::ok;
  const bool host_failed = host_failures_ != host_failures_before;
  if (last_run_.status == RunStatus::capacity_exceeded || host_failed || premises_broken) status = StepStatus::fault;
  else if (last_run_.status == RunStatus::firing_cap || last_run_.status == RunStatus::deadline)
    status = StepStatus::firing_cap;
  for (int axis = 0; axis < axes_; ++axis) {
    AxisReport& report = reports_[axis];
    const FactId answer = answer_facts_[axis];
    const int augment_slot =
        status == StepStatus::firing_cap && slots_.answer_best >= 0 ? slots_.answer_best : slots_.answer_augment;
    const double augment = direction(axis) * engine_.slot(answer, augment_slot);
    report.iterations = slots_.answer_iterations >= 0 && ready_[axis]
                            ? static_cast<int>(engine_.slot(answer, slots_.answer_iterations))
                            : 0;
    report.predicted_error = slots_.answer_error >= 0 ? engine_.slot(answer, slots_.answer_error) : 0.0;
    report.fault = Fault::none;
    if (binding_lost_[axis]) report.fault = Fault::retracted_binding;  // what it read is not this sample's answer
    else if (std::isnan(observed_[axis])) report.fault = Fault::measurement;
    else if (host_failed) report.fault = Fault::host_function;
    else if (last_run_.status == RunStatus::capacity_exceeded) report.fault = Fault::engine_capacity;
    else if (premises_broken) report.fault = Fault::parameter_premise;
    else if (ready_[axis] && (predictor_fault_[axis] || !std::isfinite(augment))) report.fault = Fault::predictor;
    else if (last_run_.status == RunStatus::firing_cap) report.fault = Fault::runaway;
    else if (last_run_.status == RunStatus::deadline) report.fault = Fault::deadline;
    const Slots::Monitor& m = slots_.monitor;
    report.supervision = m.state >= 0 ? static_cast<int>(engine_.slot(monitor_facts_[axis], m.state)) : 0;
    report.supervised =
        m.pass >= 0 && ready_[axis] && report.fault == Fault::none && engine_.slot(monitor_facts_[axis], m.pass) > 0.5;
    report.passed_through =
        !ready_[axis] || report.supervised ||
        (report.fault != Fault::none && report.fault != Fault::runaway && report.fault != Fault::deadline);
    report.augment = report.passed_through ? 0.0 : augment;
    report.reference = input.desired[axis] + report.augment;
    // Asked of the predictor itself, not taken from the rules' e: reports check eq. (10) with it.
    report.predicted_output =
        report.passed_through ? std::nan("") : predictor_->predict(*predictor_state_, axis, report.reference);
    if (m.tpl >= 0) {  // what this sample's reference should give d samples on, for the surprise then
      const double ahead = !ready_[axis]           ? std::nan("")
                           : report.passed_through ? predictor_->predict(*predictor_state_, axis, report.reference)
                                                   : report.predicted_output;
      predicted_ahead_[static_cast<std::size_t>(axis) * ahead_ring +
                       static_cast<std::size_t>((input.k + predictor_->horizon()) % ahead_ring)] = ahead;
    }
    if (report.passed_through && status == StepStatus::ok) status = StepStatus::passthrough;
    references[axis] = report.reference;
    applied_[axis] = report.reference;
  }
  for (int axis = 0; axis < axes_; ++axis)  // after every axis read its answer: a fresh fact may reuse a gone one's id
    if (binding_lost_[axis]) reassert_bound_facts(axis);
  return status;
}

}  // namespace kbc
