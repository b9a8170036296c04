// kbc explain: one sample's firings, proofs and values, or why a rule did not fire.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kbc/sim/explain.hpp"
#include "kbc/sim/runner.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::cli {

namespace {

struct ExplainArgs {
  std::string scenario, axis = "0", why_not;
  std::vector<std::string> sets;
  long step = 0;
};

int explain(const ExplainArgs& args) {
  Diagnostics diagnostics;
  int failed = exit_ok;
  auto scenario = load_command_scenario(args.scenario, args.sets, 0, "explain", diagnostics, failed);
  if (!scenario) return failed;
  if (args.step < 0 || args.step >= scenario->steps) {
    std::cerr << "kbc explain: --step must be between 0 and " << scenario->steps - 1 << "\n";
    return exit_usage;
  }
  ExplainRequest request;
  request.step = args.step;
  request.axis = -1;
  std::vector<std::string> axis_names;
  for (int a = 0; a < scenario->subsystem->axes(); ++a) {
    axis_names.push_back(scenario->subsystem->axis_name(a));
    if (axis_names.back() == args.axis || std::to_string(a) == args.axis) request.axis = a;
  }
  if (request.axis < 0) {
    std::string valid;
    for (std::size_t a = 0; a < axis_names.size(); ++a)
      valid += (a ? ", " : "") + axis_names[a] + " (" + std::to_string(a) + ")";
    std::cerr << "kbc explain: --axis: the scenario has no axis '" << args.axis << "'"
              << yaml::did_you_mean(args.axis, axis_names) << "; its axes: " << valid << "\n";
    return exit_usage;
  }
  if (!args.why_not.empty()) {
    if (!scenario->rules->find_rule(args.why_not)) {
      std::vector<std::string> rule_names;
      for (const auto& rule : scenario->rules->rules) rule_names.push_back(rule.name);
      std::cerr << "kbc explain: --why-not: the rule base has no rule '" << args.why_not << "'"
                << yaml::did_you_mean(args.why_not, rule_names) << "\n";
      return exit_usage;
    }
    request.why_not = args.why_not;
  }
  RunOptions options;
  options.stop_after = args.step;
  options.before_step = [&](long k, Controller& c) { if (k == args.step) c.engine().set_tracing(true); };
  options.after_step = [&](long k, Controller& c) {
    if (k != args.step) return;
    const auto& xd = *scenario->trajectory;
    explain_sample(std::cout, c, request, scenario->subsystem->axis_name(request.axis), xd.value(request.axis, k),
                   xd.value(request.axis, k + scenario->predictor.horizon), c.last_output(request.axis));
  };
  if (!run_scenario(*scenario, options, diagnostics)) return exit_for(diagnostics);
  return exit_ok;
}

}  // namespace

void add_explain_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExplainArgs>();
  auto* cmd = app.add_subcommand("explain", "Explain one sample: the firings, proofs and values, or why a rule did not fire");
  cmd->footer("Examples:\n  kbc explain scenarios/paper_linear_sine.yaml --step 150\n"
              "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --why-not timeout\n"
              "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --set controller.parameters.learn_start=1\n"
              "Exit codes: 0 ok, 64 usage (also a --step, --axis or --why-not the scenario does not have), 65 an\n"
              "invalid scenario, rule or trajectory file, 66 a file is missing, 70 internal error");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--step", args->step, "The sample k to explain")->required();
  cmd->add_option("--axis", args->axis, "Axis name or index (default 0)");
  cmd->add_option("--why-not", args->why_not, "Explain why this rule did not fire");
  cmd->add_option("--set", args->sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");
  cmd->callback([args, &exit_code] { exit_code = explain(*args); });
}

}  // namespace kbc::cli
