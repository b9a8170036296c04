// kbc::codegen, the opt-in rules-to-C++ generator (not part of kbc::engine): what `kbc compile` and the
// CMake function kbc_compile_rules() (engine/codegen/CMakeLists.txt) write. A host links the generated file with
// kbc::engine and passes its CompiledRuleBase in EngineOptions::compiled (kbc/rules/compiled.hpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/compiled.hpp"

namespace kbc {

// The C++ source of `rules` compiled: one translation unit defining `extern const kbc::CompiledRuleBase
// SYMBOL` at global scope (SYMBOL a C++ identifier). Deterministic. Units for different symbols can be
// concatenated into one file.
std::string generate_compiled_rules(const RuleBase& rules, std::string_view symbol);

// A translation unit defining `extern const kbc::CompiledExpression SYMBOL[]` (kbc/rules/compiled.hpp),
// expressions[i] at i.
std::string generate_compiled_expressions(const std::vector<const Expression*>& expressions, std::string_view symbol);

}  // namespace kbc
