// The knowledge-based controller: once per sampling interval it writes the sample's facts into the
// rule engine's working memory, runs the rule groups, and reads back the augment c of each axis,
// giving the reference Xr(k) = Xd(k) + c (Section II.B, Fig. 2). It is the engine's client: the
// rule base says, under `controller:`, which templates and slots carry its inputs and outputs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kbc/control/predictor.hpp"
#include "kbc/rules/engine.hpp"

namespace kbc {

// What the host measured and wants at sample k. Each pointer addresses `axes` values, read during
// step() only; d is the predictor's horizon().
struct SampleInput {
  long k = 0;
  const double* outputs = nullptr;  // X(k), per axis
  const double* desired = nullptr;  // Xd(k)
  const double* target = nullptr;   // Xd(k+d)
};

enum class StepStatus {
  ok,           // every axis searched
  passthrough,  // some axis passed Xd through (predictor not trusted yet, or a fault)
  firing_cap,   // the engine hit its firing cap or the time budget; the best augment so far was used
  fault,  // the engine failed (capacity, a host function, a rule broke a parameter's premise); every axis passed Xd
          // through
};
const char* to_string(StepStatus status);

// Why an axis fell back to passing Xd through (the servo as it was) this sample.
enum class Fault {
  none,
  measurement,      // X(k) was NaN, infinite or outside ControllerOptions::output_range
  predictor,        // the predictor returned NaN or infinity for this axis
  host_function,    // a host function (other than predict) threw; every axis falls back
  runaway,          // the rules hit the firing cap: the best augment so far was used (not a pass-through)
  deadline,         // the sample's time budget ran out: the best augment so far was used (not a pass-through)
  engine_capacity,  // the agenda or fact capacity overflowed; every axis falls back
  // A fact the controller binds (controller.sample, answer or learned) of this axis was gone after the
  // run (retracted by the host; the loader refuses a rule that retracts one). It is asserted afresh
  // for the next sample.
  retracted_binding,
  // The rules set a parameter outside its range (the write was refused) or broke a `require:` check;
  // every axis falls back, and the parameters the rules can set get back the values the sample began with.
  parameter_premise,
};
const char* to_string(Fault fault);

struct AxisReport {
  double reference = 0.0;
  double augment = 0.0;
  double predicted_error = 0.0;   // e at the chosen augment, when the rule base binds `error`
  double predicted_output = 0.0;  // the predictor's X̂(k+d | k) at the chosen reference (NaN if passed through)
  int iterations = 0;
  bool passed_through = true;
  Fault fault = Fault::none;
  // With a `controller.monitor` template: the supervision rules' `state` slot (0 engaged; the rule
  // base says what other values mean), and whether they passed Xd through this sample.
  int supervision = 0;
  bool supervised = false;
  double servo_alone = 0.0;     // the predictor's estimate of X(k) under the servo alone (NaN: unknown)
  double reading_offset = 0.0;  // the offset the predictor takes out of the reading (its bias gate's), 0: none
  double gain = std::numeric_limits<double>::quiet_NaN();  // dX̂/dXr this sample, when the monitor binds `gain`
};

struct ControllerOptions {
  EngineOptions engine;
  // Host functions the rule base declares besides `predict` (e.g. `ask_operator`), by name. The
  // controller catches what they throw: the sample then falls back to Xd (Fault::host_function).
  std::vector<std::pair<std::string, HostFunction>> functions;
  // A measurement outside [low, high] is treated as missing (Fault::measurement).
  double output_low = -1e300, output_high = 1e300;
  // Optional wall-clock budget per sample, read from the host's clock (seconds, any epoch): past it
  // the search stops where it is and the best augment so far is used, as on a timeout. The clock is
  // read before each rule firing, so it must be cheap and must not block or throw.
  std::function<double()> clock;
  double time_budget = 0;  // seconds; 0: no time budget (the firing budget still applies)
  // Called by reload() once it has accepted a new rule base, with the engine about to be replaced:
  // the last look at what that engine counted (its firing counts per rule, e.g.). Never from step().
  std::function<void(const Engine& outgoing)> before_reload;
};

// Use (tests/host/main.cpp is a complete host):
//   auto rules = RuleBase::load_file("paper.yaml", diagnostics);             // nullptr + diagnostics on error
//   auto parameters = rules->default_parameters();                           // then set by find_parameter()
//   ControllerOptions options; options.functions.emplace_back("ask_operator", f);
//   auto c = Controller::create(rules, predictor, axes, parameters, options, diagnostics);
//   every sample: c->step({k, X, Xd, Xd_ahead}, Xr); then c->report(axis), c->engine().trace().
// Everything is allocated by create(); step() never allocates, locks, logs or throws. A controller is
// used by one thread at a time; several controllers may share one rule base and one predictor.
// To change the rule base between two samples, reload() it (what carries over: rules/README.md, "Editing
// a rule base while it runs").
class Controller {
 public:
  // Builds a controller for `axes` axes; nullptr with diagnostics when the rule base's `controller:`
  // bindings do not fit its templates, a parameter value is out of range, or a host function the rule
  // base declares is not in `options.functions`. `parameters` has one value per rule-base parameter.
  static std::unique_ptr<Controller> create(std::shared_ptr<const RuleBase> rules,
                                            std::shared_ptr<const Predictor> predictor, int axes,
                                            const std::vector<ParameterValue>& parameters,
                                            const ControllerOptions& options, Diagnostics& diagnostics);

