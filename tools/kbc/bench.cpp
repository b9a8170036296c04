// kbc bench (see bench.hpp): the engine's control step and the hand-written one, side by side.
#include "bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "bench_hand.hpp"
#include "kbc/plants/arx_servo.hpp"
#include "kbc/predictors/oracle.hpp"
#include "kbc/predictors/self_tuning.hpp"
#include "runner.hpp"

namespace kbc::bench {

namespace {

using Clock = std::chrono::steady_clock;

double microseconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::micro>(to - from).count();
}

// `copies` independent copies of a subsystem, side by side: the axes of copy i follow its axes.
class ReplicatedState final : public SubsystemState {
 public:
  std::unique_ptr<SubsystemState> clone() const override {
    auto out = std::make_unique<ReplicatedState>();
    for (const auto& c : copies) out->copies.push_back(c->clone());
    return out;
  }
  void assign(const SubsystemState& other) override {
    const auto& o = static_cast<const ReplicatedState&>(other);
    for (std::size_t i = 0; i < copies.size(); ++i) copies[i]->assign(*o.copies[i]);
  }
  std::vector<std::unique_ptr<SubsystemState>> copies;
};

class Replicated final : public Subsystem {
 public:
  Replicated(std::shared_ptr<const Subsystem> base, int copies) : base_(std::move(base)), copies_(copies) {}
  int axes() const override { return base_->axes() * copies_; }
  std::string axis_name(int axis) const override {
    return base_->axis_name(axis % base_->axes()) + std::to_string(axis / base_->axes());
  }
  std::unique_ptr<SubsystemState> make_state() const override {
    auto s = std::make_unique<ReplicatedState>();
    for (int i = 0; i < copies_; ++i) s->copies.push_back(base_->make_state());
    return s;
  }
  void output(const SubsystemState& state, double* outputs) const override {
    const auto& s = static_cast<const ReplicatedState&>(state);
    for (int i = 0; i < copies_; ++i) base_->output(*s.copies[i], outputs + i * base_->axes());
  }
  void step(SubsystemState& state, const double* references) const override {
    auto& s = static_cast<ReplicatedState&>(state);
    for (int i = 0; i < copies_; ++i) base_->step(*s.copies[i], references + i * base_->axes());
  }
  const Subsystem& base() const { return *base_; }
  int copies() const { return copies_; }

 private:
  std::shared_ptr<const Subsystem> base_;
  int copies_;
};

// The oracle on replicated axes: a prediction for an axis steps only the copy that axis belongs to,
// so that its cost does not grow with the number of axes (the copies are independent).
class ReplicatedOracleState final : public PredictorState {
 public:
  const ReplicatedState* truth = nullptr;
  std::vector<std::unique_ptr<SubsystemState>> scratch;
  std::vector<double> nominal, references, outputs;
};

class ReplicatedOracle final : public Predictor {
 public:
  ReplicatedOracle(std::shared_ptr<const Replicated> subsystem, int horizon)
      : subsystem_(std::move(subsystem)), horizon_(horizon) {}
  std::string name() const override { return "oracle"; }
  int horizon() const override { return horizon_; }
  std::unique_ptr<PredictorState> make_state() const override {
    auto s = std::make_unique<ReplicatedOracleState>();
    for (int i = 0; i < subsystem_->copies(); ++i) s->scratch.push_back(subsystem_->base().make_state());
    const std::size_t n = static_cast<std::size_t>(subsystem_->axes());
    s->nominal.assign(n, 0.0);
    s->references.assign(n, 0.0);
    s->outputs.assign(n, 0.0);
    return s;
  }
  void observe(PredictorState&, const double*, const double*) const override {}
  void begin_sample(PredictorState& state, const double* nominal) const override {
    auto& s = static_cast<ReplicatedOracleState&>(state);
    std::copy(nominal, nominal + s.nominal.size(), s.nominal.begin());
  }
  bool ready(const PredictorState& state, int) const override {
    return static_cast<const ReplicatedOracleState&>(state).truth != nullptr;
  }
  double predict(PredictorState& state, int axis, double reference) const noexcept override {
    auto& s = static_cast<ReplicatedOracleState&>(state);
    if (!s.truth) return std::nan("");
    const int m = subsystem_->base().axes();
    const int copy = axis / m;
    s.scratch[copy]->assign(*s.truth->copies[copy]);
    double* refs = s.references.data() + copy * m;
    std::copy(s.nominal.begin() + copy * m, s.nominal.begin() + (copy + 1) * m, refs);
    refs[axis % m] = reference;
    for (int i = 0; i < horizon_; ++i) subsystem_->base().step(*s.scratch[copy], refs);
    subsystem_->base().output(*s.scratch[copy], s.outputs.data() + copy * m);
    return s.outputs[axis];
  }

