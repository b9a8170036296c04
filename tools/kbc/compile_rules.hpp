// Writing a rule file's compiled form (kbc/rules/compiled.hpp) to a C++ file: what `kbc compile` and the
// build's bootstrap generator (kbc_compile_rules, which compiles rules/*.yaml into kbc itself) both run.
#pragma once

#include <ostream>
#include <string>

namespace kbc::cli {

// Loads RULES, generates the C++ defining SYMBOL and writes it to OUT (write_file_atomically, so OUT is
// either the whole new file or untouched). Diagnostics go to `errors`. Returns 0, 64 (SYMBOL not a C++
// identifier), 65 (RULES invalid), 66 (RULES missing), 73 (OUT cannot be created) or 74 (an I/O error
// writing it).
int compile_rule_file(const std::string& rules, const std::string& out, const std::string& symbol,
                      std::ostream& errors);

}  // namespace kbc::cli
