// Fuzz target: the scenario loader (load_scenario), which reads a file: each input is written to
// SANDBOX/scenarios/input.yaml, where SANDBOX is a private temporary directory whose links make the
// relative paths of the seeds resolve: ../rules and ../plants (the repository's), support/ and
// ../support (tests/bad/support) and the CSV files of tests/bad/csv. Lines `#override PATH=VALUE`
// (YAML comments) are also passed as `--set PATH=VALUE` overrides. A loaded rule base runs for a
// few firings, as in fuzz_rules.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_common.hpp"
#include "kbc/sim/scenario.hpp"

namespace fs = std::filesystem;

namespace {

fs::path sandbox_root;

void remove_sandbox() {
  std::error_code ec;
  if (!sandbox_root.empty()) fs::remove_all(sandbox_root, ec);
}

// Created once per process; removed at exit.
const fs::path& scenario_path() {
  static const fs::path path = [] {
    const fs::path source(KBC_SOURCE_DIR);
    std::error_code ec;
    fs::path tmp = fs::temp_directory_path(ec);
    if (ec) tmp = "/tmp";
    // Sandboxes of processes that are gone (a finding aborts before atexit) are removed first.
    for (const auto& entry : fs::directory_iterator(tmp, ec)) {
      const std::string name = entry.path().filename().string(), prefix = "kbc-fuzz-scenario-";
      if (name.rfind(prefix, 0) == 0 && !fs::exists("/proc/" + name.substr(prefix.size()), ec))
        fs::remove_all(entry.path(), ec);
    }
    sandbox_root = tmp / ("kbc-fuzz-scenario-" + std::to_string(::getpid()));
    fs::remove_all(sandbox_root, ec);
    fs::create_directories(sandbox_root / "scenarios");
    fs::create_directory_symlink(source / "rules", sandbox_root / "rules");
    fs::create_directory_symlink(source / "plants", sandbox_root / "plants");
    fs::create_directory_symlink(source / "tests" / "bad" / "support", sandbox_root / "support", ec);
    fs::create_directory_symlink(source / "tests" / "bad" / "support", sandbox_root / "scenarios" / "support", ec);
    for (const auto& entry : fs::directory_iterator(source / "tests" / "bad" / "csv", ec))
      if (entry.path().extension() == ".csv")
        fs::create_symlink(entry.path(), sandbox_root / "scenarios" / entry.path().filename(), ec);
    std::atexit(remove_sandbox);
    return sandbox_root / "scenarios" / "input.yaml";
  }();
  return path;
}

std::vector<kbc::sim::Override> overrides_in(const std::string& text) {
  std::vector<kbc::sim::Override> out;
  std::istringstream in(text);
  std::string line;
  const std::string mark = "#override ";
  while (std::getline(in, line) && out.size() < 8)
    if (line.rfind(mark, 0) == 0)
      if (auto o = kbc::sim::parse_override(line.substr(mark.size()))) out.push_back(*o);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kbc::fuzz::max_input_bytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const fs::path& path = scenario_path();
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      if (!out) {
        std::fprintf(stderr, "fuzz_scenario: cannot write %s\n", path.c_str());
        std::abort();
      }
    }
    kbc::Diagnostics diagnostics;
    auto scenario = kbc::sim::load_scenario(path.string(), overrides_in(text), diagnostics);
    if (!scenario && !diagnostics.has_errors())
      kbc::fuzz::exception_finding("fuzz_scenario", "no scenario and no error");
    (void)diagnostics.format();
    if (scenario) kbc::fuzz::exercise_engine(scenario->rules, "fuzz_scenario");
  } catch (const std::exception& e) {
    kbc::fuzz::exception_finding("fuzz_scenario", e.what());
  } catch (...) {
    kbc::fuzz::exception_finding("fuzz_scenario", "not a std::exception");
  }
  return 0;
}