 private:
  std::shared_ptr<const Replicated> subsystem_;
  int horizon_;
};

void track(PredictorState& state, const SubsystemState* truth) {
  if (auto* o = dynamic_cast<OracleState*>(&state)) o->track(truth);
  if (auto* r = dynamic_cast<ReplicatedOracleState*>(&state)) r->truth = static_cast<const ReplicatedState*>(truth);
}

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  p.median = n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
  p.p99 = v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1)];
  p.max = v.back();
  double sum = 0;
  for (double x : v) {
    sum += x;
    p.over_10us += x > 10.0;
    p.over_50us += x > 50.0;
  }
  p.mean = sum / static_cast<double>(n);
  return p;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Loads the rule file (or text) `repeats` times; the median time in ms.
double load_time_ms(const std::string& file, const std::string& text, int repeats) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    Diagnostics d;
    const auto t0 = Clock::now();
    auto rules = text.empty() ? RuleBase::load_file(file, d) : RuleBase::load_string(text, file, d);
    const auto t1 = Clock::now();
    if (!rules) return std::nan("");
    times.push_back(microseconds(t0, t1) / 1000.0);
  }
  return percentiles(times).median;
}

}  // namespace

std::string with_irrelevant_rules(const std::string& text, int rule_count, int factor, std::string& why_not) {
  const std::size_t templates = text.find("\ntemplates:\n");
  const std::size_t groups = text.find("\ngroups: [");
  const std::size_t rules = text.find("\nrules:\n");
  if (templates == std::string::npos || groups == std::string::npos || rules == std::string::npos ||
      text.find("\n  node: {") == std::string::npos || text.find("\n  sample: {") == std::string::npos) {
    why_not = "irrelevant rules need a rule file laid out as rules/paper.yaml (templates node and sample, "
              "a flow list of groups, rules last)";
    return "";
  }
  for (std::size_t at = text.find('\n', rules + 1); at != std::string::npos && at + 1 < text.size();
       at = text.find('\n', at + 1)) {
    const char c = text[at + 1];
    if (c != ' ' && c != '#' && c != '\n' && c != '-') {
      why_not = "irrelevant rules are appended to the rule list, which must come last in the file";
      return "";
    }
  }
  const std::size_t groups_end = text.find(']', groups);
  std::string out = text.substr(0, templates) + "\ntemplates:\n  bench_other: {id: 0, x: 0}\n" +
                    text.substr(templates + 12, groups_end - (templates + 12)) + ", bench_idle" +
                    text.substr(groups_end);
  if (out.back() != '\n') out += '\n';
  const int count = rule_count * factor;
  std::ostringstream r;
  for (int i = 0; i < count; ++i) {
    r << "  - name: bench_irrelevant_" << i << "\n";
    switch (i % 5) {
      case 0:  // a template nothing asserts
        r << "    group: search\n    match: {q: bench_other}\n    if: [q.x > " << i << "]\n    then:\n"
          << "      - set: {q.x: 0}\n";
        break;
      case 1:  // a group of its own, an axis that does not exist
        r << "    group: bench_idle\n    match: {n: node}\n    if: [n.axis == " << -(i + 1) << "]\n    then:\n"
          << "      - set: {n.back: 0}\n";
        break;
      case 2:  // a band of the error above any the search meets
        r << "    group: search\n    match: {n: node}\n    if: [n.done == 0, n.e > " << 1000 + i << ", n.e < "
          << 1000 + i << ".5]\n    then:\n      - set: {n.c: n.best_c}\n";
        break;
      case 3:  // and one below
        r << "    group: search\n    match: {n: node}\n    if: [n.done == 0, n.e > " << -1000 - i << ".5, n.e < "
          << -1000 - i << "]\n    then:\n      - set: {n.c: n.best_c}\n";
        break;
      default:  // a join whose sample band the trajectory never enters
        r << "    group: start\n    match: {s: sample, n: node}\n    if: [s.desired > " << 1000 + i
          << ", n.axis == s.axis]\n    then:\n      - set: {n.back: 0}\n";
        break;
    }
  }
  return out + r.str();
}

