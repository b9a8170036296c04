// kbc bench's measuring loop: the loops run_bench (bench.cpp) built, stepped sample by sample on one
// plant that the engine's references drive; every control step timed and its heap allocations
// counted, the counts and the agreement of the loops kept, and the figures put in the report.
#pragma once

#include <fstream>
#include <memory>

#include "bench.hpp"
#include "bench_hand.hpp"

namespace kbc::bench {

struct BenchLoops {
  std::shared_ptr<const Subsystem> plant;
  int base_axes = 1;                            // the scenario's subsystem's: the trajectory's axes
  std::unique_ptr<Controller> controller;       // the engine
  std::unique_ptr<Controller> plain;            // the rule base without the irrelevant rules, or null
  std::unique_ptr<HandWrittenController> hand;  // the hand-written search, or null
  std::ofstream dump;                           // every sample, when open (--dump)
  bool machine_floor = false;                   // time machine_floor_work() too
};

// The machine floor's step: 200 dependent multiply-adds on a volatile (about 0.9 us here), allocating,
// locking and calling nothing, the work of tools/bench/stall_probe.sh's loop. Timed in the same loop as
// the control steps, its tails are what this machine does to a step of that length in the same run.
void machine_floor_work() noexcept;

// Runs scenario.steps samples; the first report.warmup are not measured.
void measure(const Scenario& scenario, BenchLoops& loops, BenchReport& report);

}  // namespace kbc::bench
