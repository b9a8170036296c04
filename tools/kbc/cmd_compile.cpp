// kbc compile: a rule file as C++ (kbc/rules/compiled.hpp), for a program that embeds the engine and
// wants its rules at compiled speed; the engine checks the fingerprint and otherwise interprets.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "compile_rules.hpp"

namespace kbc::cli {

void add_compile_command(CLI::App& app, int& exit_code) {
  struct Args {
    std::string rules, out, symbol = "kbc_compiled_rules";
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("compile", "Generate C++ for a rule file's conditions and actions");
  cmd->footer(
      "Examples:\n  kbc compile rules/paper.yaml -o paper_rules.cpp --symbol paper_rules\n"
      "Link the file with kbc::kbc, declare `extern const kbc::CompiledRuleBase paper_rules;` and add\n"
      "&paper_rules to EngineOptions::compiled. Exit codes: 0 written, 64 bad symbol, 65 invalid rules,\n"
      "66 missing rules, 70 internal error, 73 cannot create OUT, 74 an I/O error writing OUT");
  cmd->add_option("rules", args->rules, "Rule file")->required();
  cmd->add_option("-o,--out", args->out, "C++ file to write")->required();
  cmd->add_option("--symbol", args->symbol, "Name of the kbc::CompiledRuleBase it defines")->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = compile_rule_file(args->rules, args->out, args->symbol, std::cerr); });
}

}  // namespace kbc::cli