  // One sampling interval: writes Xr(k) for every axis into `references`. Never allocates or throws.
  // An axis it cannot search (the predictor not ready yet, a fault) gets Xr = Xd: the servo as without
  // kbc. The status and report(axis).passed_through say so.
  StepStatus step(const SampleInput& input, double* references) noexcept;

  // Replaces the rule base between two steps (live reload; the behaviour: rules/README.md, "Editing a
  // rule base while it runs"). On any problem returns false with diagnostics, the old one kept untouched.
  bool reload(std::shared_ptr<const RuleBase> rules, Diagnostics& diagnostics);

  // A second controller in this one's state, between two steps: the same rule base, plan, predictor and
  // options (shared, immutable), its own engine state, predictor state and reports; its host functions and
  // deadline check call the copy. Stepped on the same inputs, both give the same references bit for bit.
  // Null when the predictor cannot copy its state (PredictorState::clone). An oracle's copy tracks the same
  // true subsystem state until its host gives it its own (OracleState::track). Allocates: never in a step.
  std::unique_ptr<Controller> clone() const;
  // The same, with some of the host's functions (ControllerOptions::functions) replaced in the copy, by name:
  // for a host whose functions call an object of its own, which gives the copy its own (the Python module's
  // controller does). Null also when a name is not one of the controller's host functions.
  std::unique_ptr<Controller> clone(std::vector<std::pair<std::string, HostFunction>> functions) const;
  // All that changes, as bytes (kbc/rules/state_io.hpp), for a checkpoint between two steps: the engine's
  // state, the predictor's and the controller's own (its facts, the monitor's statistics, the reports).
  // save_state() fails (out.error()) when the predictor cannot save its state. load_state() reads it into a
  // controller created with the same rule base, predictor, axes and options; false (in.error() says why)
  // when it does not fit, and the controller must then be thrown away.
  void save_state(StateWriter& out) const;
  bool load_state(StateReader& in);

  int axes() const { return axes_; }
  bool stepping() const { return stepping_; }  // inside step(): true while host functions run
  const AxisReport& report(int axis) const { return reports_[axis]; }
  const Engine& engine() const { return engine_; }
  Engine& engine() { return engine_; }
  const PredictorState& predictor_state() const { return *predictor_state_; }
  PredictorState& predictor_state() { return *predictor_state_; }
  int last_firings() const { return last_run_.firings; }
  int last_predictions() const { return last_predictions_; }     // predict() calls in the last step
  double last_output(int axis) const { return outputs_[axis]; }  // X(k) of the last step
  // The per-axis facts of the rule base's `controller.learned` template (what the rules learn), or
  // an empty list when it declares none.
  const std::vector<FactId>& learned_facts() const { return learned_facts_; }
  int learned_template() const { return slots_.learned_template; }
  RunStatus last_run_status() const { return last_run_.status; }

