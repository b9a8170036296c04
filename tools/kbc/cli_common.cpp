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

}  // namespace kbc::cli
