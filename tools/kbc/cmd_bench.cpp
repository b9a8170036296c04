// kbc bench: the cost of the control step, side by side with a hand-written search.
#include <iostream>
#include <memory>

#include "bench.hpp"
#include "commands.hpp"

namespace kbc::cli {

namespace {

struct BenchArgs {
  std::string scenario, format = "text", dump;
  std::vector<std::string> sets;
  long steps = 0, warmup = -1;
  int axes = 0, irrelevant = 0;
  bool check = false, no_hand = false, no_runner = false, realtime = false, no_floor = false;
};

int bench(const BenchArgs& args) {
  auto overrides = parse_overrides(args.sets, "bench");
  if (!overrides) return exit_usage;
  Diagnostics diagnostics;
  auto scenario = load_scenario(args.scenario, *overrides, diagnostics);
  if (!scenario) return exit_for(diagnostics);
  std::cerr << diagnostics.format();  // warnings
  bench::BenchOptions options;
  options.steps = args.steps;
  options.warmup = args.warmup;
  options.axes = args.axes;
  options.irrelevant = args.irrelevant;
  options.hand_written = !args.no_hand;
  options.runner = !args.no_runner;
  options.dump_path = args.dump;
  options.realtime = args.realtime;
  options.machine_floor = !args.no_floor;
  Diagnostics run_diagnostics;
  auto report = bench::run_bench(*scenario, options, run_diagnostics);
  if (!report) return exit_for(run_diagnostics);
  for (const auto& warning : report->realtime.warnings) std::cerr << "warning: " << warning << "\n";
  if (args.format == "json") std::cout << bench::bench_json(*report) << "\n";
  else bench::print_bench_table(std::cout, *report);
  if (!args.check) return exit_ok;
  const auto problems = bench::check_counts(*report);
  for (const auto& p : problems) std::cerr << args.scenario << ": check failed: " << p << "\n";
  return problems.empty() ? exit_ok : exit_failed;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "Measure the control step: the rule engine vs a hand-written search");
  cmd->footer(
      "Per control step (predictor update + the whole rule-based search + the reference): median, p99 and max\n"
      "time in us, search iterations, rule firings and heap allocations after warm-up; the same for a\n"
      "hand-written C++ search run in the same process on the same samples, and the ratio engine / hand-written;\n"
      "and the machine floor, about 1 us of plain arithmetic timed in the same loop: what this machine does to\n"
      "any step of that length (a max or a count of steps over 50 us that the floor shows too is the machine's).\n"
      "Times are for reading; --check checks counts only (exit 1 on allocations, counts out of bounds or a\n"
      "disagreement with the hand-written search).\n"
      "Examples:\n"
      "  kbc bench scenarios/paper_linear_sine.yaml --set predictor.type=oracle --set trajectory.amplitude=10 \\\n"
      "      --set trajectory.period=100 --steps 20000 --format json\n"
      "  kbc bench scenarios/paper_linear_sine.yaml --axes 8 --no-runner\n"
      "  kbc bench scenarios/paper_linear_sine.yaml --irrelevant 100 --no-runner\n"
      "  kbc bench scenarios/paper_linear_step.yaml --check\n"
      "  kbc bench scenarios/paper_linear_sine.yaml --set predictor.type=oracle --steps 1000000 --realtime "
      "--no-runner\n"
      "Exit codes: 0 ok, 1 --check failed, 64 usage, 65 an invalid scenario or rule file (also a --dump that\n"
      "cannot be written), 66 a file is missing, 70 internal error");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--set", args->sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");
  cmd->add_option("--steps", args->steps, "Number of samples (overrides the scenario's steps)")->check(steps_value());
  cmd->add_option("--warmup", args->warmup, "Steps run before measuring (default min(100, steps/10))")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--axes", args->axes, "Run that many independent copies of the subsystem's axes")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--irrelevant", args->irrelevant,
                  "Add F times the rule count of rules that never match (other templates, groups, numeric bands)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--dump", args->dump, "Write every sample (plant state, desired, target, reference) to this file");
  cmd->add_flag("--no-hand-written", args->no_hand, "Do not run the hand-written search");
  cmd->add_flag("--no-runner", args->no_runner, "Do not time the scenario runner end to end");
  cmd->add_flag("--no-machine-floor", args->no_floor,
                "Do not time the machine floor (about 1 us of arithmetic per step, timed in the same loop)");
  cmd->add_flag("--realtime", args->realtime,
                "Measure locked in memory (mlockall), pinned to one CPU, under SCHED_FIFO; needs root or CAP_SYS_NICE");
  cmd->add_flag("--check", args->check, "Exit 1 unless the counts hold (0 allocations, bounds, agreement)");
  cmd->add_option("--format", args->format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = bench(*args); });
}

}  // namespace kbc::cli
