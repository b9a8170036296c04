// kbc_compile_rules RULES OUT SYMBOL: the build's generator of compiled rule bases (tools/CMakeLists.txt
// compiles rules/*.yaml into kbc with it). `kbc compile` does the same for users.
#include <iostream>

#include "compile_rules.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: kbc_compile_rules RULES OUT SYMBOL\n";
    return 64;
  }
  return kbc::cli::compile_rule_file(argv[1], argv[2], argv[3], std::cerr);
}
