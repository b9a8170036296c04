// evaluate() runs the fused accumulator program the compiler builds next to `code`; these tests hold it
// to evaluate_reference(), the plain stack machine, bit for bit: on hand-written expressions that use
// every instruction and builtin, host calls, short circuits, NaN and infinities and the stack limit,
// and on a few thousand random expressions from a fixed seed.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "kbc/rules/expression.hpp"
#include "random_expressions.hpp"

namespace {

using kbc_test::Generator;
using kbc_test::input_sets;
using kbc_test::Inputs;
using kbc_test::Names;
using kbc_test::same_bits;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// Runs both machines on one input set, with host functions that record every call, and compares results
// and calls.
struct Run {
  double value = 0.0;
  std::vector<double> calls;  // host index, then its arguments, for every call in order
};
Run run(const kbc::Expression& expression, const Inputs& inputs, bool fused) {
  Run out;
  const double* facts[2] = {inputs.slots[0], inputs.slots[1]};
  auto recorder = [&out](int index) {
    return kbc::HostFunction([&out, index](const double* args, int count) {
      out.calls.push_back(index);
      double sum = 0.5 * index;
      for (int i = 0; i < count; ++i) {
        out.calls.push_back(args[i]);
        sum = sum * 1.5 - args[i];
      }
      return sum;
    });
  };
  const kbc::HostFunction host[4] = {recorder(0), recorder(1), recorder(2), recorder(3)};
  const auto calls_of = kbc::host_calls_of(host, 4);
  kbc::EvalContext context;
  context.facts = facts;
  context.parameters = inputs.parameters;
  context.host = calls_of.data();
  out.value = fused ? kbc::evaluate(expression, context) : kbc::evaluate_reference(expression, context);
  return out;
}

// Compiles `text` (which must compile) and checks evaluate() against evaluate_reference() on every input
// set. Returns the expression for further checks.
kbc::Expression check_same(const std::string& text) {
  Names names;
  kbc::CompileError error;
  auto expression = kbc::compile_expression(text, names, error);
  INFO(text << " -> error at " << error.offset << ": " << error.message);
  REQUIRE(expression);
  REQUIRE_FALSE(expression->fused.empty());
  REQUIRE(expression->fused.back().op == kbc::FusedOp::end);
  for (const Inputs& inputs : input_sets()) {
    const Run fused = run(*expression, inputs, true);
    const Run reference = run(*expression, inputs, false);
    INFO("fused " << fused.value << ", reference " << reference.value);
    CHECK(same_bits(fused.value, reference.value));
    REQUIRE(fused.calls.size() == reference.calls.size());
    for (std::size_t i = 0; i < fused.calls.size(); ++i) CHECK(same_bits(fused.calls[i], reference.calls[i]));
  }
  return *expression;
}

std::string repeat_call(const std::string& name, int arguments, const std::string& leaf, int levels) {
  if (levels == 0) return leaf;
  std::string text = name + "(";
  for (int i = 0; i < arguments - 1; ++i) text += leaf + ", ";
  return text + repeat_call(name, arguments, leaf, levels - 1) + ")";
}

}  // namespace

