// A host program that embeds kbc the way a real-time application would: it owns its plant and its
// sampling loop, and calls the knowledge-based controller once per sample to choose the reference
// it hands to its own servo. Built against the *installed* package (find_package(kbc CONFIG)) by the
// test suite; tests/host/README.md walks through it.
//
//   kbc_host [RULES.yaml]      (default: the rule base installed with kbc, share/kbc/rules/paper.yaml)
//
// Exit status: 0 when the controller improved the mean-square tracking error on every axis, 1 when
// it did not, 2 when the rule base or the controller could not be built.
#include <kbc/control/controller.hpp>
#include <kbc/predictors/self_tuning.hpp>
#include <kbc/rules/compiled.hpp>
#include <kbc/rules/rule_base.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

// paper.yaml compiled to C++ when this host was built (CMakeLists.txt: kbc_compile_rules). The engine
// runs it for the very rule base it came from, at compiled speed, and interprets any other (an edit).
extern const kbc::CompiledRuleBase paper_rules;

namespace {

constexpr int kAxes = 2;
constexpr long kSteps = 300;
constexpr double kPi = 3.14159265358979323846;

// The host's own lower-level loop, untouched by kbc: a first-order lag y(k+1) = a y(k) + b u(k) under
// a proportional servo u(k) = kp (r(k) - y(k)). Its steady-state gain is below 1, so with r = Xd it
// lags and undershoots the desired trajectory; kbc may only change r.
struct LagServo {
  double a, b, kp;
  double y = 0.0;  // at rest
  void step(double r) {
    const double u = kp * (r - y);
    y = a * y + b * u;
  }
};

// The desired trajectory of each axis: two sinusoids.
double desired(int axis, long k) {
  const double t = static_cast<double>(k);
  return axis == 0 ? 10.0 * std::sin(2 * kPi * t / 60.0) : 5.0 * std::cos(2 * kPi * t / 90.0);
}

std::vector<LagServo> make_plants() { return {{0.9, 0.1, 2.0}, {0.8, 0.3, 1.0}}; }

// The rule base declares `ask_operator(axis, side, bound)`: what the operator answers when a search
// keeps hitting a bound. This host has no operator, so it doubles the bound and counts the requests.
// Host functions run inside Controller::step(): no allocation, no locks, no exceptions.
long operator_requests = 0;
double ask_operator(const double* args, int /*count*/) {
  ++operator_requests;
  return 2.0 * args[2];
}

// Builds a controller for kAxes axes from a loaded rule base; nullptr (diagnostics printed) on error.
std::unique_ptr<kbc::Controller> make_controller(const std::shared_ptr<const kbc::RuleBase>& rules, double eps,
                                                 bool use_compiled = true) {
  // Parameters start at the rule base's defaults; set the ones this host tunes, by name.
  std::vector<kbc::ParameterValue> parameters = rules->default_parameters();
  if (auto i = rules->find_parameter("eps")) parameters[*i].value = eps;

  // The self-tuning predictor identifies each closed loop online (first order here).
  kbc::SelfTuningOptions predictor_options;
  predictor_options.output_order = 1;
  predictor_options.input_order = 1;
  predictor_options.horizon = 1;
  auto predictor = std::make_shared<kbc::SelfTuningPredictor>(kAxes, predictor_options);

  kbc::ControllerOptions options;
  options.functions.emplace_back("ask_operator", ask_operator);
  if (use_compiled) options.engine.compiled = {&paper_rules};  // used if `rules` is the paper.yaml it came from
  kbc::Diagnostics diagnostics;
  auto controller = kbc::Controller::create(rules, predictor, kAxes, parameters, options, diagnostics);
  std::fputs(diagnostics.format().c_str(), stderr);  // errors (then nullptr) or warnings
  // Record which rules fire, on which facts: the buffers are allocated here, never in step(). The
  // trace then always holds the firings of the last step.
  if (controller) controller->engine().set_tracing(true);
  return controller;
}

// One run of kSteps samples; `controller` null for the baseline (Xr = Xd). Returns MS per axis over
// k = 1..T, as README.md defines it. With a controller, reloads the rule base at k = T/2.
std::vector<double> run(std::unique_ptr<kbc::Controller>& controller, const std::string& rules_path,
                        bool use_compiled = true) {
  std::vector<LagServo> plants = make_plants();
  double y[kAxes], xd[kAxes], target[kAxes], xr[kAxes], square_error[kAxes] = {};
  long iterations = 0, searched = 0;
  for (long k = 0; k <= kSteps; ++k) {
    for (int a = 0; a < kAxes; ++a) {
      y[a] = plants[a].y;  // measure X(k)
      if (k > 0) square_error[a] += (y[a] - desired(a, k)) * (y[a] - desired(a, k));
    }
    if (k == kSteps) break;
    for (int a = 0; a < kAxes; ++a) {
      xd[a] = desired(a, k);
      target[a] = desired(a, k + 1);  // Xd(k + d), d = the predictor's horizon
      xr[a] = xd[a];
    }
    if (controller) {
      if (k == kSteps / 2) {
        // Reload between two samples (e.g. the knowledge engineer edited the file): load and build
        // the new controller first, and switch only if both succeed. A broken file leaves the running
        // controller as it is. The new controller's predictor starts afresh and warms up again.
        // (Loading allocates: a real-time host does this on another thread and swaps the pointer.)
        kbc::Diagnostics broken_diagnostics;
        auto broken = kbc::RuleBase::load_string("rules: [", "edited.yaml", broken_diagnostics);
        std::printf("reload of a broken edit: %s (%zu diagnostics), the running controller stays\n",
                    broken ? "loaded?!" : "rejected", broken_diagnostics.items().size());
        kbc::Diagnostics diagnostics;
        if (auto rules = kbc::RuleBase::load_file(rules_path, diagnostics)) {
          if (auto fresh = make_controller(rules, 0.005, use_compiled)) {
            controller = std::move(fresh);
            std::printf("reloaded %s at k = %ld with eps = 0.005\n", rules_path.c_str(), k);
          }
        } else {
          std::fputs(diagnostics.format().c_str(), stderr);
        }
      }
      const kbc::StepStatus status = controller->step({k, y, xd, target}, xr);  // never throws
      if (k == 100) {                                                           // what the rules did in this sample
        const kbc::Engine& engine = controller->engine();
        std::printf("k = %ld: step %s, %d firings:", k, kbc::to_string(status), controller->last_firings());
        for (const kbc::Firing& f : engine.trace().firings())
          std::printf(" %s", engine.rules().rules[f.rule].name.c_str());
        std::printf("\n");
      }
      for (int a = 0; a < kAxes; ++a) {
        const kbc::AxisReport& report = controller->report(a);  // reference, augment c, iterations, e
        if (!report.passed_through) {
          iterations += report.iterations;
          ++searched;
        }
      }
    }
    for (int a = 0; a < kAxes; ++a) plants[a].step(xr[a]);  // the servo gets Xr(k)
  }
  if (controller)
    std::printf("searched %ld axis-samples, %.2f iterations each, operator asked %ld times\n", searched,
                searched ? static_cast<double>(iterations) / static_cast<double>(searched) : 0.0, operator_requests);
  std::vector<double> ms(kAxes);
  for (int a = 0; a < kAxes; ++a) ms[a] = square_error[a] / static_cast<double>(kSteps);
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string rules_path = argc > 1 ? argv[1] : KBC_HOST_DEFAULT_RULES;

  // Load and compile the rule base once, outside the loop. Problems come back as diagnostics
  // (FILE:LINE:COL: error: ...), never half a rule base.
  kbc::Diagnostics diagnostics;
  std::shared_ptr<const kbc::RuleBase> rules = kbc::RuleBase::load_file(rules_path, diagnostics);
  if (!rules) {
    std::fputs(diagnostics.format().c_str(), stderr);
    return 2;
  }
  std::printf("rule base '%s' from %s: %zu rules\n", rules->name.c_str(), rules->source_file.c_str(),
              rules->rules.size());

  std::unique_ptr<kbc::Controller> controller = make_controller(rules, 0.01);
  if (!controller) return 2;
  const kbc::CompiledRuleBase* compiled = controller->engine().compiled();
  std::printf("compiled rules: %s\n", compiled ? compiled->name : "none, the rule base is interpreted");

  std::unique_ptr<kbc::Controller> none;
  const std::vector<double> baseline = run(none, rules_path);
  const std::vector<double> controlled = run(controller, rules_path);

  // The compiled rules compute what the interpreter computes, bit for bit, with this host's compiler too.
  std::unique_ptr<kbc::Controller> interpreted = make_controller(rules, 0.01, false);
  if (!interpreted) return 2;
  const std::vector<double> interpreted_ms = run(interpreted, rules_path, false);
  const bool agree = std::memcmp(controlled.data(), interpreted_ms.data(), sizeof(double) * kAxes) == 0;
  std::printf("compiled and interpreted rules: %s\n", agree ? "the same MS, bit for bit" : "DIFFERENT MS");
  if (!agree) return 1;

  bool improved = true;
  std::printf("%-6s %12s %12s %12s\n", "axis", "MS baseline", "MS kbc", "improvement");
  for (int a = 0; a < kAxes; ++a) {
    std::printf("%-6d %12.6g %12.6g %12.4g\n", a, baseline[a], controlled[a], baseline[a] / controlled[a]);
    if (!(controlled[a] < baseline[a])) improved = false;
  }
#ifdef KBC_HAVE_MUJOCO
  std::printf("built with kbc::mujoco (MujocoArm available)\n");
#endif
  if (!improved) std::printf("the knowledge-based controller did not improve MS on every axis\n");
  return improved ? 0 : 1;
}
