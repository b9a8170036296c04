// Fuzz target: the two loaders of data files, which read a file: each input is written to a private
// temporary file and read
//   - as a learned file (load_learned) against scenarios/paper_linear_sine_learned.yaml (one axis) and
//     scenarios/paper_robot_accurate_sine.yaml (two), both cut to 20 samples; what loads is applied at the
//     start of a run of 4 samples, and must keep the promises of load_learned (every slot value inside its
//     range, at most one fact per axis, an axis the run has);
//   - as a CSV trajectory (read_csv_trajectory) for the axes y (sample time 1) and q1, q2 (0.01); what
//     loads has a value for every axis and row, within max_signal_magnitude.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_common.hpp"
#include "kbc/sim/learned.hpp"
#include "kbc/sim/runner.hpp"
#include "kbc/sim/scenario.hpp"
#include "kbc/sim/trajectory.hpp"

namespace fs = std::filesystem;

namespace {

fs::path input_file;

void remove_input() {
  std::error_code ec;
  if (!input_file.empty()) fs::remove(input_file, ec);
}

const fs::path& input_path() {
  static const fs::path path = [] {
    std::error_code ec;
    fs::path tmp = fs::temp_directory_path(ec);
    if (ec) tmp = "/tmp";
    input_file = tmp / ("kbc-fuzz-learned-csv-" + std::to_string(::getpid()));
    std::atexit(remove_input);
    return input_file;
  }();
  return path;
}

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_learned_csv: FINDING: %s\n", what.c_str());
  std::abort();
}

kbc::sim::Scenario load_fixed(const char* relative) {
  kbc::Diagnostics d;
  auto s = kbc::sim::load_scenario(std::string(KBC_SOURCE_DIR) + "/" + relative, {{"steps", "20"}}, d);
  if (!s) finding(std::string("cannot load ") + relative + ": " + d.format());
  return *s;
}

const std::vector<kbc::sim::Scenario>& scenarios() {
  static const std::vector<kbc::sim::Scenario> all = {load_fixed("scenarios/paper_linear_sine_learned.yaml"),
                                                      load_fixed("scenarios/paper_robot_accurate_sine.yaml")};
  return all;
}

void learned(const std::string& path, const kbc::sim::Scenario& scenario) {
  const int axes = scenario.subsystem->axes();
  kbc::Diagnostics d;
  auto knowledge = kbc::sim::load_learned(path, *scenario.rules, scenario.parameters, axes, d);
  (void)d.format();
  if (!knowledge) {
    if (!d.has_errors()) finding("no learned knowledge and no error");
    return;
  }
  if (d.has_errors()) finding("learned knowledge loaded with errors");
  const auto& binding = *scenario.rules->find_binding("learned");
  const kbc::Template& t = scenario.rules->templates[*scenario.rules->find_template(binding.value)];
  const auto axis_slot = t.slot("axis");
  std::vector<bool> seen(static_cast<std::size_t>(axes), false);
  for (std::size_t i = 0; i < knowledge->facts.size(); ++i) {
    const auto& fact = knowledge->facts[i];
    if (fact.size() != t.slots.size()) finding("a learned fact of the wrong size");
    for (std::size_t s = 0; s < fact.size(); ++s)
      if (!t.admits(static_cast<int>(s), fact[s])) finding("a learned slot value outside its range");
    const double axis = axis_slot ? fact[static_cast<std::size_t>(*axis_slot)] : static_cast<double>(i);
    if (!(axis >= 0 && axis < axes) || seen[static_cast<std::size_t>(axis)])
      finding("a learned fact for a bad or repeated axis");
    seen[static_cast<std::size_t>(axis)] = true;
  }
  kbc::sim::RunOptions options;
  options.before_step = [&](long k, kbc::Controller& c) {
    if (k == 0) kbc::sim::apply_learned(*knowledge, c);
  };
  options.stop_after = 3;
  kbc::Diagnostics run;
  if (!kbc::sim::run_scenario(scenario, options, run))
    finding("the run with learned knowledge failed: " + run.format());
}

void csv(const std::string& path, const std::vector<std::string>& axes, double sample_time) {
  kbc::Diagnostics d;
  auto table = kbc::sim::read_csv_trajectory(path, axes, sample_time, d);
  (void)d.format();
  if (!table) {
    if (!d.has_errors()) finding("no CSV trajectory and no error");
    return;
  }
  if (d.has_errors()) finding("CSV trajectory loaded with errors");
  for (int a = 0; a < static_cast<int>(axes.size()); ++a)
    if (!(table->magnitude_bound(a, table->length() - 1) <= kbc::sim::max_signal_magnitude))
      finding("a CSV trajectory value that is not finite or too large");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kbc::fuzz::max_input_bytes) return 0;
  try {
    const std::string path = input_path().string();
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
      if (!out) finding("cannot write " + path);
    }
    for (const auto& scenario : scenarios()) learned(path, scenario);
    csv(path, {"y"}, 1.0);
    csv(path, {"q1", "q2"}, 0.01);
  } catch (const std::exception& e) {
    kbc::fuzz::exception_finding("fuzz_learned_csv", e.what());
  } catch (...) {
    kbc::fuzz::exception_finding("fuzz_learned_csv", "not a std::exception");
  }
  return 0;
}