TEST_CASE("the fused program gives the reference machine's result for every instruction and builtin",
          "[expression][fused]") {
  const std::vector<std::string> leaves{"a.x", "b.y", "p", "r", "2", "0", "-0"};
  const std::vector<std::string> ops{"+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=", "==", "!=", "&&", "||"};
  // every operation with every kind of operand on either side, and with computed operands
  for (const auto& op : ops) {
    for (const auto& left : leaves)
      for (const auto& right : leaves) check_same(left + " " + op + " " + right);
    check_same("(a.x + 1) " + op + " (b.z * 2)");
    check_same("a.x " + op + " (b.z * 2)");
    check_same("(a.x + 1) " + op + " b.z");
    check_same("p " + op + " h1(a.x)");
    check_same("h1(a.x) " + op + " q");
    check_same("1 + (a.y " + op + " (p - a.z))");
  }
  for (const std::string text : {
           // the paper's action values (rules/paper.yaml), with a.x, b.y... for its slots
           "a.y - (a.y - a.z) * p",
           "a.x + (a.y - a.x) * p",
           "b.z + (b.x == -1 ? 1 : 0)",
           "h2(a.x, a.z) - b.y",
           "clamp(b.x + (b.y < b.z ? a.z : 0), p + q, r - q)",
           "b.x >= 2 ? b.y + ((a.z - b.z) ^ 2 - b.y) * max(p, 1 / (b.x - 1)) : 0",
           // unary operators and truth
           "-a.x",
           "!a.x",
           "not b.y",
           "- -a.z",
           "!!p",
           "-(a.x * b.y)",
           "+a.x",
           // builtins: every one, min and max with 2 to 8 arguments
           "abs(a.x)",
           "sign(a.y)",
           "sign(b.z)",
           "sqrt(b.x)",
           "exp(a.z)",
           "log(b.x)",
           "floor(a.x)",
           "ceil(a.y)",
           "clamp(a.x, a.y, a.z)",
           "clamp(p, -1, 1)",
           "pow(a.x, b.y)",
           "pow(2, p)",
           "min(a.x, a.y)",
           "max(a.x, a.y)",
           "min(p, q, r)",
           "max(a.x, b.y, 3, p)",
           "min(a.x, a.y, a.z, b.x, b.y, b.z, p, q)",
           "max(a.x, a.y, a.z, b.x, b.y, b.z, p, q)",
           "min(1 + a.x, 2)",
           "max(a.x, -0)",
           "min(-0, 0)",
           "max(0, -0)",
           // host functions: no arguments on an empty stack and above values, and as arguments
           "h0()",
           "h0() + 1",
           "1 + h0()",
           "a.x - h0()",
           "h1(h0())",
           "h3(a.x, h0(), b.z)",
           "h2(h1(a.x), h1(b.y))",
           "a.x ? h1(1) : h1(2)",
           "h0() ? h0() : h1(h0())",
           "max(h0(), h1(p), 2)",
           "p - h2(a.x, q) * r",
           // ternaries, nested either way, at the bottom of the stack and above values
           "a.x ? a.y : a.z",
           "1 + (a.x ? 2 : 3)",
           "(a.x ? 2 : 3) + 1",
           "a.x ? b.x ? 1 : 2 : b.y ? 3 : 4",
           "a.x ? 1 : b.x ? 2 : b.y ? 3 : 4",
           "(a.x < p ? a.y : b.y) * (b.z >= q ? 1 : -1)",
           "p - (a.x ? q : r)",
           "min(a.x ? 1 : 2, b.x ? 3 : 4)",
           // && and || short-circuit to 0 and 1, at the bottom of the stack and above values
           "a.x && h1(a.y)",
           "a.x || h1(a.y)",
           "b.y && h1(1) || h1(2)",
           "1 + (a.x && b.y)",
           "2 * (a.x || b.y)",
           "(a.x > 0 && a.y < 0) || (b.x == b.y && !b.z)",
           "a.x and b.y or not p",
           "(a.x || b.x) ? h1(p) : h1(q)",
           "a.x != a.x",
           "a.x == a.x",
           "p != p ? 1 : 2",
           "r < 1 / 0 && 1",
           // NaN and infinities made inside the expression
           "0 / 0",
           "1 / 0",
           "-1 / 0",
           "(0 / 0) == (0 / 0)",
           "(0 / 0) != 1",
           "sqrt(-1) < 1",
           "log(0)",
           "1 % 0",
           "(1 / 0) - (1 / 0)",
           "!(0 / 0)",
           "(0 / 0) ? 1 : 2",
           "(0 / 0) && 1",
           "(0 / 0) || 0",
           "sign(0 / 0)",
           "min(0 / 0, 1)",
           "min(1, 0 / 0)",
           "max(0 / 0, 1)",
           "max(1, 0 / 0)",
           "clamp(0 / 0, 0, 1)",
           "clamp(2, 0 / 0, 1)",
           "2 ^ 1024",
           "(-8) ^ (1 / 3)",
       })
    check_same(text);
}

