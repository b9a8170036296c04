// kbc run: the baseline and the controlled loop of a scenario, side by side.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "learned.hpp"
#include "watch.hpp"

#include <chrono>
#include <thread>
#include "plots.hpp"
#include "report.hpp"
#include "runner.hpp"

namespace kbc::cli {

namespace {

struct RunArgs {
  std::string scenario, out_dir, format = "text", save_learned, load_learned;
  std::vector<std::string> sets;
  long steps = 0;
  bool watch = false;
  double pace = 0;  // seconds per sample; 0: as fast as it goes
};

int run(const RunArgs& args) {
  Diagnostics diagnostics;
  int failed = exit_ok;
  auto scenario = load_command_scenario(args.scenario, args.sets, args.steps, "run", diagnostics, failed);
  if (!scenario) return failed;
  std::cerr << diagnostics.format();  // warnings
  spdlog::info("scenario {}: {} steps, rule base {}", scenario->name, scenario->steps, scenario->rules->source_file);
  RunOptions options;
  std::optional<LearnedKnowledge> learned;
  if (!args.load_learned.empty()) {
    learned = load_learned(args.load_learned, *scenario->rules, scenario->subsystem->axes(), diagnostics);
    if (!learned) return exit_for(diagnostics);
    options.before_step = [&](long k, Controller& c) { if (k == 0) apply_learned(*learned, c); };
  }
  std::optional<RuleWatcher> watcher;
  if (args.watch) watcher.emplace(scenario->rules->source_file);
  if (args.watch || args.pace > 0 || learned) {
    auto load_at_start = options.before_step;
    options.before_step = [&, load_at_start](long k, Controller& c) {
      if (load_at_start) load_at_start(k, c);
      if (args.pace > 0 && k > 0) std::this_thread::sleep_for(std::chrono::duration<double>(args.pace));
      if (watcher) watcher->poll(c, k, std::cerr);
    };
  }
  std::string save_error;
  bool saved = true;
  if (!args.save_learned.empty())
    options.after_run = [&](Controller& c) { saved = save_learned(args.save_learned, c, scenario->parameters, save_error); };
  auto report = run_scenario(*scenario, options, diagnostics);
  if (!report) return exit_for(diagnostics);
  if (watcher)
    std::cerr << "kbc run --watch: " << report->steps << " samples run, " << watcher->accepted() << " reloads accepted, "
              << watcher->rejected() << " rejected\n";
  if (!saved) {
    std::cerr << args.save_learned << ": error: " << save_error << "\n";
    return exit_cannot_create;
  }
  if (args.format == "json") std::cout << summary_json(*report) << "\n";
  else print_summary_table(std::cout, *report);
  if (!args.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.out_dir, ec);
    std::ofstream summary(args.out_dir + "/summary.json"), trace(args.out_dir + "/trace.csv");
    if (ec || !summary || !trace) {
      std::cerr << args.out_dir << ": error: cannot write the output directory\n";
      return exit_cannot_create;
    }
    summary << summary_json(*report) << "\n";
    write_trace_csv(trace, *report);
    spdlog::info("wrote {}/summary.json and {}/trace.csv", args.out_dir, args.out_dir);
    trace.close();  // complete on disk before gnuplot reads it
    write_plots(args.out_dir, *report, std::cerr);  // DIR/plot.gp and, with gnuplot, the figures; never fails
  }
  return exit_ok;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a scenario: baseline vs knowledge-based controller");
  cmd->footer("Examples:\n  kbc run scenarios/paper_linear_sine.yaml\n"
              "  kbc run scenarios/paper_linear_sine_learned.yaml --save-learned out/sine.learned.yaml\n"
              "  kbc run scenarios/paper_linear_sine_learned.yaml --load-learned out/sine.learned.yaml\n"
              "  kbc run scenarios/paper_linear_noise.yaml --out out/noise --format json\n"
              "  kbc run scenarios/paper_linear_ramp.yaml --set controller.parameters.eps=0.001 --steps 2000");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--out", args->out_dir, "Write summary.json, trace.csv and the plots (plot.gp, <axis>.svg/.png) into this directory");
  cmd->add_option("--set", args->sets, "Override a scenario key: KEY.PATH=VALUE (repeatable)");
  cmd->add_option("--steps", args->steps, "Number of samples (overrides the scenario's steps)")
      ->check(steps_value());
  cmd->add_flag("--watch", args->watch, "Reload the rule file between samples when it changes (keep the old one if the edit is invalid)");
  cmd->add_option("--pace", args->pace, "Seconds per sample (e.g. with --watch, to edit rules while it runs)")
      ->check(pace_value());
  cmd->add_option("--save-learned", args->save_learned, "Save what the rules learned (facts, changed parameters) to FILE");
  cmd->add_option("--load-learned", args->load_learned, "Start from knowledge saved by --save-learned");
  cmd->add_option("--format", args->format, "text or json")->check(CLI::IsMember({"text", "json"}))->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace kbc::cli