std::optional<BenchReport> run_bench(const Scenario& scenario_in, const BenchOptions& options, Diagnostics& diagnostics) {
  Scenario scenario = scenario_in;
  BenchReport report;
  report.scenario = scenario.name;
  report.rule_file = scenario.rules->source_file;
  if (options.steps > 0) scenario.steps = options.steps;
  report.steps = scenario.steps;
  report.warmup = options.warmup >= 0 ? std::min(options.warmup, scenario.steps)
                                      : std::min<long>(100, scenario.steps / 10);
  {  // the hook counts: one allocation armed, none disarmed
    const std::size_t before = alloc::count();
    alloc::arm(true);
    auto probe = std::make_unique<std::vector<double>>(8);
    alloc::arm(false);
    std::vector<double> unarmed(8);
    report.allocations_counted = alloc::counting() && alloc::count() - before == 2 && probe->size() == unarmed.size();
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
  report.load_ms = load_time_ms(scenario.rules->source_file, irrelevant_text, options.load_repeats);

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
  std::shared_ptr<const Subsystem> plant = scenario.subsystem;
  std::shared_ptr<const Predictor> predictor;
  const int base_axes = scenario.subsystem->axes();
  if (options.axes > 0) {
    if (options.axes % base_axes != 0) {
      diagnostics.error({scenario.file, 1, 1}, "--axes must be a multiple of the subsystem's " +
                                                   std::to_string(base_axes) + " axes");
      return std::nullopt;
    }
    auto replicated = std::make_shared<Replicated>(scenario.subsystem, options.axes / base_axes);
    plant = replicated;
    if (scenario.predictor.type == "oracle")
      predictor = std::make_shared<ReplicatedOracle>(replicated, scenario.predictor.horizon);
    else
      predictor = std::make_shared<SelfTuningPredictor>(options.axes, scenario.predictor.self_tuning);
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
    controller_options.functions.emplace_back("ask_operator", [factor = scenario.operator_factor](const double* args, int) {
      return args[2] * factor;
    });
  auto controller = Controller::create(scenario.rules, predictor, axes, scenario.parameters, controller_options, diagnostics);
  if (!controller) return std::nullopt;
  std::unique_ptr<Controller> plain;  // the rule base without the irrelevant rules, side by side
  if (options.irrelevant > 0) {
    plain = Controller::create(scenario_in.rules, predictor, axes, scenario.parameters, controller_options, diagnostics);
    if (!plain) return std::nullopt;
    report.has_plain = true;
  }

  std::unique_ptr<HandWrittenController> hand;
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

  std::ofstream dump;
  const ArxServo* arx = dynamic_cast<const ArxServo*>(plant.get());
  if (!options.dump_path.empty()) {
    if (!arx || arx->model().a.size() != 2 || arx->model().b.size() != 2 || arx->model().noise_std != 0 ||
        scenario.predictor.horizon != 1) {
      diagnostics.error({scenario.file, 1, 1}, "--dump needs the linear example: one ARX plant with two a and two b "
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
    dump << "# plant a1 a2 b1 b2 kp\n" << m.a[0] << ' ' << m.a[1] << ' ' << m.b[0] << ' ' << m.b[1] << ' ' << m.kp << '\n';
    dump << "# parameters";
    for (const auto& p : scenario.rules->parameters) dump << ' ' << p.name;
    dump << '\n';
    for (std::size_t i = 0; i < scenario.parameters.size(); ++i) dump << (i ? " " : "") << scenario.parameters[i].value;
    dump << "\n# k y(k) y(k-1) u(k-1) u(k-2) desired target reference iterations\n";
  }

  const Trajectory& xd = *scenario.trajectory;
  const int horizon = scenario.predictor.horizon;
  const long steps = scenario.steps;
  auto state = plant->make_state();
  track(controller->predictor_state(), state.get());
  if (hand) track(hand->predictor_state(), state.get());
  if (plain) track(plain->predictor_state(), state.get());

  std::vector<double> y(axes), r_engine(axes), r_hand(axes), r_plain(axes), desired(axes), target(axes);
  std::vector<double> t_engine, t_hand, t_plain;
  t_engine.reserve(steps);
  t_hand.reserve(steps);
  if (plain) t_plain.reserve(steps);
  std::size_t alloc_plain = 0;
  long iterations_engine = 0, iterations_hand = 0, firings_engine = 0, firings_hand = 0;
  long predictions_engine = 0, predictions_hand = 0;
  std::size_t alloc_engine = 0, alloc_hand = 0;

  for (long k = 0; k < steps; ++k) {
    plant->output(*state, y.data());
    for (int a = 0; a < axes; ++a) {
      desired[a] = xd.value(a % base_axes, k);
      target[a] = xd.value(a % base_axes, k + horizon);
    }
    const SampleInput input{k, y.data(), desired.data(), target.data()};
    const bool measured = k >= report.warmup;
    double us_engine = 0, us_hand = 0;
    std::size_t a0 = 0, a1 = 0;
    StepStatus status = StepStatus::ok;
    auto engine_step = [&] {
      a0 = alloc::count();
      alloc::arm(true);
      const auto t0 = Clock::now();
      status = controller->step(input, r_engine.data());
      const auto t1 = Clock::now();
      alloc::arm(false);
      a1 = alloc::count();
      us_engine = microseconds(t0, t1);
      if (measured) alloc_engine += a1 - a0;
    };
    auto hand_step = [&] {
      a0 = alloc::count();
      alloc::arm(true);
      const auto t0 = Clock::now();
      hand->step(input, r_hand.data());
      const auto t1 = Clock::now();
      alloc::arm(false);
      a1 = alloc::count();
      us_hand = microseconds(t0, t1);
      if (measured) alloc_hand += a1 - a0;
    };
    double us_plain = 0;
    auto plain_step = [&] {
      a0 = alloc::count();
      alloc::arm(true);
      const auto t0 = Clock::now();
      plain->step(input, r_plain.data());
      const auto t1 = Clock::now();
      alloc::arm(false);
      a1 = alloc::count();
      us_plain = microseconds(t0, t1);
      if (measured) alloc_plain += a1 - a0;
    };
    // Alternate which loop runs first, so that none always finds the caches warmed by another.
    if (k % 2 == 0) {
      engine_step();
      if (plain) plain_step();
      if (hand) hand_step();
    } else {
      if (hand) hand_step();
      if (plain) plain_step();
      engine_step();
    }
    if (plain) {
      for (int a = 0; a < axes; ++a)
        if (!(std::fabs(r_engine[a] - r_plain[a]) <= 1e-9 * (1 + std::fabs(r_engine[a])))) ++report.plain_mismatches;
      if (measured) t_plain.push_back(us_plain);
    }

    if (status == StepStatus::firing_cap) ++report.firing_cap_samples;
    if (status == StepStatus::fault) ++report.fault_samples;
    int it_e = 0, it_h = 0;
    for (int a = 0; a < axes; ++a) it_e += controller->report(a).iterations;
    if (hand) {
      for (int a = 0; a < axes; ++a) {
        it_h += hand->iterations(a);
        const double diff = std::fabs(r_engine[a] - r_hand[a]);
        report.max_reference_difference = std::max(report.max_reference_difference, std::isnan(diff) ? 1e300 : diff);
        if (!(diff <= 1e-9 * (1 + std::fabs(r_engine[a])))) ++report.reference_mismatches;
      }
      if (it_h != it_e || hand->last_firings() != controller->last_firings() ||
          hand->last_predictions() != controller->last_predictions())
        ++report.firing_mismatches;
    }
    if (measured) {
      t_engine.push_back(us_engine);
      iterations_engine += it_e;
      firings_engine += controller->last_firings();
      predictions_engine += controller->last_predictions();
      report.engine.iterations_max = std::max(report.engine.iterations_max, it_e);
      report.engine.firings_max = std::max(report.engine.firings_max, controller->last_firings());
      if (hand) {
        t_hand.push_back(us_hand);
        iterations_hand += it_h;
        firings_hand += hand->last_firings();
        predictions_hand += hand->last_predictions();
        report.hand_written.iterations_max = std::max(report.hand_written.iterations_max, it_h);
        report.hand_written.firings_max = std::max(report.hand_written.firings_max, static_cast<int>(hand->last_firings()));
      }
    }
    if (dump.is_open()) {
      const auto& s = static_cast<const ArxServoState&>(*state);
      dump << k << ' ' << s.y[0] << ' ' << s.y[1] << ' ' << s.u[0] << ' ' << s.u[1] << ' ' << desired[0] << ' '
           << target[0] << ' ' << r_engine[0] << ' ' << it_e << '\n';
    }
    plant->step(*state, r_engine.data());
  }

  report.measured = static_cast<long>(t_engine.size());
  const double n = std::max<double>(1.0, static_cast<double>(report.measured));
  auto fill = [&](LoopFigures& f, std::vector<double>& times, std::size_t allocations, long it, long fi, long pr) {
    f.us_per_step = percentiles(times);
    f.allocations = allocations;
    f.allocations_per_step = static_cast<double>(allocations) / n;
    f.iterations_per_step = static_cast<double>(it) / n;
    f.firings_per_step = static_cast<double>(fi) / n;
    f.predictions_per_step = static_cast<double>(pr) / n;
  };
  fill(report.engine, t_engine, alloc_engine, iterations_engine, firings_engine, predictions_engine);
  if (plain) {
    report.plain.us_per_step = percentiles(t_plain);
    report.plain.allocations = alloc_plain;
    report.plain.allocations_per_step = static_cast<double>(alloc_plain) / n;
    report.ratio_to_plain = report.engine.us_per_step.median / report.plain.us_per_step.median;
  }
  if (hand) {
    fill(report.hand_written, t_hand, alloc_hand, iterations_hand, firings_hand, predictions_hand);
    report.ratio_median = report.engine.us_per_step.median / report.hand_written.us_per_step.median;
    report.ratio_mean = report.engine.us_per_step.mean / report.hand_written.us_per_step.mean;
  }
  return report;
}

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) { out += ' '; continue; }
    out += c;
  }
  return out + "\"";
}
void loop_json(std::ostream& o, const LoopFigures& f, const char* indent) {
  o << "{\n" << indent << "  \"us_per_step\": {\"median\": " << num(f.us_per_step.median) << ", \"p99\": "
    << num(f.us_per_step.p99) << ", \"max\": " << num(f.us_per_step.max) << ", \"mean\": " << num(f.us_per_step.mean)
    << ", \"over_10us\": " << f.us_per_step.over_10us << ", \"over_50us\": " << f.us_per_step.over_50us << "},\n"
    << indent << "  \"allocations_per_step\": " << num(f.allocations_per_step) << ",\n"
    << indent << "  \"allocations\": " << f.allocations << ",\n"
    << indent << "  \"iterations_per_step\": " << num(f.iterations_per_step) << ",\n"
    << indent << "  \"iterations_max\": " << f.iterations_max << ",\n"
    << indent << "  \"firings_per_step\": " << num(f.firings_per_step) << ",\n"
    << indent << "  \"firings_max\": " << f.firings_max << ",\n"
    << indent << "  \"predictions_per_step\": " << num(f.predictions_per_step) << "\n"
    << indent << "}";
}
}  // namespace

