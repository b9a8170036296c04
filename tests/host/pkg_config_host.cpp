// The smallest host, built with nothing but `pkg-config --cflags --libs kbc` (run_host_test.cmake):
// loads a rule base, builds a controller and steps it. Exit 0 when it ran, 2 when it could not load.
#include <kbc/control/controller.hpp>
#include <kbc/predictors/self_tuning.hpp>
#include <kbc/rules/rule_base.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

int main(int argc, char** argv) {
  if (argc < 2) return 64;
  kbc::Diagnostics diagnostics;
  auto rules = kbc::RuleBase::load_file(argv[1], diagnostics);
  if (!rules) {
    std::fputs(diagnostics.format().c_str(), stderr);
    return 2;
  }
  auto predictor = std::make_shared<kbc::SelfTuningPredictor>(1, kbc::SelfTuningOptions{});
  kbc::ControllerOptions options;
  options.functions.emplace_back("ask_operator", [](const double* args, int) { return 2 * args[2]; });
  auto controller = kbc::Controller::create(rules, predictor, 1, rules->default_parameters(), options, diagnostics);
  if (!controller) {
    std::fputs(diagnostics.format().c_str(), stderr);
    return 2;
  }
  double y = 0, xr = 0;
  for (long k = 0; k < 50; ++k) {
    const double xd = std::sin(0.1 * static_cast<double>(k)), target = std::sin(0.1 * static_cast<double>(k + 1));
    controller->step({k, &y, &xd, &target}, &xr);
    y = 0.5 * y + 0.4 * xr;
  }
  std::printf("pkg-config host: %zu rules, 50 samples stepped\n", rules->rules.size());
  return 0;
}
