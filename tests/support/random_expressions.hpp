// Random expressions for the tests that hold one evaluator to another (test_expression_fused.cpp,
// test_compiled.cpp and the generator of the compiled code it runs, tests/compiled/): the names they use
// and the grammar they come from.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/expression.hpp"

namespace kbc_test {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// Both NaN counts as equal (the payload is the hardware's business); anything else must match in every bit,
// so -0 and 0 differ.
inline bool same_bits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The values the slots and parameters take, one set per run: ordinary, signed zeros, NaN, infinities.
struct Inputs {
  double slots[2][3];
  double parameters[3];
};
inline const std::vector<Inputs>& input_sets() {
  static std::vector<Inputs> sets{
      {{{1.5, -2.0, 0.25}, {3.0, 0.0, -7.5}}, {0.6, 2.0, -1.0}},
      {{{0.0, -0.0, 1.0}, {-1.0, 1e308, -1e-308}}, {0.0, -0.0, 0.5}},
      {{{nan, 1.0, -1.0}, {2.0, nan, 0.0}}, {nan, 1.0, 3.0}},
      {{{inf, -inf, 0.0}, {1.0, inf, nan}}, {-inf, inf, 0.0}},
      {{{-3.0, 3.0, 2.0}, {-2.0, 2.0, 4.0}}, {1.0, 0.0, -0.5}},
      // Full mantissas, where a last-bit difference shows (x * x and the library's pow(x, 2) differ
      // for 0x1.6a99d363d9f8ap+0).
      {{{0x1.6a99d363d9f8ap+0, 3.4596631506985247, 0.7390851332151607},
        {-2.718281828459045, 1e-310, 12345.678901234567}},
       {0.30000000000000004, 1.4142135623730951, -0.5772156649015329}},
  };
  static const bool with_random = [] {  // and a few drawn at random, with 53-bit mantissas
    std::mt19937_64 random(20261216u);
    std::uniform_real_distribution<double> value(-8.0, 8.0);
    for (int i = 0; i < 12; ++i) {
      Inputs in{};
      for (auto& pattern : in.slots)
        for (double& slot : pattern) slot = value(random);
      for (double& p : in.parameters) p = value(random);
      sets.push_back(in);
    }
    return true;
  }();
  (void)with_random;
  return sets;
}

// Expressions that a compiler seeing a constant would be tempted to compute otherwise than the library
// does (pow(x, 2) as x * x, exp and log of constants folded), with the sums and products of full
// mantissas: the random ones are followed by these.
inline const std::vector<std::string>& fixed_expressions() {
  static const std::vector<std::string> list{"a.x ^ 2",
                                             "a.x ^ -1",
                                             "a.y ^ 3",
                                             "a.x ^ 0.5",
                                             "pow(a.x, 2)",
                                             "pow(b.y, -1)",
                                             "pow(a.z, 2) - a.z * a.z",
                                             "exp(3.4596631506985247)",
                                             "log(3.4596631506985247)",
                                             "pow(1.7, 3.3)",
                                             "exp(a.x)",
                                             "log(a.y) - 0.1",
                                             "(a.x - b.x) ^ 2 - p",
                                             "a.x * 0.1 + b.y * 0.7",
                                             "a.x / 3",
                                             "sqrt(2) * a.x",
                                             "a.x % 0.3",
                                             "0.1 + 0.2 - p",
                                             "a.x * a.y + a.z",
                                             "a.x * a.y - b.x * b.y",
                                             "(a.x + 1e-16) - a.x",
                                             "-(a.x - a.y)",
                                             "a.x * 1 + 0",
                                             "clamp(a.x * q, r, p) ^ 2",
                                             "exp(log(a.y))",
                                             "p ^ q"};
  return list;
}

// Patterns a and b with slots x, y, z; parameters p, q, r; host functions h0(), h1(v), h2(u, v), h3(u, v, w).
class Names final : public kbc::NameResolver {
 public:
  std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const override {
    const int pattern = variable == "a" ? 0 : variable == "b" ? 1 : -1;
    const int index = slot == "x" ? 0 : slot == "y" ? 1 : slot == "z" ? 2 : -1;
    if (pattern < 0 || index < 0) {
      error = "no such slot";
      return std::nullopt;
    }
    return SlotRef{pattern, index};
  }
  std::optional<int> parameter(std::string_view name) const override {
    if (name == "p") return 0;
    if (name == "q") return 1;
    if (name == "r") return 2;
    return std::nullopt;
  }
  std::optional<HostRef> host_function(std::string_view name) const override {
    if (name.size() == 2 && name[0] == 'h' && name[1] >= '0' && name[1] <= '3')
      return HostRef{name[1] - '0', name[1] - '0'};
    return std::nullopt;
  }
  bool host_calls_allowed() const override { return true; }
  std::vector<std::string> names() const override { return {"p", "q", "r"}; }
};

// Random expressions from a small grammar. The choices come straight from mt19937's output, whose
// sequence the standard fixes, so every platform tests the same expressions.
class Generator {
 public:
  explicit Generator(std::uint32_t seed) : random_(seed) {}
  std::string expression(int depth) {
    if (depth <= 0 || pick(4) == 0) return leaf();
    switch (pick(9)) {
      case 0: return unary_op() + "(" + expression(depth - 1) + ")";
      case 1:
      case 2:
      case 3: return "(" + expression(depth - 1) + " " + binary_op() + " " + expression(depth - 1) + ")";
      case 4: return "(" + expression(depth - 1) + " " + binary_op() + " " + leaf() + ")";
      case 5: return "(" + leaf() + " " + binary_op() + " " + expression(depth - 1) + ")";
      case 6: return "(" + expression(depth - 1) + " ? " + expression(depth - 1) + " : " + expression(depth - 1) + ")";
      case 7: return call(depth);
      default: return "(" + expression(depth - 1) + (pick(2) ? " && " : " || ") + expression(depth - 1) + ")";
    }
  }

 private:
  int pick(int n) { return static_cast<int>(random_() % static_cast<std::uint32_t>(n)); }
  std::string leaf() {
    static const char* const leaves[] = {"a.x", "a.y", "a.z", "b.x", "b.y", "b.z",   "p",    "q",     "r",
                                         "0",   "1",   "2",   "0.5", "3",   "1e308", "true", "false", "1e-300"};
    return leaves[pick(static_cast<int>(std::size(leaves)))];
  }
  std::string unary_op() {
    static const char* const ops[] = {"-", "!", "not ", "+"};
    return ops[pick(4)];
  }
  std::string binary_op() {
    static const char* const ops[] = {"+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=", "==", "!="};
    return ops[pick(12)];
  }
  std::string call(int depth) {
    static const char* const one[] = {"abs", "sign", "sqrt", "exp", "log", "floor", "ceil"};
    std::string name;
    int args = 0;
    switch (pick(6)) {
      case 0:
        name = one[pick(7)];
        args = 1;
        break;
      case 1:
        name = pick(2) ? "min" : "max";
        args = 2 + (pick(3) == 0 ? pick(7) : 0);
        break;
      case 2:
        name = "clamp";
        args = 3;
        break;
      case 3:
        name = "pow";
        args = 2;
        break;
      default: args = pick(4); name = "h" + std::to_string(args);
    }
    std::string text = name + "(";
    for (int i = 0; i < args; ++i) text += (i ? ", " : "") + expression(depth - 1);
    return text + ")";
  }
  std::mt19937 random_;
};

}  // namespace kbc_test
