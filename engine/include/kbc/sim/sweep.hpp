// `kbc sweep`: a scenario run over a grid of settings, every point on its own copy of the scenario, the
// points spread over a pool of threads. The table is in grid order and does not depend on the number of
// threads: each point's run is independent and deterministic.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "kbc/rules/rule_base.hpp"
#include "kbc/sim/checkpoint.hpp"
#include "kbc/sim/scenario.hpp"

namespace kbc::sim {

// One dimension of the grid: `--grid NAME=start:stop:step` (inclusive of stop, up to rounding) or
// `--grid NAME=v1,v2,...` (any YAML values, e.g. predictor.type=self_tuning,oracle).
struct GridAxis {
  std::string name;                 // as written
  std::string path;                 // the scenario key it sets (resolve_grid_paths)
  std::vector<std::string> values;  // YAML texts, in order
};

inline constexpr std::size_t max_sweep_points = 100000;

// Parses one --grid; nullopt with `error` set when malformed.
std::optional<GridAxis> parse_grid(const std::string& text, std::string& error);

// A NAME without dots that is a parameter of `rules` sets controller.parameters.NAME; any other NAME is
// a scenario key path (e.g. steps, predictor.self_tuning.forgetting).
void resolve_grid_paths(std::vector<GridAxis>& grid, const RuleBase& rules);

// Number of points of the cartesian product; 0 when it exceeds max_sweep_points.
std::size_t grid_points(const std::vector<GridAxis>& grid);
// The number of points however large, for messages: "79000000 (100 x 100 x 100 x 79)".
std::string grid_size_text(const std::vector<GridAxis>& grid);

// The override that sets `value` of `axis`, reported as "--grid NAME=VALUE".
Override grid_override(const GridAxis& axis, const std::string& value);

struct SweepAxisResult {
  std::string name;
  double ms_baseline = 0, ms_kbc = 0;
  double ms_kbc_after_warmup = 0;  // over the samples the searched references decided
};

struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::string> values;  // one per grid axis
  bool ok = false;
  std::string diagnostics;  // load or controller problems (and warnings), FILE:LINE:COL lines
  int failure_code = 0;     // 64 a value from the command line, 65 invalid, 66 missing, when !ok
  std::vector<SweepAxisResult> axes;
  double ms_baseline = 0, ms_kbc = 0;  // summed over the axes
  double ms_kbc_after_warmup = 0;      // summed over the axes
  double iterations_mean = 0;
  int iterations_max = 0;
  std::uint64_t timeouts = 0, bound_hits = 0;
  long passthrough_samples = 0, firing_cap_samples = 0, fault_samples = 0;
  std::vector<std::string> warnings;  // what made the point's run abnormal (run_checks.hpp)
};

// A sweep from the middle of a run (kbc sweep --from K, --resume FILE): the state of one run of the scenario as
// given (with --set) before sample `sample`. Each point restores its own copy of it, sets its grid's controller
// parameters there and runs on: its samples before K are that run's, its values act from K (for K = 0 the state
// is the run's before its first sample).
struct SweepStart {
  long sample = 0;
  std::optional<Checkpoint> state;
};

// Only a controller parameter can change in the middle of a run: the names of the grid's other axes.
std::vector<std::string> not_settable_mid_run(const std::vector<GridAxis>& grid);

// The start at sample K of `scenario` (0 <= K < steps), its run stepped once up to there. nullopt with the
// reason in `error` and the exit code in `code`: 64 when its predictor or plant cannot save its state, 1 when
// the run stopped before K (the plant's output was not finite), or the controller's diagnostics' code.
std::optional<SweepStart> run_to_sample(const Scenario& scenario, long sample, Diagnostics& diagnostics,
                                        std::string& error, int& code);

struct SweepTable {
  std::string scenario;  // its name
  std::string file;
  long from = -1;  // the sample each point continued from (SweepStart), -1: from sample 0, each on its own
  std::vector<GridAxis> grid;
  std::vector<SweepPoint> points;                 // in grid order: the first axis varies slowest
  std::optional<std::size_t> best_by_ms;          // smallest MS, then fewer iterations, then grid order
  std::optional<std::size_t> best_by_iterations;  // fewest mean iterations, then smaller MS, then grid order
};

struct SweepOptions {
  unsigned jobs = 1;
  std::vector<Override> overrides;  // --set, applied before the grid's values
  std::optional<SweepStart> start;  // a mid-run sweep (every grid axis a controller parameter)
  // Called (serialised, from the worker threads) after each point finishes.
  std::function<void(std::size_t done, std::size_t total, const SweepPoint& point)> progress;
};

// Runs every point; never throws for a bad point (it is reported in the table instead).
SweepTable run_sweep(const std::string& scenario_path, const std::vector<GridAxis>& grid, const SweepOptions& options);

// "K=0.5 eps=0.01"
std::string point_label(const SweepTable& table, const SweepPoint& point);

void print_sweep_table(std::ostream& out, const SweepTable& table);
void write_sweep_csv(std::ostream& out, const SweepTable& table);
std::string sweep_json(const SweepTable& table);

}  // namespace kbc::sim
