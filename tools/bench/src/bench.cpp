// kbc bench (see bench.hpp): the engine's control step and the hand-written one, side by side. This
// file builds the loops (the rule base, with irrelevant rules when asked; the subsystem and predictor,
// replicated for --axes; the engine, the hand-written search, the dump) and times the rule file's load
// and the scenario runner; bench_measure.cpp steps and times them.
#include "bench.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "alloc_counter.hpp"
#include "bench_measure.hpp"
#include "bench_replicated.hpp"
#include "bench_stats.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/sim/runner.hpp"

namespace kbc::bench {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// Loads the rule file (or text) `repeats` times: the median wall-clock and CPU (this thread's) times in
// ms. On a loaded machine the wall clock counts the time the process waited for a CPU; the CPU time not.
void time_loading(const std::string& file, const std::string& text, int repeats, BenchReport& report) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeats; ++i) {
    Diagnostics d;
    const double c0 = thread_cpu_ms();
    const auto t0 = Clock::now();
    auto rules = text.empty() ? RuleBase::load_file(file, d) : RuleBase::load_string(text, file, d);
    const auto t1 = Clock::now();
    const double c1 = thread_cpu_ms();
    if (!rules) {
      report.load_ms = report.load_cpu_ms = std::nan("");
      return;
    }
    wall.push_back(microseconds(t0, t1) / 1000.0);
    cpu.push_back(c1 - c0);
  }
  report.load_ms = percentiles(wall).median;
  report.load_cpu_ms = percentiles(cpu).median;
}
}  // namespace

