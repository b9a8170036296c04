// kbc explain: one sample's firings, proofs and values, or why a rule did not fire; several samples of one run,
// from a checkpoint, and what a copy of the controller with other parameters would have done at each.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/explain.hpp"
#include "kbc/sim/runner.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::cli {

namespace {

struct ExplainArgs {
  std::string scenario, axis = "0", why_not, resume;
  std::vector<std::string> sets, what_if;
  std::vector<std::string> step_lists;  // --step as given: each a sample or a comma list of them
  std::vector<long> steps;              // the samples to explain
  long run_steps = 0;                   // --steps
};

// --what-if NAME=VALUE, each a parameter of the rule base and a value it admits, all together as the rule base
// requires; nullopt after saying why.
std::optional<std::vector<std::pair<int, double>>> parse_what_if(const ExplainArgs& args, const Scenario& scenario) {
  std::vector<std::pair<int, double>> changes;
  std::vector<ParameterValue> values = scenario.parameters;
  for (const std::string& text : args.what_if) {
    const auto eq = text.find('=');
    const std::string name = text.substr(0, eq), value = eq == std::string::npos ? "" : text.substr(eq + 1);
    const auto index = scenario.rules->find_parameter(name);
    if (eq == std::string::npos || !index) {
      std::cerr << "kbc explain: --what-if " << text << ": ";
      if (eq == std::string::npos) std::cerr << "expected NAME=VALUE\n";
      else
        std::cerr << "the rule base has no parameter '" << name << "'"
                  << yaml::did_you_mean(name, yaml::names_of(scenario.rules->parameters)) << "\n";
      return std::nullopt;
    }
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(v)) {
      std::cerr << "kbc explain: --what-if " << text << ": the value must be a number, got '" << value << "'\n";
      return std::nullopt;
    }
    values[*index] = {v, {"--what-if " + text, 0, 0}};
    changes.emplace_back(*index, v);
  }
  Diagnostics diagnostics;
  if (!scenario.rules->check_parameters(values, diagnostics)) {  // its range, and the requirements (a0 < b0) together
    std::cerr << diagnostics.format();
    return std::nullopt;
  }
  return changes;
}

int explain(ExplainArgs args) {
  Diagnostics diagnostics;
  int failed = exit_ok;
  auto scenario = load_command_scenario(args.scenario, args.sets, args.run_steps, "explain", diagnostics, failed);
  if (!scenario) return failed;
  args.steps = samples_of(args.step_lists);
  std::sort(args.steps.begin(), args.steps.end());
  args.steps.erase(std::unique(args.steps.begin(), args.steps.end()), args.steps.end());
  if (args.steps.front() < 0 || args.steps.back() >= scenario->steps) {
    std::cerr << "kbc explain: --step must be between 0 and " << scenario->steps - 1 << "\n";
    return exit_usage;
  }
  ExplainRequest request;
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
  const auto changes = parse_what_if(args, *scenario);
  if (!changes) return exit_usage;
  RunOptions options;
  // --resume: the run goes on from a checkpoint of kbc run (the same scenario, --set and --steps) at or before
  // the first sample asked for.
  std::optional<Checkpoint> resume;
  if (!args.resume.empty()) {
    const auto hash = scenario_hash(args.scenario, args.sets, args.run_steps);
    if (!(resume =
              read_checkpoint(args.resume, checkpoint_key(*scenario, hash.value_or(0)), scenario->steps, diagnostics)))
      return exit_for(diagnostics);
    if (resume->sample > args.steps.front()) {
      std::cerr << "kbc explain: --resume " << args.resume << ": the checkpoint goes on from sample " << resume->sample
                << ", after --step " << args.steps.front() << ": explain samples from " << resume->sample
                << " on, or resume an earlier checkpoint\n";
      return exit_usage;
    }
    options.resume = [&](RunSnapshot& snapshot, Diagnostics& d) { return restore_checkpoint(*resume, snapshot, d); };
  }
  // The run ends after the last sample asked for: without a checkpoint to resume (whose series are of the
  // whole run), it runs and keeps only the samples up to there (--steps 100000000 --step 5 kept ~95 bytes
  // for each of 10^8 samples). The samples up to there are the same: Xd and the plant are functions of k.
  if (!resume) scenario->steps = args.steps.back() + 1;
  auto asked = [&](long k) { return std::binary_search(args.steps.begin(), args.steps.end(), k); };
  // --what-if: a clone of the controller, made just before an asked sample, its parameters changed and stepped
  // on the same input; the run's own controller is left as it was. Cloning allocates: it is done between
  // two steps, never in one.
  std::unique_ptr<Controller> what_if;
  bool uncopyable = false;
  std::vector<double> what_if_references(static_cast<std::size_t>(scenario->subsystem->axes()));
  options.stop_after = args.steps.back();
  options.before_step = [&](long k, Controller& c) {
    if (asked(k)) c.engine().set_tracing(true);
  };
  if (!changes->empty())
    options.about_to_step = [&](const SampleInput& input, Controller& c) {
      if (!asked(input.k)) return;
      what_if = c.clone();
      if (!what_if) {
        uncopyable = true;
        return;
      }
      for (const auto& [index, value] : *changes) what_if->engine().set_parameter(index, value);
      what_if->engine().set_tracing(true);
      what_if->step(input, what_if_references.data());
    };
  const std::string axis_name = scenario->subsystem->axis_name(request.axis);
  options.after_step = [&](long k, Controller& c) {
    if (!asked(k)) return;
    const auto& xd = *scenario->trajectory;
    const double desired = xd.value(request.axis, k), target = xd.value(request.axis, k + scenario->predictor.horizon);
    request.step = k;
    if (k != args.steps.front()) std::cout << "\n";
    explain_sample(std::cout, c, request, axis_name, desired, target, c.last_output(request.axis));
    c.engine().set_tracing(false);
    if (!what_if) return;
    std::cout << "what if";
    for (const std::string& text : args.what_if) std::cout << " " << text;
    std::cout << " (a copy of the controller stepped on the same input; the run goes on unchanged):\n";
    explain_sample(std::cout, *what_if, request, axis_name, desired, target, what_if->last_output(request.axis));
    what_if.reset();
  };
  if (!run_scenario(*scenario, options, diagnostics)) return exit_for(diagnostics);
  if (uncopyable) {
    std::cerr << "kbc explain: --what-if: the predictor " << scenario->predictor.type
              << " cannot copy its state, so the controller cannot be cloned\n";
    return exit_usage;
  }
  return exit_ok;
}

}  // namespace

