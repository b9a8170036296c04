#include "compile_rules.hpp"

#include <cctype>

#include "kbc/codegen/codegen.hpp"
#include "kbc/rules/rule_base.hpp"
#include "kbc/sim/atomic_write.hpp"

namespace kbc::cli {

namespace {
bool identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  return true;
}
}  // namespace

int compile_rule_file(const std::string& rules_path, const std::string& out, const std::string& symbol,
                      std::ostream& errors) {
  if (!identifier(symbol)) {
    errors << "error: --symbol '" << symbol << "' is not a C++ identifier\n";
    return 64;
  }
  Diagnostics diagnostics;
  auto rules = RuleBase::load_file(rules_path, diagnostics);
  errors << diagnostics.format();
  if (!rules) return diagnostics.failure() == LoadFailure::missing ? 66 : 65;
  const sim::WriteStatus written = sim::write_file_atomically(out, generate_compiled_rules(*rules, symbol));
  if (!written) {
    errors << written.message << "\n";
    return written.code;
  }
  return 0;
}

}  // namespace kbc::cli
