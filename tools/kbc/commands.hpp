// The kbc subcommands: each adds itself to the CLI11 app; when chosen, it runs and sets the exit
// code. Results go to stdout, diagnostics to stderr; exit codes as README.md lists them.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "kbc/rules/diagnostics.hpp"
#include "kbc/sim/scenario.hpp"

namespace kbc::cli {

using namespace kbc::sim;  // the commands are thin: what they run is kbc::sim

inline constexpr int exit_ok = 0, exit_failed = 1, exit_usage = 64, exit_invalid = 65, exit_missing = 66,
                     exit_internal = 70, exit_cannot_create = 73, exit_io_error = 74;

// Prints the diagnostics and maps them to 0, 65 (invalid) or 66 (missing input); to 64 (usage) when
// every error is in a value given on the command line (--set, --grid, --steps), none in a file.
int exit_for(const Diagnostics& diagnostics);
bool only_command_line_errors(const Diagnostics& diagnostics);

// The longest --pace, in seconds per sample.
inline constexpr int max_pace_seconds = 3600;
// CLI11 checks of --steps (a whole number from 1 to max_scenario_steps) and --pace (a finite number of
// seconds from 0 to max_pace_seconds), each saying what is wrong with the value.
CLI::Validator steps_value();
CLI::Validator sample_value();  // a sample number k: a whole number from 0 to max_scenario_steps ("" is not 0)
// A comma list of sample numbers, every item one (so "5,,6" and "5," are refused), and the numbers of such lists.
CLI::Validator sample_list();
std::vector<long> samples_of(const std::vector<std::string>& lists);
CLI::Validator pace_value();
CLI::Validator file_name();  // a non-empty path (--resume "" would silently mean no file)
// KEY.PATH=VALUE options; nullopt (after saying why) when one is malformed.
std::optional<std::vector<Override>> parse_overrides(const std::vector<std::string>& sets, const char* command);
// The --set options, then --steps as a `steps` override when it is positive; nullopt as parse_overrides.
std::optional<std::vector<Override>> scenario_overrides(const std::vector<std::string>& sets, long steps,
                                                        const char* command);
// The scenario FILE as a command runs it, with scenario_overrides(sets, steps) applied; warnings stay in
// `diagnostics`. nullopt, after saying why, when it cannot: `exit_code` is then exit_usage (a malformed
// --set) or exit_for(diagnostics).
std::optional<Scenario> load_command_scenario(const std::string& file, const std::vector<std::string>& sets, long steps,
                                              const char* command, Diagnostics& diagnostics, int& exit_code);

void add_run_command(CLI::App& app, int& exit_code);
void add_validate_command(CLI::App& app, int& exit_code);
void add_test_command(CLI::App& app, int& exit_code);
void add_explain_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_compile_command(CLI::App& app, int& exit_code);

}  // namespace kbc::cli
