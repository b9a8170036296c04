// The scenario loop (see runner.hpp).
#include "runner.hpp"

#include <algorithm>
#include <cmath>

#include "kbc/predictors/oracle.hpp"

namespace kbc {

double mean_square_error(const std::vector<double>& output, const std::vector<double>& desired, std::size_t first) {
  const std::size_t n = std::min(output.size(), desired.size());
  if (n <= first) return 0.0;
  double sum = 0.0;
  for (std::size_t k = first; k < n; ++k) sum += (output[k] - desired[k]) * (output[k] - desired[k]);
  return sum / static_cast<double>(n - first);
}

std::optional<RunReport> run_scenario(const Scenario& scenario, const RunOptions& run_options, Diagnostics& diagnostics) {
  const Subsystem& plant = *scenario.subsystem;
  const Trajectory& xd = *scenario.trajectory;
  const int axes = plant.axes();
  const long steps = scenario.steps;
  const int horizon = scenario.predictor.horizon;

  auto predictor = make_predictor(scenario);
  RunReport report;
  ControllerOptions options = scenario.controller;
  if (scenario.rules->find_function("ask_operator")) {
    // The CLI's stand-in operator: counts the request and answers with the configured default.
    options.functions.emplace_back("ask_operator", [&report, factor = scenario.operator_factor](const double* args, int) {
      ++report.operator_requests;
      return args[2] * factor;
    });
  }
  auto controller = Controller::create(scenario.rules, predictor, axes, scenario.parameters, options, diagnostics);
  if (!controller) return std::nullopt;

  report.scenario = scenario.name;
  report.predictor = predictor->name();
  report.steps = steps;
  report.axes.resize(axes);
  for (int a = 0; a < axes; ++a) {
    AxisSeries& s = report.axes[a];
    s.name = plant.axis_name(a);
    for (auto* v : {&s.desired, &s.reference, &s.output, &s.baseline_output, &s.augment, &s.predicted_error})
      v->assign(steps + 1, std::nan(""));
    s.iterations.assign(steps + 1, 0);
    s.passed_through.assign(steps + 1, 0);
  }
  report.firings.assign(steps, 0);

  std::vector<double> y(axes), r(axes), desired(axes), target(axes);

  // Baseline: the servo alone, Xr = Xd.
  auto baseline = plant.make_state();
  for (long k = 0; k <= steps; ++k) {
    plant.output(*baseline, y.data());
    for (int a = 0; a < axes; ++a) {
      report.axes[a].baseline_output[k] = y[a];
      report.axes[a].desired[k] = xd.value(a, k);
      r[a] = report.axes[a].desired[k];
    }
    if (k < steps) plant.step(*baseline, r.data());
  }

  // Controlled: Xr = Xd + c from the knowledge-based controller.
  auto state = plant.make_state();
  if (auto* oracle = dynamic_cast<OracleState*>(&controller->predictor_state())) oracle->track(state.get());
  const auto& rules = controller->engine().rules();
  long iteration_sum = 0, firing_sum = 0, prediction_sum = 0;
  for (long k = 0; k <= steps; ++k) {
    plant.output(*state, y.data());
    for (int a = 0; a < axes; ++a) report.axes[a].output[k] = y[a];
    if (k == steps) break;
    for (int a = 0; a < axes; ++a) {
      desired[a] = xd.value(a, k);
      target[a] = xd.value(a, k + horizon);
    }
    if (run_options.before_step) run_options.before_step(k, *controller);
    const StepStatus status = controller->step({k, y.data(), desired.data(), target.data()}, r.data());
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
      s.iterations[k] = ar.iterations;
      s.passed_through[k] = ar.passed_through;
      if (ar.passed_through) ++report.passthrough_samples;
      iteration_sum += ar.iterations;
      report.iterations_max = std::max(report.iterations_max, ar.iterations);
      if (k > 0) s.max_abs_augment_change = std::max(s.max_abs_augment_change, std::fabs(s.augment[k] - s.augment[k - 1]));
    }
    plant.step(*state, r.data());
    if (k == run_options.stop_after) break;
  }

  if (run_options.after_run) run_options.after_run(*controller);
  for (auto& s : report.axes) {
    s.ms_baseline = mean_square_error(s.baseline_output, s.desired);
    s.ms_kbc = mean_square_error(s.output, s.desired);
    while (s.warmup_samples < steps && s.passed_through[s.warmup_samples]) ++s.warmup_samples;
    // X(k+1) is the first output that a searched reference Xr(k) decided.
    s.ms_kbc_after_warmup = mean_square_error(s.output, s.desired, static_cast<std::size_t>(s.warmup_samples) + 1);
  }
  report.iterations_mean = steps > 0 ? static_cast<double>(iteration_sum) / (static_cast<double>(steps) * axes) : 0;
  report.firings_mean = steps > 0 ? static_cast<double>(firing_sum) / static_cast<double>(steps) : 0;
  report.predictions_mean = steps > 0 ? static_cast<double>(prediction_sum) / (static_cast<double>(steps) * axes) : 0;
  for (std::size_t i = 0; i < rules.rules.size(); ++i) {
    const auto count = controller->engine().firing_count(static_cast<int>(i));
    report.rules_fired[rules.rules[i].name] = count;
    if (!rules.rules[i].counter.empty()) report.counters[rules.rules[i].counter] += count;
  }
  return report;
}

}  // namespace kbc
