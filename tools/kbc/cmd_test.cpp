// kbc test: YAML rule tests.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "kbc/sim/rule_test.hpp"

namespace kbc::cli {

namespace {

int test(const std::vector<std::string>& files) {
  RuleTestSummary total;
  int worst = exit_ok;
  for (const auto& file : files) {
    Diagnostics diagnostics;
    const auto summary = run_rule_tests(file, std::cout, diagnostics);
    if (diagnostics.has_errors()) {
      const int code = exit_for(diagnostics);
      if (code == exit_missing || worst == exit_ok) worst = code;
    }
    total.passed += summary.passed;
    total.failed += summary.failed;
  }
  std::cout << total.passed << " passed, " << total.failed << " failed\n";
  if (worst != exit_ok) return worst;
  return total.failed > 0 ? exit_failed : exit_ok;
}

}  // namespace

void add_test_command(CLI::App& app, int& exit_code) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("test", "Run YAML rule tests: given facts, expect these firings and slot values");
  cmd->footer(
      "Examples:\n  kbc test tests/rules/*.yaml\n"
      "Exit codes: 0 all passed, 1 a test failed, 64 usage, 65 an invalid test file, 66 a missing one, 70 internal\n"
      "error");
  cmd->add_option("files", *files, "Rule test files")->required();
  cmd->callback([files, &exit_code] { exit_code = test(*files); });
}

}  // namespace kbc::cli
