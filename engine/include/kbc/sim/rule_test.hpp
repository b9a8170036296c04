// `kbc test`: YAML rule tests for knowledge engineers. Given facts and parameters, expect these rules
// to fire in this order and these slot values (with tolerances). See tests/rules/ for examples.
#pragma once

#include <ostream>
#include <string>

#include "kbc/rules/diagnostics.hpp"

namespace kbc::sim {

struct RuleTestSummary {
  int passed = 0;
  int failed = 0;
};

// Runs every test in `file`, printing one line per test (and why a failure failed) to `out`.
// An invalid test file adds diagnostics and runs nothing.
RuleTestSummary run_rule_tests(const std::string& file, std::ostream& out, Diagnostics& diagnostics);

}  // namespace kbc::sim
