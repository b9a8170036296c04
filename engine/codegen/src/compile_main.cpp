// kbc_compile_rules RULES OUT SYMBOL: the build-time generator behind the CMake function kbc_compile_rules()
// (engine/codegen/CMakeLists.txt); `kbc compile` does the same for users. Exit codes as the CLI's: 64 usage, 65
// invalid rules, 66 rules missing, 73 cannot create OUT, 74 an I/O error writing it.
#include <fstream>
#include <iostream>

#include "kbc/codegen/codegen.hpp"
#include "kbc/rules/rule_base.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: kbc_compile_rules RULES OUT SYMBOL\n";
    return 64;
  }
  kbc::Diagnostics diagnostics;
  auto rules = kbc::RuleBase::load_file(argv[1], diagnostics);
  std::cerr << diagnostics.format();
  if (!rules) return diagnostics.failure() == kbc::LoadFailure::missing ? 66 : 65;
  std::ofstream out(argv[2], std::ios::binary | std::ios::trunc);
  if (!out) {
    std::cerr << argv[2] << ": error: cannot create the file\n";
    return 73;
  }
  out << kbc::generate_compiled_rules(*rules, argv[3]);
  out.close();
  if (!out) {
    std::cerr << argv[2] << ": error: writing failed\n";
    return 74;
  }
  return 0;
}