std::string bench_json(const BenchReport& r) {
  std::ostringstream o;
  const LoopFigures& e = r.engine;
  o << "{\n"
    << "  \"scenario\": " << quoted(r.scenario) << ",\n"
    << "  \"rule_file\": " << quoted(r.rule_file) << ",\n"
    << "  \"predictor\": " << quoted(r.predictor) << ",\n"
    << "  \"axes\": " << r.axes << ",\n"
    << "  \"rules\": " << r.rules << ",\n"
    << "  \"irrelevant_rules\": " << r.irrelevant_rules << ",\n"
    << "  \"steps\": " << r.steps << ",\n"
    << "  \"warmup\": " << r.warmup << ",\n"
    << "  \"measured_steps\": " << r.measured << ",\n"
    << "  \"us_per_step\": {\"median\": " << num(e.us_per_step.median) << ", \"p99\": " << num(e.us_per_step.p99)
    << ", \"max\": " << num(e.us_per_step.max) << ", \"mean\": " << num(e.us_per_step.mean)
    << ", \"over_10us\": " << e.us_per_step.over_10us << ", \"over_50us\": " << e.us_per_step.over_50us << "},\n"
    << "  \"allocations_per_step\": " << num(e.allocations_per_step) << ",\n"
    << "  \"allocations\": " << e.allocations << ",\n"
    << "  \"allocations_counted\": " << (r.allocations_counted ? "true" : "false") << ",\n"
    << "  \"iterations_per_step\": " << num(e.iterations_per_step) << ",\n"
    << "  \"iterations_max\": " << e.iterations_max << ",\n"
    << "  \"firings_per_step\": " << num(e.firings_per_step) << ",\n"
    << "  \"firings_max\": " << e.firings_max << ",\n"
    << "  \"predictions_per_step\": " << num(e.predictions_per_step) << ",\n"
    << "  \"bounds\": {\"iterations_per_axis\": " << r.iteration_bound << ", \"firings_per_axis\": " << r.firing_bound
    << "},\n"
    << "  \"firing_cap_samples\": " << r.firing_cap_samples << ",\n"
    << "  \"fault_samples\": " << r.fault_samples << ",\n";
  if (r.has_hand_written) {
    o << "  \"hand_written\": ";
    loop_json(o, r.hand_written, "  ");
    o << ",\n"
      << "  \"ratio_to_hand_written\": " << num(r.ratio_median) << ",\n"
      << "  \"ratio_of_means\": " << num(r.ratio_mean) << ",\n"
      << "  \"agreement\": {\"max_reference_difference\": " << num(r.max_reference_difference)
      << ", \"reference_mismatches\": " << r.reference_mismatches << ", \"count_mismatches\": " << r.firing_mismatches
      << "},\n";
  } else {
    o << "  \"hand_written\": null,\n  \"hand_written_absent\": " << quoted(r.hand_written_absent) << ",\n"
      << "  \"ratio_to_hand_written\": null,\n";
  }
  if (r.has_plain)
    o << "  \"without_irrelevant_rules\": {\"us_per_step\": {\"median\": " << num(r.plain.us_per_step.median)
      << ", \"p99\": " << num(r.plain.us_per_step.p99) << ", \"max\": " << num(r.plain.us_per_step.max)
      << ", \"mean\": " << num(r.plain.us_per_step.mean) << "}, \"allocations\": " << r.plain.allocations
      << ", \"reference_mismatches\": " << r.plain_mismatches << "},\n"
      << "  \"ratio_to_without_irrelevant_rules\": " << num(r.ratio_to_plain) << ",\n";
  o << "  \"load_ms\": " << num(r.load_ms) << ",\n";
  if (r.runner_steps > 0)
    o << "  \"runner\": {\"steps\": " << r.runner_steps << ", \"seconds\": " << num(r.runner_seconds)
      << ", \"samples_per_second\": " << num(r.runner_samples_per_second) << "}\n";
  else
    o << "  \"runner\": null\n";
  o << "}";
  return o.str();
}

