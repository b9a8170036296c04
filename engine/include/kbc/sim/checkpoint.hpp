// Checkpoints of a scenario run (kbc run --checkpoint-every N --checkpoint FILE, kbc run --resume FILE): all
// that a run changes, written between two samples, from which a later run goes on to the same trace.csv and
// summary.json, bit for bit, as the run that was never interrupted.
//
// The file: a text header of five lines, then the payload's raw bytes (kbc/rules/state_io.hpp: doubles
// exactly, for the same build on the same kind of machine). Lines starting with '#' before the header are
// comments.
//   kbc checkpoint 4                   the format's version
//   rules 0123456789abcdef             the rule base's fingerprint (rule_base_fingerprint)
//   scenario 0123456789abcdef          a hash of the scenario file's text, its --set overrides and --steps
//   sample 150                         the sample the resumed run does next
//   payload 123456 0123456789abcdef    the payload's size in bytes and its FNV-1a hash
// The payload: where the loop is (RunCursor), the controller's state (engine, predictor, reports), the
// plant's state (with its noise generator) and the series and counts of the report so far. Injected faults
// are a function of the sample index, and the baseline run is computed again.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kbc/sim/runner.hpp"

namespace kbc::sim {

// What run_scenario()'s controlled loop keeps besides the controller, the plant and the report.
struct RunCursor {
  long next = 0;  // the sample the loop does next
  long iteration_sum = 0, firing_sum = 0, prediction_sum = 0;
  std::vector<double> held;  // sensor_stuck faults: per fault and axis, the reading held
};

// All that a run changes, between two samples: what a checkpoint saves and a resumed run restores.
struct RunSnapshot {
  RunCursor& cursor;
  Controller& controller;
  SubsystemState& plant;
  RunReport& report;
};

inline constexpr int checkpoint_format_version = 5;

// Which run a checkpoint belongs to.
struct CheckpointKey {
  std::uint64_t rules = 0;     // rule_base_fingerprint() of the scenario's rule base
  std::uint64_t scenario = 0;  // scenario_hash()
};
// FNV-1a over the scenario file's bytes, each --set override and --steps; nullopt when the file cannot be read.
std::optional<std::uint64_t> scenario_hash(const std::string& file, const std::vector<std::string>& sets, long steps);
CheckpointKey checkpoint_key(const Scenario& scenario, std::uint64_t scenario_hash);

// The file's contents for `snapshot`; nullopt with the reason in `error` when some part cannot be saved (a
// predictor or plant without save()).
std::optional<std::string> checkpoint_contents(const CheckpointKey& key, const RunSnapshot& snapshot,
                                               std::string& error);

// A checkpoint file read and checked against `key`: its header and its payload's size and hash. nullopt
// with diagnostics (PATH:LINE:COL, invalid; missing when it cannot be read) otherwise.
struct Checkpoint {
  std::string path;
  long sample = 0;
  std::string payload;
  int payload_line = 0;  // where the payload's header line is, for the errors found when it is read
};
std::optional<Checkpoint> read_checkpoint(const std::string& path, const CheckpointKey& key, long steps,
                                          Diagnostics& diagnostics);

// The same state kept in memory, not written (kbc sweep --from K): a Checkpoint of `snapshot` whose path is
// `where` (for the errors of restore_checkpoint()); nullopt with the reason in `error` as checkpoint_contents().
std::optional<Checkpoint> checkpoint_in_memory(const RunSnapshot& snapshot, const std::string& where,
                                               std::string& error);

// Reads the payload into a run's snapshot (RunOptions::resume); false with diagnostics when it does not fit.
bool restore_checkpoint(const Checkpoint& checkpoint, RunSnapshot& snapshot, Diagnostics& diagnostics);

}  // namespace kbc::sim
