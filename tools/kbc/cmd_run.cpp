// kbc run: the baseline and the controlled loop of a scenario, side by side.
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "kbc/sim/atomic_write.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/learned.hpp"
#include "watch.hpp"

#include <chrono>
#include <thread>
#include "kbc/sim/report.hpp"
#include "kbc/sim/run_checks.hpp"
#include "kbc/sim/runner.hpp"
#include "plots.hpp"

namespace kbc::cli {

namespace {

struct RunArgs {
  std::string scenario, out_dir, format = "text", save_learned, load_learned, window;
  std::string checkpoint, resume;  // --checkpoint FILE (every --checkpoint-every samples), --resume FILE
  long checkpoint_every = 0;
  std::vector<std::string> sets;
  long steps = 0;
  bool watch = false, strict = false;
  double pace = 0;  // seconds per sample; 0: as fast as it goes
};

// --window K0:K1 (whole numbers, K0 < K1), checked by CLI11 before anything runs; its end against the
// scenario's steps once they are known.
std::optional<PlotWindow> parse_window(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  PlotWindow w;
  for (auto [part, target] : {std::pair{text.substr(0, colon), &w.first}, std::pair{text.substr(colon + 1), &w.last}}) {
    if (part.empty() || part.size() > 12 || part.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    *target = std::stol(part);
  }
  if (w.first >= w.last) return std::nullopt;
  return w;
}

int run(const RunArgs& args) {
  Diagnostics diagnostics;
  int failed = exit_ok;
  auto scenario = load_command_scenario(args.scenario, args.sets, args.steps, "run", diagnostics, failed);
  if (!scenario) return failed;
  const PlotWindow window = args.window.empty() ? PlotWindow{} : *parse_window(args.window);
  if (window.last >= scenario->steps) {
    std::cerr << "kbc run: --window " << args.window << ": the run's samples are 0 to " << scenario->steps - 1 << "\n";
    return exit_usage;
  }
  std::cerr << diagnostics.format();  // warnings
  spdlog::info("scenario {}: {} steps, rule base {}", scenario->name, scenario->steps, scenario->rules->source_file);
  RunOptions options;
  std::optional<LearnedKnowledge> learned;
  if (!args.load_learned.empty()) {
    learned = load_learned(args.load_learned, *scenario->rules, scenario->parameters, scenario->subsystem->axes(),
                           diagnostics);
    if (!learned) return exit_for(diagnostics);
    options.before_step = [&](long k, Controller& c) {
      if (k == 0) apply_learned(*learned, c);
    };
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
  // Checkpoints: the file rewritten whole every checkpoint_every samples; a resumed run starts where it says.
  const auto hash = scenario_hash(args.scenario, args.sets, args.steps);
  const CheckpointKey key = checkpoint_key(*scenario, hash.value_or(0));
  std::optional<Checkpoint> resume;
  if (!args.resume.empty()) {
    if (!(resume = read_checkpoint(args.resume, key, scenario->steps, diagnostics))) return exit_for(diagnostics);
    options.resume = [&](RunSnapshot& snapshot, Diagnostics& d) { return restore_checkpoint(*resume, snapshot, d); };
    spdlog::info("resuming {} at sample {}", args.resume, resume->sample);
  }
  WriteStatus checkpointed;
  std::string unsaved;  // why a checkpoint could not be made
  if (!args.checkpoint.empty() && args.checkpoint_every > scenario->steps)
    spdlog::warn("--checkpoint-every {} is more than the run's {} samples: no checkpoint will be written",
                 args.checkpoint_every, scenario->steps);
  if (!args.checkpoint.empty())
    options.checkpoint = [&](const RunSnapshot& snapshot) {
      if (snapshot.cursor.next % args.checkpoint_every != 0) return true;
      const auto contents = checkpoint_contents(key, snapshot, unsaved);
      if (!contents) return false;
      checkpointed = write_file_atomically(args.checkpoint, *contents);
      return static_cast<bool>(checkpointed);
    };
  WriteStatus saved;
  if (!args.save_learned.empty())
    options.after_run = [&](Controller& c) { saved = save_learned(args.save_learned, c, scenario->parameters); };
  auto report = run_scenario(*scenario, options, diagnostics);
  if (!report) return exit_for(diagnostics);
  if (!unsaved.empty()) {
    std::cerr << args.checkpoint << ": error: this run cannot be checkpointed: " << unsaved << "\n";
    return exit_usage;
  }
  if (!checkpointed) {
    std::cerr << checkpointed.message << "\n";
    return checkpointed.code;
  }
  if (watcher)
    std::cerr << "kbc run --watch: " << report->steps << " samples run, " << watcher->accepted()
              << " reloads accepted, " << watcher->rejected() << " rejected\n";
  if (!saved) {
    std::cerr << saved.message << "\n";
    return saved.code;
  }
  if (args.format == "json") std::cout << summary_json(*report) << "\n";
  else print_summary_table(std::cout, *report);
  const std::vector<std::string> warnings = run_warnings(*report);  // a run that went wrong must not look normal
  for (const auto& w : warnings) std::cerr << "kbc: warning: " << w << "\n";
  if (!args.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.out_dir, ec);
    if (ec) {
      std::cerr << args.out_dir << ": error: cannot create the output directory: " << ec.message() << "\n";
      return exit_cannot_create;
    }
    // Each file whole or not at all (atomic_write.hpp): a full disk is an error, never a half file.
    const WriteStatus summary = write_file_atomically(args.out_dir + "/summary.json", summary_json(*report) + "\n");
    if (!summary) {
      std::cerr << summary.message << "\n";
      return summary.code;
    }
    std::ostringstream csv;
    write_trace_csv(csv, *report);
    const WriteStatus trace = write_file_atomically(args.out_dir + "/trace.csv", csv.str());
    if (!trace) {
      std::cerr << trace.message << "\n";
      return trace.code;
    }
    spdlog::info("wrote {}/summary.json and {}/trace.csv", args.out_dir, args.out_dir);
    // DIR/plot.gp and, with gnuplot, the figures; only the script's write can fail the run
    const PlotOutcome plots = write_plots(args.out_dir, *report, trace.file, std::cerr, window);
    if (plots.error.code != 0) {
      std::cerr << plots.error.message << "\n";
      return plots.error.code;
    }
  }
  if (report->plant_fault.sample >= 0) return exit_failed;  // the summary says where the plant's output failed
  return args.strict && !warnings.empty() ? exit_failed : exit_ok;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a scenario: baseline vs knowledge-based controller");
  cmd->footer(
      "Examples:\n  kbc run scenarios/paper_linear_sine.yaml\n"
      "  kbc run scenarios/paper_linear_sine_learned.yaml --save-learned out/sine.learned.yaml\n"
      "  kbc run scenarios/paper_linear_sine_learned.yaml --load-learned out/sine.learned.yaml\n"
      "  kbc run scenarios/paper_linear_noise.yaml --out out/noise --format json\n"
      "  kbc run scenarios/paper_linear_sine.yaml --steps 20000 --out out/long --window 19000:19999\n"
      "  kbc run scenarios/paper_linear_ramp.yaml --set controller.parameters.eps=0.001 --steps 2000\n"
      "  kbc run scenarios/paper_linear_sine.yaml --strict\n"
      "  kbc run scenarios/paper_linear_noise.yaml --checkpoint out/noise.ckpt --checkpoint-every 700\n"
      "  kbc run scenarios/paper_linear_noise.yaml --resume out/noise.ckpt --out out/noise\n"
      "Each abnormal kind of the run (a detected fault, the firing cap or time budget hit, Xd passed through\n"
      "after the predictor's warm-up with no fault or on every sample, a fault the tracking error never\n"
      "recovered from) prints a `kbc: warning:` line on stderr; --strict then exits 1. The pass-through in\n"
      "the warm-up and the rules' counters (timeouts, bound hits) are normal and only in the summary.\n"
      "Exit codes: 0 ok; 1 --strict and the run warned, or the plant's output was not finite during the\n"
      "controlled run (a fault: the run stopped there, the summary says where); 64 usage (also a run whose\n"
      "predictor or plant cannot be checkpointed); 65 invalid scenario, trajectory, rules, learned file or\n"
      "checkpoint (also a plant whose servo alone overflows, a checkpoint of another rule base or scenario);\n"
      "66 a file is missing; 70 internal error; 73 an output (--out, --save-learned, --checkpoint) cannot be\n"
      "created; 74 an I/O error writing it. Each output is written whole or not at all.\n"
      "A resumed run (--resume) gives the same trace.csv and summary.json, bit for bit, as the run that was\n"
      "never stopped; give it the same scenario, --set and --steps (a checkpoint of others is refused).");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option(
      "--out", args->out_dir,
      "Write summary.json, trace.csv and the plots (plot.csv, plot.gp, <axis>.svg/.png) into this directory");
  cmd->add_option("--window", args->window, "Plot only the samples K0 to K1 (with --out; the trace keeps them all)")
      ->check(CLI::Validator(
          [](std::string& text) {
            return parse_window(text) ? std::string() : "must be K0:K1, whole numbers with K0 < K1, got '" + text + "'";
          },
          "K0:K1", "WINDOW"));
  cmd->add_option(
      "--set", args->sets,
      "Override a scenario key: KEY.PATH=VALUE (repeatable; a file named in VALUE is relative to the current "
      "directory, one in the scenario to the scenario file)");
  cmd->add_option("--steps", args->steps, "Number of samples (overrides the scenario's steps)")->check(steps_value());
  cmd->add_flag("--strict", args->strict,
                "Exit 1 when the run warned (a fault, the firing cap or time budget hit, Xd passed through after "
                "warm-up, a fault not recovered from: see above)");
  cmd->add_flag("--watch", args->watch,
                "Reload the rule file between samples when it changes (keep the old one if the edit is invalid)");
  cmd->add_option("--pace", args->pace, "Seconds per sample (e.g. with --watch, to edit rules while it runs)")
      ->check(pace_value());
  cmd->add_option("--save-learned", args->save_learned,
                  "Save what the rules learned (facts, changed parameters) to FILE");
  cmd->add_option("--load-learned", args->load_learned, "Start from knowledge saved by --save-learned");
  cmd->add_option(
         "--checkpoint", args->checkpoint,
         "Write the run's whole state to FILE every --checkpoint-every samples (each time whole or not at all)")
      ->check(file_name());
  cmd->add_option("--checkpoint-every", args->checkpoint_every, "Samples between two checkpoints (with --checkpoint)")
      ->check(CLI::Range(1L, max_scenario_steps));
  cmd->add_option("--resume", args->resume,
                  "Go on from a checkpoint of this scenario (the same --set and --steps): the same outputs as the run "
                  "that was never stopped")
      ->check(file_name());
  cmd->get_option("--checkpoint")->needs("--checkpoint-every");
  cmd->get_option("--checkpoint-every")->needs("--checkpoint");
  cmd->get_option("--watch")->excludes("--checkpoint")->excludes("--resume");
  cmd->add_option("--format", args->format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run(*args); });
}

}  // namespace kbc::cli
