// Fuzz target: the rule-file loader (RuleBase::load_string), then a few firings of the engine on
// whatever it loads. Any input must give a rule base or diagnostics: never a crash, never a throw.
#include <exception>
#include <string>

#include "fuzz_common.hpp"
#include "kbc/rules/rule_base.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kbc::fuzz::max_input_bytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    kbc::Diagnostics diagnostics;
    auto rules = kbc::RuleBase::load_string(text, "fuzz.yaml", diagnostics);
    if (rules && diagnostics.has_errors()) kbc::fuzz::exception_finding("fuzz_rules", "a rule base with errors");
    if (!rules && !diagnostics.has_errors()) kbc::fuzz::exception_finding("fuzz_rules", "no rule base and no error");
    (void)diagnostics.format();
    kbc::fuzz::exercise_engine(rules, "fuzz_rules");
  } catch (const std::exception& e) {
    kbc::fuzz::exception_finding("fuzz_rules", e.what());
  } catch (...) {
    kbc::fuzz::exception_finding("fuzz_rules", "not a std::exception");
  }
  return 0;
}
