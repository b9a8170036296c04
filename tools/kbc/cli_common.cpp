// Helpers shared by the kbc subcommands.
#include <iostream>

#include "commands.hpp"

namespace kbc::cli {

int exit_for(const Diagnostics& d) {
  std::cerr << d.format();
  switch (d.failure()) {
    case LoadFailure::missing: return exit_missing;
    case LoadFailure::invalid: return exit_invalid;
    case LoadFailure::none: return exit_ok;
  }
  return exit_internal;
}

std::optional<std::vector<Override>> parse_overrides(const std::vector<std::string>& sets, const char* command) {
  std::vector<Override> out;
  for (const auto& s : sets) {
    auto o = parse_override(s);
    if (!o) {
      std::cerr << "kbc " << command << ": --set takes KEY.PATH=VALUE, got '" << s << "'\n";
      return std::nullopt;
    }
    out.push_back(*o);
  }
  return out;
}

std::optional<std::vector<Override>> scenario_overrides(const std::vector<std::string>& sets, long steps,
                                                        const char* command) {
  auto overrides = parse_overrides(sets, command);
  if (overrides && steps > 0) overrides->push_back({"steps", std::to_string(steps)});
  return overrides;
}

std::optional<Scenario> load_command_scenario(const std::string& file, const std::vector<std::string>& sets, long steps,
                                              const char* command, Diagnostics& diagnostics, int& exit_code) {
  const auto overrides = scenario_overrides(sets, steps, command);
  if (!overrides) {
    exit_code = exit_usage;
    return std::nullopt;
  }
  auto scenario = load_scenario(file, *overrides, diagnostics);
  if (!scenario) exit_code = exit_for(diagnostics);
  return scenario;
}

}  // namespace kbc::cli
