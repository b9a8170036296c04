// kbc bench: the cost of one control step (predictor update + the whole rule-based search + the
// reference), measured side by side with the hand-written search of bench_hand.hpp on the same
// subsystem, predictor and samples, in one process. Times are wall-clock and only reported; the
// counts (allocations, firings, iterations, agreement) are what `--check` and the tests check.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "kbc/sim/scenario.hpp"

namespace kbc::bench {

using namespace kbc::sim;  // what the benchmarks measure

struct Percentiles {
  double median = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  long over_10us = 0, over_50us = 0;  // steps that took longer than 10 us, 50 us
};

struct LoopFigures {
  Percentiles us_per_step;
  std::size_t allocations = 0;  // after warm-up
  double allocations_per_step = 0;
  double iterations_per_step = 0, firings_per_step = 0, predictions_per_step = 0;  // means, all axes
  int iterations_max = 0, firings_max = 0;                                         // per step, all axes
};

// What `--realtime` asked for and what took effect (bench_realtime.hpp).
struct RealtimeFigures {
  bool requested = false;
  bool mlockall = false, sched_fifo = false;
  int cpu = -1, priority = 0, stack_prefault_kib = 0;
  long busy_us = 0, pause_us = 0, pauses = 0;
  // While measuring (getrusage(RUSAGE_THREAD)): preemptions and page faults the kernel saw. Both 0 with
  // step times far over the median leave the hypervisor or interrupts as the cause.
  long involuntary_switches = -1, minor_faults = -1, major_faults = -1;
  std::optional<long> rt_runtime_us, rt_period_us;  // the kernel's RT throttling, when readable
  std::vector<std::string> warnings;                // calls that failed, and what follows from it
};

struct BenchOptions {
  long steps = 0;      // 0: the scenario's
  long warmup = -1;    // steps before measuring; -1: min(100, steps / 10)
  int axes = 0;        // > 0: that many independent copies of the scenario's subsystem
  int irrelevant = 0;  // extra never-matching rules, as a multiple of the rule base's rule count
  bool hand_written = true;
  bool runner = true;  // also time the scenario runner end to end (kbc run without output)
  int load_repeats = 21;
  std::string dump_path;      // write every sample (plant state, desired, target, reference) for CLIPS
  bool realtime = false;      // measure under mlockall, one pinned CPU and SCHED_FIFO (bench_realtime.hpp)
  bool machine_floor = true;  // also time the machine floor (bench_measure.hpp) in the same loop
};

struct BenchReport {
  std::string scenario, predictor, rule_file;
  int axes = 1;
  int rules = 0, irrelevant_rules = 0;
  std::string compiled_rules;  // the compiled rule base the engine ran (kbc/rules/compiled.hpp); empty: interpreted
  long steps = 0, warmup = 0, measured = 0;
  LoopFigures engine;
  bool has_hand_written = false;
  std::string hand_written_absent;  // why there is no hand-written comparison
  LoopFigures hand_written;
  double ratio_median = 0, ratio_mean = 0;  // engine / hand-written
  // With irrelevant rules: the same engine on the rule base without them, run side by side.
  bool has_plain = false;
  LoopFigures plain;
  double ratio_to_plain = 0;  // medians
  long plain_mismatches = 0;  // samples where the two engines chose different references
  // The machine floor (bench_measure.hpp), timed in the same loop: what this machine does to a step of
  // about a microsecond that allocates, locks and calls nothing. A max or a count of steps over 10 or
  // 50 us that it shows too is the machine's, not the step's.
  bool has_machine_floor = false;
  Percentiles machine_floor;
  std::size_t machine_floor_allocations = 0;
  // Agreement of the two loops on every sample (warm-up included).
  double max_reference_difference = 0;
  long reference_mismatches = 0;  // samples with |r_engine - r_hand| > 1e-9 (1 + |r|)
  long firing_mismatches = 0;     // samples where the firing or iteration counts differ
  long firing_cap_samples = 0, fault_samples = 0;
  // Bounds the counts must stay within: per axis and sample, iterations <= N and firings <= 2 N + 3.
  int iteration_bound = 0, firing_bound = 0;
  double load_ms = 0, load_cpu_ms = 0;  // median time to load the rule file: wall clock, this thread's CPU
  double runner_samples_per_second = 0, runner_seconds = 0;
  long runner_steps = 0;
  bool allocations_counted = false;
  RealtimeFigures realtime;
};

// A rule file's text with `factor` times its rule count of rules added that never match: rules on a
// template nothing asserts, rules in a group of their own whose equality tests the data never meets,
// and numeric bands on the node's error and the sample's desired value that the data never enters.
// Empty (with the reason) when the text does not have the layout of rules/paper.yaml.
std::string with_irrelevant_rules(const std::string& text, int rule_count, int factor, std::string& why_not);

std::optional<BenchReport> run_bench(const Scenario& scenario, const BenchOptions& options, Diagnostics& diagnostics);

std::string bench_json(const BenchReport& report);
void print_bench_table(std::ostream& out, const BenchReport& report);
// The problems `--check` reports: allocations after warm-up, counts out of bounds, disagreement.
std::vector<std::string> check_counts(const BenchReport& report);

}  // namespace kbc::bench
