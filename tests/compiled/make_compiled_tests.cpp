// Writes the compiled code that tests/sim/test_compiled.cpp holds to the interpreter, into OUT_DIR:
//   expressions.cpp   4000 random expressions and the fixed ones (random_expressions.hpp) compiled, with their texts;
//   random_rules.cpp  the random rule bases of seeds 1..random_seeds + shared_seeds and the fixed ones
//   (random_rule_base.hpp).
// The test draws the same expressions and rule bases from the same seeds and finds these by fingerprint.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "kbc/codegen/codegen.hpp"
#include "kbc/rules/rule_base.hpp"
#include "random_expressions.hpp"
#include "random_rule_base.hpp"
#include "test_compiled_seeds.hpp"

namespace {

bool write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) std::cerr << path << ": error: cannot write\n";
  return static_cast<bool>(out);
}

std::string expressions() {
  kbc_test::Generator generator(kbc_test::expression_seed);
  kbc_test::Names names;
  std::vector<kbc::Expression> compiled;
  std::vector<std::string> texts;
  std::vector<std::string> drawn;
  for (int i = 0; i < kbc_test::expression_count; ++i) drawn.push_back(generator.expression(1 + i % 7));
  for (const auto& text : kbc_test::fixed_expressions()) drawn.push_back(text);
  for (const auto& text : drawn) {
    kbc::CompileError error;
    if (auto e = kbc::compile_expression(text, names, error)) {
      compiled.push_back(std::move(*e));
      texts.push_back(text);
    }
  }
  std::vector<const kbc::Expression*> pointers;
  for (const auto& e : compiled) pointers.push_back(&e);
  std::string out = kbc::generate_compiled_expressions(pointers, "kbc_test_expressions");
  out += "\nextern const char* const kbc_test_expression_texts[];\nconst char* const kbc_test_expression_texts[] = {\n";
  for (const auto& t : texts) out += "    R\"kbc(" + t + ")kbc\",\n";
  out += "};\nextern const int kbc_test_expression_compiled;\nconst int kbc_test_expression_compiled = " +
         std::to_string(texts.size()) + ";\n";
  return out;
}

// `texts` compiled as SYMBOL_PREFIX<first>, <first + 1>, ... and the table TABLE of pointers to them, in
// order; empty (the loader's diagnostics printed) when a text does not load.
std::string compiled_table(const std::vector<std::string>& texts, const std::string& symbol_prefix, int first,
                           const std::string& table_name) {
  std::string out, table;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    kbc::Diagnostics diagnostics;
    auto rules = kbc::RuleBase::load_string(texts[i], symbol_prefix + ".yaml", diagnostics);
    if (!rules) {
      std::cerr << diagnostics.format();
      return {};
    }
    const std::string symbol = symbol_prefix + std::to_string(first + static_cast<int>(i));
    out += kbc::generate_compiled_rules(*rules, symbol) + "\n";
    table += "    &" + symbol + ",\n";
  }
  return out + "extern const kbc::CompiledRuleBase* const " + table_name + "[];\n" +
         "const kbc::CompiledRuleBase* const " + table_name + "[] = {\n" + table + "};\n";
}

std::string random_rules() {
  std::vector<std::string> drawn;
  for (int seed = 1; seed <= kbc_test::random_seeds + kbc_test::shared_seeds; ++seed) {
    kbc_test::Rng rng(static_cast<unsigned>(seed));
    drawn.push_back(seed <= kbc_test::random_seeds ? kbc_test::seeded_rule_base(rng, seed)
                                                   : kbc_test::shared_conditions_rule_base(rng));
  }
  const std::string random = compiled_table(drawn, "kbc_test_random_", 1, "kbc_test_random_rules");
  const std::string fixed = compiled_table(kbc_test::fixed_rule_bases(), "kbc_test_fixed_", 0, "kbc_test_fixed_rules");
  if (random.empty() || fixed.empty()) return {};
  return "// The random rule bases of tests/support/random_rule_base.hpp, compiled.\n" + random + fixed;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_compiled_tests OUT_DIR\n";
    return 64;
  }
  const std::string dir = argv[1];
  const std::string rules = random_rules();
  if (rules.empty()) return 65;
  return write(dir + "/expressions.cpp", expressions()) && write(dir + "/random_rules.cpp", rules) ? 0 : 73;
}
