// Checkpoints of a scenario run (see checkpoint.hpp).
#include "kbc/sim/checkpoint.hpp"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "kbc/rules/compiled.hpp"
#include "kbc/rules/state_io.hpp"

namespace kbc::sim {

namespace {

std::string hex(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, value);
  return text;
}

// The series and counts of the report that the controlled loop writes; what run_scenario() computes after
// the loop (MS, the error bound, the fault outcomes) is computed again from them.
template <class Archive>
void visit_report(Archive& a, RunReport& report) {
  std::uint64_t axes = report.axes.size();
  a.field(axes);
  if constexpr (Archive::reading) {
    a.expect(axes, report.axes.size(), "the run's axes");
    if (!a.ok()) return;
  }
  // Every series has a value per sample (the faults' none or all): one of another length is another run's.
  const std::size_t samples = static_cast<std::size_t>(report.steps) + 1;
  auto series = [&](auto& values, bool may_be_empty = false) {
    a.field(values);
    if constexpr (Archive::reading)
      if (!(may_be_empty && values.empty())) a.expect(values.size(), samples, "a series of the run");
  };
  for (AxisSeries& s : report.axes) {
    for (auto* v : {&s.desired, &s.reference, &s.output, &s.baseline_output, &s.augment, &s.predicted_error,
                    &s.predicted_output, &s.measured, &s.gain, &s.servo_alone, &s.reading_offset})
      series(*v);
    series(s.iterations);
    series(s.passed_through);
    series(s.supervision);
    series(s.trusted);
    series(s.faults, true);
    a.field(s.max_abs_augment_change);
  }
  a.field(report.iterations_max);
  a.field(report.firings_max);
  a.field(report.rules_fired);
  a.field(report.counters);
  a.field(report.passthrough_samples);
  a.field(report.firing_cap_samples);
  a.field(report.fault_samples);
  a.field(report.operator_requests);
  a.field(report.fault_counts);
  a.field(report.plant_fault.sample);
  a.field(report.plant_fault.axes);
  a.field(report.firings);
  if constexpr (Archive::reading) a.expect(report.firings.size(), samples - 1, "the run's firings per sample");
}

template <class Archive>
void visit_cursor(Archive& a, RunCursor& cursor) {
  const std::size_t held = cursor.held.size();
  a.field(cursor.next);
  a.field(cursor.iteration_sum);
  a.field(cursor.firing_sum);
  a.field(cursor.prediction_sum);
  a.field(cursor.held);
  if constexpr (Archive::reading) a.expect(cursor.held.size(), held, "the faults' held readings");
}

}  // namespace

std::optional<std::uint64_t> scenario_hash(const std::string& file, const std::vector<std::string>& sets, long steps) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return std::nullopt;
  std::uint64_t hash = fnv1a(text);
  for (const std::string& set : sets) {
    hash = fnv1a("\n--set ", 7, hash);
    hash = fnv1a(set, hash);
  }
  return fnv1a(&steps, sizeof steps, hash);
}

CheckpointKey checkpoint_key(const Scenario& scenario, std::uint64_t scenario_hash) {
  return {rule_base_fingerprint(*scenario.rules), scenario_hash};
}

namespace {

std::optional<std::string> payload_of(const RunSnapshot& snapshot, std::string& error) {
  StateWriter out;
  visit_cursor(out, snapshot.cursor);
  snapshot.controller.save_state(out);
  if (out.ok() && !snapshot.plant.save(out)) out.fail("the plant cannot save its state");
  visit_report(out, snapshot.report);
  if (!out.ok()) {
    error = out.error();
    return std::nullopt;
  }
  return out.data();
}

}  // namespace

std::optional<Checkpoint> checkpoint_in_memory(const RunSnapshot& snapshot, const std::string& where,
                                               std::string& error) {
  auto payload = payload_of(snapshot, error);
  if (!payload) return std::nullopt;
  Checkpoint checkpoint;
  checkpoint.path = where;
  checkpoint.sample = snapshot.cursor.next;
  checkpoint.payload = std::move(*payload);
  return checkpoint;
}

std::optional<std::string> checkpoint_contents(const CheckpointKey& key, const RunSnapshot& snapshot,
                                               std::string& error) {
  const auto saved = payload_of(snapshot, error);
  if (!saved) return std::nullopt;
  const std::string& payload = *saved;
  std::string text = "kbc checkpoint " + std::to_string(checkpoint_format_version) + "\nrules " + hex(key.rules) +
                     "\nscenario " + hex(key.scenario) + "\nsample " + std::to_string(snapshot.cursor.next) +
                     "\npayload " + std::to_string(payload.size()) + " " + hex(fnv1a(payload)) + "\n";
  return text + payload;
}