 private:
  struct Slots {
    int sample_template = -1, sample_axis = -1, sample_k = -1, sample_desired = -1, sample_target = -1;
    int answer_template = -1, answer_axis = -1, answer_augment = -1, answer_iterations = -1, answer_error = -1,
        answer_best = -1;
    int learned_template = -1, learned_axis = -1;
    // The supervision level: a per-axis fact the controller writes before the rules run (what it
    // measured of the loop) and reads after (whether to pass Xd through, the search's direction).
    struct Monitor {
      int tpl = -1, axis = -1, k = -1, error = -1, error_ms = -1, servo_error = -1, servo_ms = -1, surprise = -1,
          surprise_ms = -1, surprise_slow_ms = -1, gain = -1, gain_beyond = -1, zero = -1, reversals = -1, trusted = -1,
          c = -1, dc_ms = -1, bound_ms = -1, pass = -1, direction = -1, state = -1;
    } monitor;
    std::string predict_name = "predict";
  };
  static std::optional<Slots> resolve(const RuleBase& rules, Diagnostics& diagnostics);
  bool bind_functions(Engine& engine, Diagnostics& diagnostics);
  Controller(std::shared_ptr<const RuleBase> rules, std::shared_ptr<const Predictor> predictor, int axes,
             const ControllerOptions& options, const Slots& slots);
  Controller(const Controller&) = default;  // clone(): then the functions bound again
  Controller& operator=(const Controller&) = delete;
  template <class Archive>
  bool visit_state(Archive& archive);  // controller_state.cpp
  double predict(const double* args, int count) noexcept;
  static double predict_call(void* self, const double* args, int count);  // predict() as a HostCall
  bool measurement_ok(double value) const;
  void write_monitor(int axis, long k);
  double direction(int axis) const;
  static bool deadline_passed(void* self);
  void arm_deadline(Engine& engine);
  // The guards of the loop's premises (controller_guards.cpp): which parameters the rules can set and
  // which requirements read them, found once per rule base; each sample, whether the bound facts are
  // still there and the parameters' premises still hold, and the way back when not.
  void prepare_guards();
  void remember_parameters();
  bool parameters_hold() const;
  void restore_parameters();
  bool bound_facts_live(int axis) const;
  void reassert_bound_facts(int axis);

  Engine engine_;
  std::shared_ptr<const Predictor> predictor_;
  // The predictor's state; a copy of the controller copies it with PredictorState::clone() (null where it cannot).
  struct ClonedState {
    std::unique_ptr<PredictorState> state;
    ClonedState(std::unique_ptr<PredictorState> s) : state(std::move(s)) {}
    ClonedState(const ClonedState& other) : state(other.state ? other.state->clone() : nullptr) {}
    ClonedState& operator=(const ClonedState&) = delete;
    PredictorState& operator*() const { return *state; }
  } predictor_state_;
  int axes_;
  bool stepping_ = false;  // inside step() (reload and load_state refuse then)
  Slots slots_;
  std::vector<std::pair<std::string, HostFunction>> functions_;
  ControllerOptions options_;
  std::vector<FactId> sample_facts_, answer_facts_, learned_facts_, monitor_facts_;
  int predictions_ = 0, last_predictions_ = 0;
  std::vector<double> desired_, applied_, outputs_, expected_;
  std::vector<char> ready_;
  std::vector<AxisReport> reports_;
  double output_low_, output_high_;
  std::vector<double> observed_;                 // X(k) as the predictor sees it: NaN where the measurement is bad
  std::vector<char> predictor_fault_;            // the predictor failed on this axis during this sample
  static constexpr std::size_t ahead_ring = 16;  // > the longest horizon
  static constexpr double monitor_weight = 0.95;
  static constexpr double monitor_slow_weight = 0.995;
  std::vector<double> predicted_ahead_;  // per axis, a ring of X̂(k) predicted d samples before k
  std::vector<double> prior_augments_;   // c(k−2) per axis, for the monitor's dc_ms
  std::vector<double> prior_changes_;    // c(k−2) − c(k−3) per axis
  std::vector<int> reversals_;           // per axis: changes of c in a row that reversed the last and outgrew it
  int host_failures_ = 0;
  double deadline_ = 0;
  RunResult last_run_;
  bool first_sample_ = true;
  std::vector<int> settable_parameters_;   // set by some rule's action
  std::vector<int> guarded_requirements_;  // the requirements that read one of them
  std::vector<double> parameters_before_;  // settable_parameters_' values when the sample began
  std::uint64_t rejected_writes_before_ = 0;
  std::vector<char> binding_lost_;  // per axis: a fact it binds was gone after the run
};

}  // namespace kbc