void print_bench_table(std::ostream& out, const BenchReport& r) {
  out << "scenario " << r.scenario << " (" << r.predictor << " predictor, " << r.axes << " axis" << (r.axes > 1 ? "es" : "")
      << ", " << r.rules << " rules";
  if (r.irrelevant_rules) out << " of which " << r.irrelevant_rules << " irrelevant";
  out << "), " << r.measured << " steps measured after " << r.warmup << " of warm-up\n\n";
  out << std::fixed << std::setprecision(3);
  auto row = [&](const char* name, const LoopFigures& f) {
    out << std::left << std::setw(14) << name << std::right << std::setw(10) << f.us_per_step.median << std::setw(10)
        << f.us_per_step.p99 << std::setw(10) << f.us_per_step.max << std::setw(10) << f.us_per_step.mean << std::setw(12)
        << f.allocations_per_step << std::setw(12) << f.iterations_per_step << std::setw(10) << f.firings_per_step << "\n";
  };
  out << std::left << std::setw(14) << "loop" << std::right << std::setw(10) << "median" << std::setw(10) << "p99"
      << std::setw(10) << "max" << std::setw(10) << "mean" << std::setw(12) << "allocs/step" << std::setw(12)
      << "iter/step" << std::setw(10) << "fire/step" << "\n";
  out << std::left << std::setw(14) << "" << std::right << std::setw(40) << "(us per control step)" << "\n";
  row("engine", r.engine);
  if (r.has_hand_written) {
    row("hand-written", r.hand_written);
    out << "\nratio engine / hand-written: " << std::setprecision(2) << r.ratio_median << " (medians), " << r.ratio_mean
        << " (means)\n";
    out << "agreement: max |r_engine - r_hand| = " << std::scientific << std::setprecision(2)
        << r.max_reference_difference << std::fixed << ", " << r.reference_mismatches << " reference and "
        << r.firing_mismatches << " count mismatches\n";
  } else {
    out << "\nno hand-written comparison: " << r.hand_written_absent << "\n";
  }
  if (r.has_plain)
    out << std::fixed << std::setprecision(3) << "without the irrelevant rules, side by side: " << r.plain.us_per_step.median
        << " us per step (median); ratio " << std::setprecision(2) << r.ratio_to_plain << ", " << r.plain_mismatches
        << " references differ\n";
  if (!r.allocations_counted) out << "(allocations not counted: no allocation hook in this binary)\n";
  out << std::setprecision(3) << "rule file loads in " << r.load_ms << " ms (median)\n";
  if (r.runner_steps > 0)
    out << "scenario runner end to end: " << std::setprecision(0) << r.runner_samples_per_second << " samples/s ("
        << r.runner_steps << " steps in " << std::setprecision(4) << r.runner_seconds << " s)\n";
}