void add_explain_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExplainArgs>();
  auto* cmd =
      app.add_subcommand("explain", "Explain one sample: the firings, proofs and values, or why a rule did not fire");
  cmd->footer(
      "Examples:\n  kbc explain scenarios/paper_linear_sine.yaml --step 150\n"
      "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --why-not timeout\n"
      "  kbc explain scenarios/paper_linear_sine.yaml --step 150 --set controller.parameters.learn_start=1\n"
      "  kbc explain scenarios/paper_linear_sine.yaml --step 150,300 --what-if eps=0.001\n"
      "  kbc explain scenarios/paper_linear_noise.yaml --resume out/noise.ckpt --step 1600\n"
      "Several --step (or a list) are explained in order, from one run. --what-if NAME=VALUE (repeatable, all\n"
      "together) adds to each sample what a copy of the controller, cloned just before it with those\n"
      "parameters, would have done on the same input; the run and its explanations are those without it.\n"
      "--resume FILE starts from a checkpoint of kbc run (the same scenario, --set and --steps) at or before\n"
      "the first --step instead of replaying from sample 0.\n"
      "Exit codes: 0 ok, 64 usage (also a --step, --axis, --why-not or --what-if the scenario does not have,\n"
      "a checkpoint after the first --step, a predictor that cannot be copied for --what-if), 65 an invalid\n"
      "scenario, rule, trajectory or checkpoint file (also a checkpoint of another scenario, --set, --steps\n"
      "or rule base), 66 a file is missing, 70 internal error");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--step", args->step_lists, "The sample k to explain (repeatable, or a list: 100,200)")
      ->required()
      ->check(sample_list())
      ->allow_extra_args(false);
  cmd->add_option("--axis", args->axis, "Axis name or index (default 0)");
  cmd->add_option("--why-not", args->why_not, "Explain why this rule did not fire");
  cmd->add_option("--what-if", args->what_if,
                  "Also explain each sample on a copy of the controller with parameter NAME=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--resume", args->resume, "Start from a checkpoint of kbc run --checkpoint instead of sample 0")
      ->check(file_name());
  cmd->add_option("--set", args->sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");
  cmd->add_option("--steps", args->run_steps,
                  "Number of samples (overrides the scenario's steps; as the checkpoint's run)")
      ->check(steps_value());
  cmd->callback([args, &exit_code] { exit_code = explain(*args); });
}

}  // namespace kbc::cli
