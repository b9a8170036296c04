// The C++ host loop that test_controller.py writes again in Python: tests/host's two lag servos under
// the paper's rules and a self-tuning predictor, without the reload. Prints the MS of each axis to the
// last bit and, with a repeat count, the mean time of Controller::step (for python/tests/step_overhead.py).
//
//   kbc_python_reference_loop RULES.yaml [REPEATS]
#include <kbc/control/controller.hpp>
#include <kbc/predictors/self_tuning.hpp>
#include <kbc/rules/rule_base.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

namespace {

constexpr int kAxes = 2;
constexpr long kSteps = 300;
constexpr double kPi = 3.14159265358979323846;

struct LagServo {
  double a, b, kp;
  double y = 0.0;
  void step(double r) {
    const double u = kp * (r - y);
    y = a * y + b * u;
  }
};

double desired(int axis, long k) {
  const double t = static_cast<double>(k);
  return axis == 0 ? 10.0 * std::sin(2 * kPi * t / 60.0) : 5.0 * std::cos(2 * kPi * t / 90.0);
}

double ask_operator(const double* args, int /*count*/) { return 2.0 * args[2]; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s RULES.yaml [REPEATS]\n", argv[0]);
    return 64;
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 1;
  kbc::Diagnostics diagnostics;
  auto rules = kbc::RuleBase::load_file(argv[1], diagnostics);
  if (!rules) {
    std::fputs(diagnostics.format().c_str(), stderr);
    return 65;
  }
  double seconds = 0;
  long steps = 0;
  std::vector<double> ms(kAxes);
  for (int repeat = 0; repeat < repeats; ++repeat) {
    std::vector<kbc::ParameterValue> parameters = rules->default_parameters();
    parameters[*rules->find_parameter("eps")].value = 0.01;
    kbc::SelfTuningOptions predictor_options;
    predictor_options.output_order = 1;
    predictor_options.input_order = 1;
    predictor_options.horizon = 1;
    auto predictor = std::make_shared<kbc::SelfTuningPredictor>(kAxes, predictor_options);
    kbc::ControllerOptions options;
    options.functions.emplace_back("ask_operator", ask_operator);
    auto controller = kbc::Controller::create(rules, predictor, kAxes, parameters, options, diagnostics);
    if (!controller) {
      std::fputs(diagnostics.format().c_str(), stderr);
      return 65;
    }
    std::vector<LagServo> plants = {{0.9, 0.1, 2.0}, {0.8, 0.3, 1.0}};
    double y[kAxes], xd[kAxes], target[kAxes], xr[kAxes], square_error[kAxes] = {};
    for (long k = 0; k <= kSteps; ++k) {
      for (int a = 0; a < kAxes; ++a) {
        y[a] = plants[a].y;
        if (k > 0) square_error[a] += (y[a] - desired(a, k)) * (y[a] - desired(a, k));
      }
      if (k == kSteps) break;
      for (int a = 0; a < kAxes; ++a) {
        xd[a] = desired(a, k);
        target[a] = desired(a, k + 1);
      }
      const auto start = std::chrono::steady_clock::now();
      controller->step({k, y, xd, target}, xr);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++steps;
      for (int a = 0; a < kAxes; ++a) plants[a].step(xr[a]);
    }
    for (int a = 0; a < kAxes; ++a) ms[a] = square_error[a] / static_cast<double>(kSteps);
  }
  for (int a = 0; a < kAxes; ++a) std::printf("ms %d %.17g\n", a, ms[a]);
  std::printf("step_us %.3f\n", 1e6 * seconds / static_cast<double>(steps));
  return 0;
}