TEST_CASE("the fused program matches the reference machine at the stack and nesting limits", "[expression][fused]") {
  // 9 levels of 8-argument calls: 7 values held at each level and the innermost leaf, 64 on the stack, the limit
  const kbc::Expression widest = check_same(repeat_call("max", 8, "a.x", 9));
  CHECK(widest.max_stack == kbc::max_expression_stack);
  check_same(repeat_call("min", 8, "p", 8));
  check_same(repeat_call("h3", 3, "b.y", 20));
  // deep right-nested arithmetic keeps every left operand on the stack (2 parentheses a level: 23 of
  // the 48 nestings allowed)
  std::string right_nested = "a.x";
  for (int i = 0; i < 23; ++i) right_nested = "(b.y - (" + right_nested + ") * p)";
  check_same(right_nested);
  std::string left_heavy = "a.x";
  for (int i = 0; i < 40; ++i) left_heavy = "(p + a.z) / (" + left_heavy + " - 1)";
  check_same(left_heavy);
  std::string ternaries = "a.x";
  for (int i = 0; i < 23; ++i)
    ternaries = "(b.x > " + std::to_string(i) + " ? " + ternaries + " : a.z + " + std::to_string(i) + ")";
  check_same(ternaries);
}

TEST_CASE("the fused program matches the reference machine on 4000 random expressions", "[expression][fused]") {
  Generator generator(20240611u);
  Names names;
  int compiled = 0;
  for (int i = 0; i < 4000; ++i) {
    const std::string text = generator.expression(1 + i % 7);
    kbc::CompileError error;
    if (!kbc::compile_expression(text, names, error)) {
      INFO(text << ": " << error.message);
      CHECK(error.message == "expression is too deeply nested");
      continue;
    }
    ++compiled;
    check_same(text);
  }
  CHECK(compiled > 3900);
}

TEST_CASE("a slot, parameter or constant operand is fused into the operation that uses it", "[expression][fused]") {
  using kbc::FusedOp;
  const auto ops = [](const kbc::Expression& e) {
    std::vector<FusedOp> out;
    for (const auto& in : e.fused) out.push_back(in.op);
    return out;
  };
  // n.b - (n.b - n.c) * K: load, subtract a slot, multiply by a parameter, subtract from a slot
  CHECK(ops(check_same("a.y - (a.y - a.z) * p")) == std::vector<FusedOp>{FusedOp::load_slot, FusedOp::subtract_slot,
                                                                         FusedOp::multiply_parameter,
                                                                         FusedOp::rsubtract_slot, FusedOp::end});
  // 2 < x is x > 2
  CHECK(ops(check_same("2 < a.x + 1")) ==
        std::vector<FusedOp>{FusedOp::load_slot, FusedOp::add_constant, FusedOp::greater_constant, FusedOp::end});
  // a leaf left of a host call is read before the call, as in the reference program
  CHECK(ops(check_same("a.x - h1(p)")) == std::vector<FusedOp>{FusedOp::load_slot, FusedOp::push_parameter,
                                                               FusedOp::host, FusedOp::subtract, FusedOp::end});
}

TEST_CASE("an expression built by hand, without a fused program, runs on the reference machine",
          "[expression][fused]") {
  kbc::Expression expression;
  CHECK(kbc::evaluate(expression, kbc::EvalContext{}) == 0.0);
  expression.code = {{kbc::OpCode::constant, 0, 0, 2.5}, {kbc::OpCode::constant, 0, 0, 4.0}, {kbc::OpCode::multiply}};
  CHECK(kbc::evaluate(expression, kbc::EvalContext{}) == 10.0);
}