std::optional<BenchReport> run_bench(const Scenario& scenario_in, const BenchOptions& options,
                                     Diagnostics& diagnostics) {
  Scenario scenario = scenario_in;
  BenchReport report;
  report.scenario = scenario.name;
  report.rule_file = scenario.rules->source_file;
  if (options.steps > 0) scenario.steps = options.steps;
  report.steps = scenario.steps;
  report.warmup =
      options.warmup >= 0 ? std::min(options.warmup, scenario.steps) : std::min<long>(100, scenario.steps / 10);
  {  // the hook counts: one allocation armed, none disarmed
    const std::size_t before = alloc_counter::count();
    alloc_counter::arm(true);
    auto probe = std::make_unique<std::vector<double>>(8);
    alloc_counter::arm(false);
    std::vector<double> unarmed(8);
    report.allocations_counted = alloc_counter::count() - before == 2 && probe->size() == unarmed.size();
  }

  // The rule base, with irrelevant rules when asked.
  std::string irrelevant_text;
  if (options.irrelevant > 0) {
    std::string why;
    irrelevant_text = with_irrelevant_rules(read_file(scenario.rules->source_file),
                                            static_cast<int>(scenario.rules->rules.size()), options.irrelevant, why);
    if (irrelevant_text.empty()) {
      diagnostics.error({scenario.rules->source_file, 1, 1}, why);
      return std::nullopt;
    }
    auto rules = RuleBase::load_string(irrelevant_text, scenario.rules->source_file, diagnostics);
    if (!rules) return std::nullopt;
    report.irrelevant_rules = static_cast<int>(rules->rules.size() - scenario.rules->rules.size());
    scenario.rules = rules;
  }
  report.rules = static_cast<int>(scenario.rules->rules.size());
  time_loading(scenario.rules->source_file, irrelevant_text, options.load_repeats, report);

  // The scenario runner end to end, as `kbc run` runs it (no tracing, no output): best of three.
  if (options.runner && options.axes <= 0 && options.irrelevant <= 0) {
    double best = 1e300;
    for (int i = 0; i < 3; ++i) {
      Diagnostics d;
      const auto t0 = Clock::now();
      auto run = run_scenario(scenario, {}, d);
      const auto t1 = Clock::now();
      if (!run) {
        diagnostics.append(d);
        return std::nullopt;
      }
      best = std::min(best, microseconds(t0, t1) / 1e6);
    }
    report.runner_seconds = best;
    report.runner_steps = scenario.steps;
    report.runner_samples_per_second = static_cast<double>(scenario.steps) / best;
  }

  // Subsystem and predictor: the scenario's, or independent copies of its subsystem.
  BenchLoops loops;
  std::shared_ptr<const Subsystem> plant = scenario.subsystem;
  std::shared_ptr<const Predictor> predictor;
  const int base_axes = scenario.subsystem->axes();
  if (options.axes > 0) {
    if (options.axes % base_axes != 0) {
      diagnostics.error({scenario.file, 1, 1},
                        "--axes must be a multiple of the subsystem's " + std::to_string(base_axes) + " axes");
      return std::nullopt;
    }
    ReplicatedLoop replicated = replicate(scenario, options.axes);
    plant = replicated.subsystem;
    predictor = replicated.predictor;
  } else {
    predictor = make_predictor(scenario);
  }
  const int axes = plant->axes();
  report.axes = axes;
  report.predictor = predictor->name();
  ControllerOptions controller_options = scenario.controller;
  // Room for the largest search the rules allow on every axis: the cap must not cut a sample short.
  const auto N_index = scenario.rules->find_parameter("N");
  const double N = N_index ? scenario.parameters[*N_index].value : 60;
  report.iteration_bound = static_cast<int>(N);
  report.firing_bound = static_cast<int>(2 * N + 3);
  controller_options.engine.max_firings_per_run =
      std::max(controller_options.engine.max_firings_per_run, axes * report.firing_bound + 16);
  controller_options.engine.facts_per_template = std::max(controller_options.engine.facts_per_template, axes);
  controller_options.engine.agenda_capacity = std::max(controller_options.engine.agenda_capacity, 16 * axes);
  if (scenario.rules->find_function("ask_operator"))
    controller_options.functions.emplace_back(
        "ask_operator", [factor = scenario.operator_factor](const double* args, int) { return args[2] * factor; });
  auto& controller = loops.controller;
  controller =
      Controller::create(scenario.rules, predictor, axes, scenario.parameters, controller_options, diagnostics);
  if (!controller) return std::nullopt;
  auto& plain = loops.plain;  // the rule base without the irrelevant rules, side by side
  if (options.irrelevant > 0) {
    // Like with like: the rule base with the irrelevant rules has no compiled form, so neither runs one.
    ControllerOptions plain_options = controller_options;
    plain_options.engine.compiled.clear();
    plain = Controller::create(scenario_in.rules, predictor, axes, scenario.parameters, plain_options, diagnostics);
    if (!plain) return std::nullopt;
    report.has_plain = true;
  }

  auto& hand = loops.hand;
  if (options.hand_written) {
    std::string why;
    if (auto hp = hand_parameters(*scenario.rules, scenario.parameters, why)) {
      hand = std::make_unique<HandWrittenController>(predictor, axes, *hp, scenario.controller.output_low,
                                                     scenario.controller.output_high);
      report.has_hand_written = true;
    } else {
      report.hand_written_absent = why;
    }
  } else {
    report.hand_written_absent = "not asked for (--no-hand-written)";
  }

  std::ofstream& dump = loops.dump;
  const ArxServo* arx = dynamic_cast<const ArxServo*>(plant.get());
  if (!options.dump_path.empty()) {
    if (!arx || arx->model().a.size() != 2 || arx->model().b.size() != 2 || arx->model().noise_std != 0 ||
        scenario.predictor.horizon != 1) {
      diagnostics.error({scenario.file, 1, 1},
                        "--dump needs the linear example: one ARX plant with two a and two b "
                        "coefficients, no noise, horizon 1");
      return std::nullopt;
    }
    dump.open(options.dump_path);
    if (!dump) {
      diagnostics.error({options.dump_path, 0, 0}, "cannot write the sample dump");
      return std::nullopt;
    }
    dump << std::setprecision(17);
    const auto& m = arx->model();
    dump << "# plant a1 a2 b1 b2 kp\n"
         << m.a[0] << ' ' << m.a[1] << ' ' << m.b[0] << ' ' << m.b[1] << ' ' << m.kp << '\n';
    dump << "# parameters";
    for (const auto& p : scenario.rules->parameters) dump << ' ' << p.name;
    dump << '\n';
    for (std::size_t i = 0; i < scenario.parameters.size(); ++i) dump << (i ? " " : "") << scenario.parameters[i].value;
    dump << "\n# k y(k) y(k-1) u(k-1) u(k-2) desired target reference iterations\n";
  }

  loops.plant = plant;
  loops.base_axes = base_axes;
  loops.machine_floor = options.machine_floor;
  report.realtime.requested = options.realtime;
  measure(scenario, loops, report);
  return report;
}

}  // namespace kbc::bench
