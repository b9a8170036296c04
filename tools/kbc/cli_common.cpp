// Helpers shared by the kbc subcommands.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "commands.hpp"

namespace kbc::cli {

int exit_for(const Diagnostics& d) {
  std::cerr << d.format();
  switch (d.failure()) {
    case LoadFailure::missing: return exit_missing;
    case LoadFailure::invalid: return only_command_line_errors(d) ? exit_usage : exit_invalid;
    case LoadFailure::none: return exit_ok;
  }
  return exit_internal;
}

bool only_command_line_errors(const Diagnostics& d) {
  return std::all_of(d.items().begin(), d.items().end(),
                     [](const Diagnostic& x) { return x.severity != Severity::error || on_command_line(x.where); });
}

namespace {
// A whole number from `least` to max_scenario_steps, said what is wrong with the value otherwise.
CLI::Validator whole_number(long least, const char* unit, const char* name) {
  const std::string range = std::to_string(least) + " to " + std::to_string(max_scenario_steps);
  return CLI::Validator(
      [range, least, unit](std::string& text) -> std::string {
        const std::size_t sign = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
        if (text.size() == sign || text.find_first_not_of("0123456789", sign) != std::string::npos)
          return "must be a whole number from " + range + ", got '" + text + "'";
        long long n = 0;
        const auto [end, error] = std::from_chars(text.data() + sign, text.data() + text.size(), n);
        if (text[0] != '-' && (error == std::errc::result_out_of_range || n > max_scenario_steps))
          return "'" + text + "' is too large: at most " + std::to_string(max_scenario_steps) + unit;
        if (text[0] == '-' || n < least) return "must be at least " + std::to_string(least) + ", got '" + text + "'";
        return std::string();
      },
      range, name);
}
}  // namespace

CLI::Validator steps_value() { return whole_number(1, " steps", "STEPS"); }
CLI::Validator sample_value() { return whole_number(0, "", "K"); }

CLI::Validator sample_list() {
  const CLI::Validator one = sample_value();
  return CLI::Validator(
      [one](std::string& text) -> std::string {
        // Split here, not by CLI11's delimiter: that drops empty items, and "5,,6" would pass as "5,6".
        for (std::size_t begin = 0;;) {
          const std::size_t end = std::min(text.find(',', begin), text.size());
          std::string item = text.substr(begin, end - begin);
          if (std::string problem = one(item); !problem.empty())
            return text.find(',') == std::string::npos ? problem : problem + " in '" + text + "'";
          if (end == text.size()) return std::string();
          begin = end + 1;
        }
      },
      "K[,K...]", "K_LIST");
}

std::vector<long> samples_of(const std::vector<std::string>& lists) {
  std::vector<long> samples;
  for (const std::string& text : lists)
    for (std::size_t begin = 0;;) {
      const std::size_t end = std::min(text.find(',', begin), text.size());
      samples.push_back(std::stol(text.substr(begin, end - begin)));  // checked by sample_list()
      if (end == text.size()) break;
      begin = end + 1;
    }
  return samples;
}

CLI::Validator file_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "must name a file, got ''" : std::string(); }, "",
      "FILE");
}

CLI::Validator pace_value() {
  const std::string range = "0 to " + std::to_string(max_pace_seconds) + " s";
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        char* end = nullptr;
        const double seconds = std::strtod(text.c_str(), &end);
        const bool number = !text.empty() && end == text.c_str() + text.size() && std::isfinite(seconds);
        if (!number || seconds < 0 || seconds > max_pace_seconds)
          return "must be a number of seconds from " + range + ", got '" + text + "'";
        return std::string();
      },
      range, "SECONDS");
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
  if (overrides && steps > 0)
    overrides->push_back({"steps", std::to_string(steps), "--steps " + std::to_string(steps)});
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