std::vector<std::string> check_counts(const BenchReport& r) {
  std::vector<std::string> problems;
  auto say = [&](const std::string& s) { problems.push_back(s); };
  if (!r.allocations_counted) say("allocations were not counted (no allocation hook)");
  if (r.engine.allocations != 0)
    say(std::to_string(r.engine.allocations) + " heap allocations in " + std::to_string(r.measured) +
        " control steps after warm-up (expected 0)");
  if (r.engine.iterations_max > r.iteration_bound * r.axes)
    say("a step took " + std::to_string(r.engine.iterations_max) + " iterations (bound " +
        std::to_string(r.iteration_bound * r.axes) + ")");
  if (r.engine.firings_max > r.firing_bound * r.axes)
    say("a step took " + std::to_string(r.engine.firings_max) + " firings (bound " +
        std::to_string(r.firing_bound * r.axes) + ")");
  if (r.firing_cap_samples || r.fault_samples)
    say(std::to_string(r.firing_cap_samples) + " samples hit the firing cap, " + std::to_string(r.fault_samples) +
        " faulted");
  if (r.has_plain && r.plain_mismatches)
    say(std::to_string(r.plain_mismatches) + " references differ from those of the rule base without the irrelevant rules");
  if (r.has_plain && r.plain.allocations)
    say(std::to_string(r.plain.allocations) + " heap allocations in the rule base without the irrelevant rules");
  if (r.has_hand_written) {
    if (r.reference_mismatches)
      say(std::to_string(r.reference_mismatches) + " references differ from the hand-written search's");
    if (r.firing_mismatches)
      say(std::to_string(r.firing_mismatches) + " samples where firings, iterations or predictions differ from the "
          "hand-written search's");
  }
  return problems;
}

}  // namespace kbc::bench
