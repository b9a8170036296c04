// The scenario loop (see runner.hpp).
#include "kbc/sim/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <stdexcept>
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/recovery.hpp"

namespace kbc::sim {

double mean_square_error(const Series<double>& output, const Series<double>& desired, std::size_t first, long end) {
  std::size_t n = std::min(output.size(), desired.size());
  if (end >= 0) n = std::min(n, static_cast<std::size_t>(end));
  if (n <= first) return 0.0;
  double sum = 0.0;
  for (std::size_t k = first; k < n; ++k) sum += (output[k] - desired[k]) * (output[k] - desired[k]);
  return sum / static_cast<double>(n - first);
}

void check_error_bound(RunReport& report, int horizon, double eps) {
  for (AxisSeries& s : report.axes) {
    AxisSeries::ErrorBound b;
    long held = 0, held_converged = 0;
    double sum_p = 0, sum_t = 0;
    for (long k = 0; k + horizon <= report.steps; ++k) {
      if (s.passed_through[k] || std::isnan(s.predicted_output[k]) || std::isnan(s.output[k + horizon])) continue;
      const long at = k + horizon;
      const double predicted = s.predicted_output[k];  // X̂ᶠ(k+d | k)
      const double ep = s.output[at] - predicted, et = s.output[at] - s.desired[at];
      const double violation = std::max(std::fabs(et) - (std::fabs(ep) + eps), (std::fabs(ep) - eps) - std::fabs(et));
      const bool converged = std::fabs(predicted - s.desired[at]) <= eps;
      const bool ok = violation <= 1e-9 * std::max(1.0, std::fabs(s.desired[at]));
      held += ok;
      b.converged += converged;
      held_converged += ok && converged;
      b.worst_violation = std::max(b.worst_violation, std::max(0.0, violation));
      sum_p += ep * ep;
      sum_t += et * et;
      ++b.samples;
    }
    if (b.samples > 0) {
      b.held_fraction = static_cast<double>(held) / static_cast<double>(b.samples);
      b.held_fraction_converged =
          b.converged ? static_cast<double>(held_converged) / static_cast<double>(b.converged) : 0;
      b.rms_prediction_error = std::sqrt(sum_p / static_cast<double>(b.samples));
      b.rms_tracking_error = std::sqrt(sum_t / static_cast<double>(b.samples));
    }
    s.error_bound = b;
  }
}

std::optional<RunReport> run_scenario(const Scenario& scenario, const RunOptions& run_options,
                                      Diagnostics& diagnostics) {
  const Subsystem& plant = *scenario.subsystem;
  const Trajectory& xd = *scenario.trajectory;
  const int axes = plant.axes();
  const long steps = scenario.steps;
  const int horizon = scenario.predictor.horizon;

  long current_sample = 0;  // read by injected faults
  std::shared_ptr<const Predictor> predictor = make_predictor(scenario);
  if (!scenario.faults.empty())
    predictor = std::make_shared<FaultyPredictor>(predictor, scenario.faults, &current_sample);
  RunReport report;
  ControllerOptions options = scenario.controller;
  if (options.time_budget > 0 && !options.clock)  // the CLI's clock: monotonic seconds
    options.clock = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  if (scenario.rules->find_function("ask_operator")) {
    // The CLI's stand-in operator: counts the request and answers with the configured default
    // (or throws, where a host_throw fault is injected).
    options.functions.emplace_back("ask_operator", [&report, &scenario, &current_sample,
                                                    factor = scenario.operator_factor](const double* args, int) {
      for (const auto& f : scenario.faults)
        if (f.kind == FaultKind::host_throw && f.active(current_sample, static_cast<int>(args[0])))
          throw std::runtime_error("injected: the operator callback failed");
      ++report.operator_requests;
      return args[2] * factor;
    });
  }
  // Firings per rule name (and per `counter:`), summed over every engine that ran: a reload hands over
  // the outgoing engine's counts, so a removed or renamed rule keeps what it earned under its name.
  auto add_rule_counts = [&report](const Engine& engine) {
    const auto& rules = engine.rules().rules;
    for (std::size_t i = 0; i < rules.size(); ++i) {
      const auto count = engine.firing_count(static_cast<int>(i));
      report.rules_fired[rules[i].name] += count;
      if (!rules[i].counter.empty()) report.counters[rules[i].counter] += count;
    }
  };
  options.before_reload = add_rule_counts;
  auto controller = Controller::create(scenario.rules, predictor, axes, scenario.parameters, options, diagnostics);
  if (!controller) return std::nullopt;

  report.scenario = scenario.name;
  report.predictor = predictor->name();
  report.steps = steps;
  report.axes.resize(axes);
  for (int a = 0; a < axes; ++a) {
    AxisSeries& s = report.axes[a];
    s.name = plant.axis_name(a);
    for (auto* v : {&s.desired, &s.reference, &s.output, &s.baseline_output, &s.augment, &s.predicted_error,
                    &s.predicted_output, &s.measured, &s.gain})
      v->assign(steps + 1, std::nan(""));
    s.iterations.assign(steps + 1, 0);
    s.passed_through.assign(steps + 1, 0);
    s.supervision.assign(steps + 1, 0);
    s.servo_alone.assign(steps + 1, std::nan(""));
    s.reading_offset.assign(steps + 1, 0.0);
    s.trusted.assign(steps + 1, 0);
  }
  report.firings.assign(steps, 0);

  std::vector<double> y(axes), r(axes), desired(axes), target(axes), seen(axes);
  // sensor_stuck: per fault and axis, the reading it holds (the last one before the fault began).
  RunCursor cursor;  // where the controlled run is: all it keeps besides the controller, the plant and the report
  std::vector<double>& held = cursor.held;
  held.assign(scenario.faults.size() * static_cast<std::size_t>(axes), 0.0);

  // Baseline: the servo alone, Xr = Xd. Loading checked its first samples; an output that is not finite (or
  // beyond max_signal_magnitude) later refuses the scenario here, before the controlled run, as loading would.
  auto baseline = plant.make_state();
  for (long k = 0; k <= steps; ++k) {
    plant.output(*baseline, y.data());
    for (int a = 0; a < axes; ++a)
      if (!(std::fabs(y[a]) <= max_signal_magnitude)) {
        diagnostics.error(scenario.plant_where, BaselineOverflow{k, a, y[a]}.message(plant));
        return std::nullopt;
      }
    for (int a = 0; a < axes; ++a) {
      report.axes[a].baseline_output[k] = y[a];
      report.axes[a].desired[k] = xd.value(a, k);
      r[a] = report.axes[a].desired[k];
    }
    if (k < steps) plant.step(*baseline, r.data());
  }

  // Controlled: Xr = Xd + c from the knowledge-based controller.
  auto state = plant.make_state();
  if (PlantObserver* observer = controller->predictor_state().plant_observer()) observer->track(state.get());
  long &iteration_sum = cursor.iteration_sum, &firing_sum = cursor.firing_sum, &prediction_sum = cursor.prediction_sum;
  RunSnapshot snapshot{cursor, *controller, *state, report};
  if (run_options.resume && !run_options.resume(snapshot, diagnostics)) return std::nullopt;
  for (long k = cursor.next; k <= steps; ++k) {
    plant.output(*state, y.data());
    // An output that is not finite ends the controlled run: a plant fault, in the summary; the MS are over
    // the samples before it.
    for (int a = 0; a < axes; ++a)
      if (!(std::fabs(y[a]) <= max_signal_magnitude)) {
        if (report.plant_fault.sample < 0) report.plant_fault = {k, {}};
        report.plant_fault.axes.push_back(a);
        ++report.fault_counts["plant_output"];
      }
    if (report.plant_fault.sample >= 0) break;
    for (int a = 0; a < axes; ++a) report.axes[a].output[k] = y[a];
    if (k == steps) break;
    for (int a = 0; a < axes; ++a) {  // Xd as the baseline read it (the same values: a trajectory is a function of k)
      const Series<double>& xd_of = report.axes[a].desired;
      desired[a] = xd_of[k];
      target[a] = k + horizon <= steps ? xd_of[k + horizon] : xd.value(a, k + horizon);
    }
    if (run_options.before_step) run_options.before_step(k, *controller);
    current_sample = k;
    // What the controller reads: the servo's measurement (the true output where the sensor has no
    // noise), changed by the measurement and sensor faults active now, in the order they are listed.
    plant.measure(*state, seen.data());
    for (std::size_t i = 0; i < scenario.faults.size(); ++i) {
      const FaultSpec& f = scenario.faults[i];
      for (int a = 0; a < axes; ++a) {
        double& hold = held[i * static_cast<std::size_t>(axes) + static_cast<std::size_t>(a)];
        if (k < f.from || k == 0) hold = seen[a];  // from = 0: it holds the first reading
        if (f.active(k, a)) seen[a] = f.apply(seen[a], hold);
      }
    }
    const double* measured = seen.data();
    const SampleInput input{k, measured, desired.data(), target.data()};
    if (run_options.about_to_step) run_options.about_to_step(input, *controller);
    const StepStatus status = controller->step(input, r.data());
    if (run_options.after_step) run_options.after_step(k, *controller);
    if (status == StepStatus::firing_cap) ++report.firing_cap_samples;
    if (status == StepStatus::fault) ++report.fault_samples;
    report.firings[k] = controller->last_firings();
    firing_sum += controller->last_firings();
    prediction_sum += controller->last_predictions();
    report.firings_max = std::max(report.firings_max, controller->last_firings());
    for (int a = 0; a < axes; ++a) {
      const AxisReport& ar = controller->report(a);
      AxisSeries& s = report.axes[a];
      s.reference[k] = ar.reference;
      s.augment[k] = ar.augment;
      s.predicted_error[k] = ar.predicted_error;
      s.predicted_output[k] = ar.predicted_output;
      s.iterations[k] = ar.iterations;
      s.passed_through[k] = ar.passed_through;
      s.supervision[k] = ar.supervision;
      s.servo_alone[k] = ar.servo_alone;
      s.reading_offset[k] = ar.reading_offset;
      s.measured[k] = seen[a];
      s.trusted[k] = predictor->ready(controller->predictor_state(), a);
      s.gain[k] = ar.gain;  // what the controller computed for its monitor: no second evaluation
      if (ar.fault != Fault::none) {
        ++report.fault_counts[to_string(ar.fault)];
        s.faults.resize(steps + 1, Fault::none);
        s.faults[k] = ar.fault;
      }
      if (ar.passed_through) ++report.passthrough_samples;
      iteration_sum += ar.iterations;
      report.iterations_max = std::max(report.iterations_max, ar.iterations);
      if (k > 0)
        s.max_abs_augment_change = std::max(s.max_abs_augment_change, std::fabs(s.augment[k] - s.augment[k - 1]));
    }
    plant.step(*state, r.data());
    cursor.next = k + 1;
    if (run_options.checkpoint && !run_options.checkpoint(snapshot)) break;
    if (k == run_options.stop_after) break;
  }

  if (run_options.after_run) run_options.after_run(*controller);
  for (const auto& f : scenario.faults) {  // how each injected fault went: recovery, MS over it
    for (int a = 0; a < axes; ++a) {
      if (f.axis >= 0 && f.axis != a) continue;
      AxisSeries& s = report.axes[a];
      FaultOutcome o;
      o.spec = f;
      o.axis = a;
      long k = std::min(f.to, steps);
      while (k < steps && s.passed_through[k]) ++k;  // searched again from here
      o.search_resumed_at = k < steps ? k : -1;
      o.samples_to_resume = k < steps ? k - f.to : -1;
      const TrackingRecovery recovery = tracking_recovery(s.output.data(), s.desired.data(), steps + 1, f.from, f.to);
      o.recovered_at = recovery.recovered_at;
      o.samples_to_recover = recovery.recovered_at < 0 ? -1 : recovery.recovered_at - f.to;
      o.recovery_threshold = recovery.threshold;
      long end = o.recovered_at < 0 ? steps : std::min(steps, o.recovered_at);  // the swing after it counts
      if (report.plant_fault.sample >= 0) end = std::min(end, report.plant_fault.sample - 1);
      double sum_kbc = 0, sum_base = 0;
      for (long t = std::max(1L, f.from); t <= end; ++t) {
        sum_kbc += (s.output[t] - s.desired[t]) * (s.output[t] - s.desired[t]);
        sum_base += (s.baseline_output[t] - s.desired[t]) * (s.baseline_output[t] - s.desired[t]);
      }
      const double n = static_cast<double>(std::max(1L, end - std::max(1L, f.from) + 1));
      o.ms_kbc = sum_kbc / n;
      o.ms_baseline = sum_base / n;
      report.fault_outcomes.push_back(o);
    }
  }
  for (auto& s : report.axes) {
    s.ms_baseline = mean_square_error(s.baseline_output, s.desired);
    s.ms_kbc = mean_square_error(s.output, s.desired, 1, report.plant_fault.sample);
    while (s.warmup_samples < steps && s.passed_through[s.warmup_samples]) ++s.warmup_samples;
    s.augmented_samples = std::count_if(s.augment.begin(), s.augment.begin() + steps,
                                        [](double c) { return std::isfinite(c) && c != 0.0; });
    // X(k+1) is the first output that a searched reference Xr(k) decided.
    s.ms_kbc_after_warmup = mean_square_error(s.output, s.desired, static_cast<std::size_t>(s.warmup_samples) + 1,
                                              report.plant_fault.sample);
  }
  if (auto eps = scenario.rules->find_parameter("eps"))
    check_error_bound(report, horizon, scenario.parameters[*eps].value);
  report.iterations_mean = steps > 0 ? static_cast<double>(iteration_sum) / (static_cast<double>(steps) * axes) : 0;
  report.firings_mean = steps > 0 ? static_cast<double>(firing_sum) / static_cast<double>(steps) : 0;
  report.predictions_mean = steps > 0 ? static_cast<double>(prediction_sum) / (static_cast<double>(steps) * axes) : 0;
  add_rule_counts(controller->engine());
  return report;
}

}  // namespace kbc::sim