std::optional<Checkpoint> read_checkpoint(const std::string& path, const CheckpointKey& key, long steps,
                                          Diagnostics& diagnostics) {
  // A regular file of a checkpoint's size, read whole: not a directory, a device (/dev/zero would never end) or a
  // pipe, nothing larger than any checkpoint kbc writes.
  std::error_code status_error;
  const auto status = std::filesystem::status(path, status_error);
  if (!status_error && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    diagnostics.missing_input({path, 0, 0}, "cannot read the checkpoint: not a regular file");
    return std::nullopt;
  }
  constexpr std::uintmax_t largest_checkpoint = std::uintmax_t{1} << 30;
  std::error_code size_error;
  const std::uintmax_t file_size = std::filesystem::file_size(path, size_error);
  if (!size_error && file_size > largest_checkpoint) {
    diagnostics.error({path, 1, 1},
                      "not a kbc checkpoint: " + std::to_string(file_size) + " bytes, more than any checkpoint");
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (in) text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.is_open() || in.bad()) {
    diagnostics.missing_input({path, 0, 0}, "cannot read the checkpoint");
    return std::nullopt;
  }
  Checkpoint checkpoint;
  checkpoint.path = path;
  std::size_t at = 0;
  int line = 0;
  auto next_line = [&](std::string& out) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos || end - at > 200) return false;
    out = text.substr(at, end - at);
    at = end + 1;
    ++line;
    return true;
  };
  auto error = [&](int column, const std::string& message) {
    diagnostics.error({path, line, column}, message);
    return std::nullopt;
  };
  std::string current;
  do {
    if (!next_line(current)) {
      ++line;
      return error(1, "not a kbc checkpoint: its first line must be 'kbc checkpoint " +
                          std::to_string(checkpoint_format_version) + "'");
    }
  } while (!current.empty() && current[0] == '#');
  // Each header line: its key, a space, and values read by sscanf's format.
  if (current.rfind("kbc checkpoint ", 0) != 0)
    return error(1, "not a kbc checkpoint: its first line must be 'kbc checkpoint " +
                        std::to_string(checkpoint_format_version) + "'");
  int version = 0;
  char rest = 0;
  if (std::sscanf(current.c_str() + 15, "%d%c", &version, &rest) != 1 || version != checkpoint_format_version)
    return error(16, "checkpoint format version '" + current.substr(15) + "'; this kbc reads version " +
                         std::to_string(checkpoint_format_version));
  auto hash_line = [&](const char* name, std::uint64_t& value) {
    const std::string prefix = std::string(name) + " ";
    if (!next_line(current) || current.rfind(prefix, 0) != 0 || current.size() != prefix.size() + 16 ||
        std::sscanf(current.c_str() + prefix.size(), "%16" SCNx64 "%c", &value, &rest) != 1) {
      error(1, "expected '" + prefix + "' and 16 hexadecimal digits");
      return false;
    }
    return true;
  };
  std::uint64_t rules = 0, scenario = 0;
  if (!hash_line("rules", rules)) return std::nullopt;
  if (rules != key.rules)
    return error(7, "the checkpoint is of another rule base (fingerprint " + hex(rules) + "; this run's is " +
                        hex(key.rules) + "): resume with the rule base it was written with");
  if (!hash_line("scenario", scenario)) return std::nullopt;
  if (scenario != key.scenario)
    return error(10, "the checkpoint is of another scenario, or other --set or --steps (hash " + hex(scenario) +
                         "; this run's is " + hex(key.scenario) + "): resume with the ones it was written with");
  if (!next_line(current) || current.rfind("sample ", 0) != 0 ||
      std::sscanf(current.c_str() + 7, "%ld%c", &checkpoint.sample, &rest) != 1 || checkpoint.sample < 1 ||
      checkpoint.sample > steps)
    return error(1, "expected 'sample K' with K from 1 to the run's " + std::to_string(steps) + " steps");
  unsigned long long size = 0;
  std::uint64_t hash = 0;
  if (!next_line(current) || current.rfind("payload ", 0) != 0 ||
      std::sscanf(current.c_str() + 8, "%llu %16" SCNx64 "%c", &size, &hash, &rest) != 2)
    return error(1, "expected 'payload SIZE HASH'");
  checkpoint.payload_line = line;
  const std::size_t left = text.size() - at;
  if (left < size)
    return error(9, "the checkpoint is truncated: " + std::to_string(left) + " bytes of payload, " +
                        std::to_string(size) + " expected");
  if (left > size) return error(9, "the checkpoint has " + std::to_string(left - size) + " bytes after its payload");
  checkpoint.payload = text.substr(at);
  const std::uint64_t actual = fnv1a(checkpoint.payload);
  if (actual != hash)
    return error(9 + static_cast<int>(std::to_string(size).size()) + 1,
                 "the checkpoint is corrupt: its payload's hash is " + hex(actual) + ", the header says " + hex(hash));
  return checkpoint;
}

bool restore_checkpoint(const Checkpoint& checkpoint, RunSnapshot& snapshot, Diagnostics& diagnostics) {
  StateReader in(checkpoint.payload.data(), checkpoint.payload.size());
  visit_cursor(in, snapshot.cursor);
  if (in.ok() && snapshot.cursor.next != checkpoint.sample) in.fail("its sample differs from the header's");
  if (in.ok()) snapshot.controller.load_state(in);
  if (in.ok() && !snapshot.plant.load(in)) in.fail("the plant's state does not fit");
  if (in.ok()) visit_report(in, snapshot.report);
  if (in.ok() && !in.at_end()) in.fail("data left after the run's state");
  if (!in.ok()) {
    diagnostics.error({checkpoint.path, checkpoint.payload_line, 1},
                      "the checkpoint does not fit this run: " + in.error());
    return false;
  }
  return true;
}

}  // namespace kbc::sim
