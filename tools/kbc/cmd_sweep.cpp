// kbc sweep: a scenario over a grid of settings, on all cores.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "kbc/sim/atomic_write.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/sweep.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::cli {

namespace {

struct SweepArgs {
  std::string scenario, out_dir, format = "text";
  std::vector<std::string> grids, sets;
  long steps = 0;
  long from = -1;      // --from K: every point continues one run from sample K
  std::string resume;  // --resume FILE: every point continues the run a checkpoint saved
  unsigned jobs = 0;
};

// The progress bar on a terminal: one line redrawn; elsewhere one plain line per finished point.
class Progress {
 public:
  Progress(bool terminal, const SweepTable* labels)
      : terminal_(terminal), labels_(labels), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total, const SweepPoint& point) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (terminal_) {
      constexpr int width = 32;
      const int filled = static_cast<int>(width * done / total);
      const double eta = done ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
      std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu %3d%%  %.1f s, %.1f s left", std::string(filled, '#').c_str(),
                   std::string(width - filled, '.').c_str(), done, total, static_cast<int>(100 * done / total), elapsed,
                   eta);
      if (done == total) std::fputc('\n', stderr);
    } else {
      const std::string label = point_label(*labels_, point);
      if (point.ok)
        std::fprintf(stderr, "kbc sweep: %zu/%zu %s: MS kbc %.6g, %.3f iterations per sample\n", done, total,
                     label.c_str(), point.ms_kbc, point.iterations_mean);
      else std::fprintf(stderr, "kbc sweep: %zu/%zu %s: not run\n", done, total, label.c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool terminal_;
  const SweepTable* labels_;
  std::chrono::steady_clock::time_point start_;
};

int sweep(const SweepArgs& args) {
  // Not load_command_scenario: a bad --grid is reported before the scenario is read.
  const auto overrides = scenario_overrides(args.sets, args.steps, "sweep");
  if (!overrides) return exit_usage;
  std::vector<GridAxis> grid;
  for (const auto& text : args.grids) {
    std::string error;
    auto axis = parse_grid(text, error);
    if (!axis) {
      std::cerr << "kbc sweep: " << error << "\n";
      return exit_usage;
    }
    grid.push_back(*axis);
  }
  // The grid's size from its values' counts, before anything is loaded: a grid too large to run is refused at once.
  const std::size_t total = grid_points(grid);
  if (total == 0) {
    std::cerr << "kbc sweep: --grid: the grid has " << grid_size_text(grid) << " points; at most " << max_sweep_points
              << "\n";
    return exit_usage;
  }

  // The scenario as given (with --set): checked once, and its rule base says which names are parameters.
  Diagnostics diagnostics;
  auto base = load_scenario(args.scenario, *overrides, diagnostics);
  if (!base) return exit_for(diagnostics);
  std::cerr << diagnostics.format();  // warnings
  resolve_grid_paths(grid, *base->rules);
  std::set<std::string> paths;
  for (const auto& axis : grid)
    if (!paths.insert(axis.path).second) {
      std::cerr << "kbc sweep: --grid " << axis.name << " sets " << axis.path << " twice\n";
      return exit_usage;
    }
  // Each value on its own, before anything runs: a misspelt key or an out-of-range value fails fast. (A
  // combination that is invalid only together, such as a0 >= b0, is reported by its point in the table.)
  int invalid = exit_ok;
  for (const auto& axis : grid) {
    bool hinted = false;
    for (const auto& value : axis.values) {
      std::vector<Override> one = *overrides;
      one.push_back(grid_override(axis, value));
      Diagnostics d;
      if (load_scenario(args.scenario, one, d)) continue;
      std::cerr << d.format();
      // A NAME with no '.' that is no parameter was read as a scenario key: say which parameter it resembles.
      const std::string hint = axis.path.find('.') == std::string::npos
                                   ? yaml::did_you_mean(axis.name, yaml::names_of(base->rules->parameters))
                                   : std::string();
      if (!hint.empty() && !hinted)
        std::cerr << "--grid " << axis.name << ": error: the rule base has no parameter '" << axis.name << "'" << hint
                  << "\n";
      hinted = true;
      const int code = d.failure() == LoadFailure::missing ? exit_missing
                       : only_command_line_errors(d)       ? exit_usage
                                                           : exit_invalid;
      if (invalid == exit_ok || code == exit_missing || (code == exit_invalid && invalid == exit_usage)) invalid = code;
    }
  }
  if (invalid != exit_ok) return invalid;

  SweepOptions options;
  options.overrides = *overrides;
  // Mid-run: the scenario run once to sample K (or read from a checkpoint), each point from a copy of that state.
  if (args.from >= 0 || !args.resume.empty()) {
    const char* option = args.from >= 0 ? "--from" : "--resume";
    for (const auto& name : not_settable_mid_run(grid)) {
      std::cerr << "kbc sweep: --grid " << name << ": with " << option
                << " a grid may only set controller parameters (they can change in the middle of a run); '" << name
                << "' is not one of the rule base's parameters: sweep it without " << option << "\n";
      return exit_usage;
    }
    if (args.from >= base->steps) {
      std::cerr << "kbc sweep: --from " << args.from << ": the run's samples are 0 to " << base->steps - 1 << "\n";
      return exit_usage;
    }
    if (args.from >= 0) {
      std::string error;
      int code = exit_ok;
      Diagnostics d;
      options.start = run_to_sample(*base, args.from, d, error, code);
      if (!options.start) {
        std::cerr << (code == exit_usage || code == exit_failed ? args.scenario + ": error: " : "") << error
                  << (code == exit_usage || code == exit_failed ? "\n" : "");
        return code;
      }
    } else {
      const auto hash = scenario_hash(args.scenario, args.sets, args.steps);
      Diagnostics d;
      auto checkpoint = read_checkpoint(args.resume, checkpoint_key(*base, hash.value_or(0)), base->steps, d);
      if (!checkpoint) return exit_for(d);
      if (checkpoint->sample >= base->steps) {  // as --from at the end: every point would be the same finished run
        std::cerr << "kbc sweep: --resume " << args.resume << ": the checkpoint is at sample " << checkpoint->sample
                  << ", the end of the run (its samples are 0 to " << base->steps - 1 << "): nothing left to sweep\n";
        return 64;
      }
      options.start = SweepStart{checkpoint->sample, std::move(checkpoint)};
    }
  }
  options.jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  options.jobs = static_cast<unsigned>(std::min<std::size_t>(options.jobs, total));
  SweepTable labels;
  labels.grid = grid;
  auto progress = std::make_shared<Progress>(::isatty(STDERR_FILENO) == 1, &labels);
  options.progress = [progress](std::size_t done, std::size_t n, const SweepPoint& p) { (*progress)(done, n, p); };

  std::fprintf(stderr, "kbc sweep: %zu points of %s on %u thread%s", total, base->name.c_str(), options.jobs,
               options.jobs == 1 ? "" : "s");
  if (options.start) std::fprintf(stderr, ", each from sample %ld", options.start->sample);
  std::fputc('\n', stderr);
  const auto start = std::chrono::steady_clock::now();
  const SweepTable table = run_sweep(args.scenario, grid, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  int code = exit_ok;
  for (const auto& p : table.points) {
    if (p.ok) continue;
    std::cerr << "kbc sweep: point " << p.index << " (" << point_label(table, p) << ") did not run:\n" << p.diagnostics;
    if (code == exit_ok || p.failure_code == exit_missing) code = p.failure_code;
  }
  if (args.format == "json") std::cout << sweep_json(table) << "\n";
  else print_sweep_table(std::cout, table);
  // A point whose run went wrong (kbc run's warnings): the first few in full, then how many more.
  constexpr std::size_t warned_in_full = 20;
  std::size_t warned = 0;
  for (const auto& p : table.points) {
    if (p.warnings.empty()) continue;
    if (++warned > warned_in_full) continue;
    for (const auto& w : p.warnings)
      std::cerr << "kbc: warning: point " << p.index << " (" << point_label(table, p) << "): " << w << "\n";
  }
  if (warned > warned_in_full)
    std::cerr << "kbc: warning: " << warned - warned_in_full << " more points warned (" << warned << " of "
              << table.points.size() << ")\n";
  std::fprintf(stderr, "kbc sweep: %zu points on %u thread%s in %.2f s wall time\n", total, options.jobs,
               options.jobs == 1 ? "" : "s", seconds);

  if (!args.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(args.out_dir, ec);
    if (ec) {
      std::cerr << args.out_dir << ": error: cannot create the output directory: " << ec.message() << "\n";
      return exit_cannot_create;
    }
    std::ostringstream csv;
    write_sweep_csv(csv, table);
    WriteStatus written = write_file_atomically(args.out_dir + "/sweep.csv", csv.str());
    if (written) written = write_file_atomically(args.out_dir + "/sweep.json", sweep_json(table) + "\n");
    if (!written) {
      std::cerr << written.message << "\n";
      return written.code;
    }
  }
  return code;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run a scenario over a grid of parameters on all cores; report the best");
  cmd->footer(
      "Examples:\n"
      "  kbc sweep scenarios/paper_linear_sine.yaml --grid K=0.3:0.9:0.1 --grid eps=0.001,0.01\n"
      "  kbc sweep scenarios/paper_linear_sine.yaml --grid K=0.35:0.9:0.05 --grid eps=0.001,0.002,0.005,0.01,0.02 "
      "--jobs 2 --out out/sweep\n"
      "  kbc sweep scenarios/paper_linear_noise.yaml --grid predictor.type=self_tuning,oracle --grid N=5,10,60 "
      "--format json\n"
      "  kbc sweep scenarios/paper_linear_noise.yaml --from 1500 --grid K=0.3:0.9:0.1 --grid eps=0.001,0.01\n"
      "  kbc sweep scenarios/paper_linear_noise.yaml --resume out/noise.ckpt --grid K=0.3:0.9:0.1\n"
      "A NAME that is a parameter of the rule base sets controller.parameters.NAME; any other NAME is a scenario\n"
      "KEY.PATH. Points run in parallel, the table is in grid order (the first --grid varies slowest) and is the\n"
      "same whatever --jobs. Best by MS: the smallest sum over the axes of MS kbc; by iterations: the fewest\n"
      "iterations per sample. A grid has at most 100000 points. A point whose run went wrong (as kbc run warns:\n"
      "a fault, the firing cap, ...) gets `kbc: warning: point N (...)` lines on stderr.\n"
      "--from K runs the scenario (with --set) once to sample K; each point goes on from its own copy of that\n"
      "state with its grid values set there, so only controller parameters may be swept. --resume FILE does the\n"
      "same from a checkpoint of kbc run (the same scenario, --set and --steps). A point whose values are the\n"
      "scenario's gives that run's MS bit for bit; --from 0 gives the points of the sweep without it.\n"
      "Exit codes: 0 ok, 1 the run stopped before --from K (the plant's output was not finite), 64 usage (also a\n"
      "--grid or --set value the scenario refuses, a --grid that is no parameter with --from or --resume, --from\n"
      "beyond the run, a run that cannot be saved mid-run), 65 a point's scenario file or the checkpoint is\n"
      "invalid (also a checkpoint of another scenario, --set, --steps or rule base), 66 a file is missing, 70\n"
      "internal error (also a point that failed inside kbc), 73 an output cannot be created, 74 an I/O error\n"
      "writing it");
  cmd->add_option("scenario", args->scenario, "Scenario YAML file")->required();
  cmd->add_option("--grid", args->grids, "NAME=start:stop:step or NAME=v1,v2,... (repeatable; the cartesian product)")
      ->required()
      ->allow_extra_args(false);
  cmd->add_option("--jobs,-j", args->jobs, "Threads (default: all cores)");
  cmd->add_option("--set", args->sets, "Override a scenario key for every point: KEY.PATH=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("--steps", args->steps, "Number of samples (overrides the scenario's steps)")->check(steps_value());
  cmd->add_option("--from", args->from,
                  "Run the scenario once to sample K; each point continues from a copy of that state, its controller "
                  "parameters set there")
      ->check(sample_value());
  cmd->add_option("--resume", args->resume,
                  "As --from, from a checkpoint of kbc run --checkpoint (the same scenario, --set and --steps)")
      ->excludes("--from")
      ->check(file_name());
  cmd->add_option("--out", args->out_dir, "Write sweep.csv and sweep.json into this directory");
  cmd->add_option("--format", args->format, "text or json")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = sweep(*args); });
}

}  // namespace kbc::cli
