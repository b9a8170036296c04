// The expression language: operators and their precedence, short-circuit logic, the ternary, the
// builtins, NaN as false, and compile errors at the exact 0-based offset of the offending token.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine_fixtures.hpp"
#include "kbc/rules/builtins.hpp"
#include "kbc/rules/expression.hpp"

namespace {

// One pattern `n` with slots x and y; parameters gain and limit; host functions count(v), which
// counts its calls and returns v, and zero(), which returns 0.
class TestNames final : public kbc::NameResolver {
 public:
  bool allow_host = true;

  std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const override {
    if (variable != "n") {
      error = "unknown variable '" + std::string(variable) + "'";
      return std::nullopt;
    }
    if (slot == "x") return SlotRef{0, 0};
    if (slot == "y") return SlotRef{0, 1};
    error = "no slot '" + std::string(slot) + "'";
    return std::nullopt;
  }
  std::optional<int> parameter(std::string_view name) const override {
    if (name == "gain") return 0;
    if (name == "limit") return 1;
    return std::nullopt;
  }
  std::optional<HostRef> host_function(std::string_view name) const override {
    if (name == "count") return HostRef{0, 1};
    if (name == "zero") return HostRef{1, 0};
    return std::nullopt;
  }
  bool host_calls_allowed() const override { return allow_host; }
  std::vector<std::string> names() const override { return {"gain", "limit"}; }
};

struct Evaluator {
  TestNames names;
  double slots[2] = {0.0, 0.0};        // n.x, n.y
  double parameters[2] = {2.0, 10.0};  // gain, limit
  int calls = 0;
  kbc::HostFunction host[2] = {
      [this](const double* args, int) {
        ++calls;
        return args[0];
      },
      [](const double*, int) { return 0.0; },
  };
  std::vector<kbc::HostCall> calls_of = kbc::host_calls_of(host, 2);

  double operator()(const std::string& text) {
    kbc::CompileError error;
    auto expression = kbc::compile_expression(text, names, error);
    INFO(text << " -> error at " << error.offset << ": " << error.message);
    REQUIRE(expression);
    const double* facts[1] = {slots};
    kbc::EvalContext context;
    context.facts = facts;
    context.parameters = parameters;
    context.host = calls_of.data();
    return kbc::evaluate(*expression, context);
  }
};

// The error for `text`, which must not compile.
kbc::CompileError error_of(const std::string& text, bool allow_host = true) {
  TestNames names;
  names.allow_host = allow_host;
  kbc::CompileError error;
  error.offset = -1;
  auto expression = kbc::compile_expression(text, names, error);
  INFO(text);
  REQUIRE_FALSE(expression);
  return error;
}

std::string nested(const std::string& open, const std::string& inner, const std::string& close, int depth) {
  std::string text;
  for (int i = 0; i < depth; ++i) text += open;
  text += inner;
  for (int i = 0; i < depth; ++i) text += close;
  return text;
}

}  // namespace

TEST_CASE("a square is x * x, correctly rounded, whether written x ^ 2, pow(x, 2) or with a parameter 2",
          "[expression]") {
  // For this x glibc's pow(x, 2) is one unit in the last place off x * x (as for about 1 argument in
  // 1200, uniform on (-100, 100)): the rules' learned mean squares would differ from C++'s
  // std::pow(x, 2), which compilers turn into x * x.
  const double x = 0x1.6a99d363d9f8ap+0;
  Evaluator eval;
  eval.slots[0] = x;
  eval.parameters[0] = 2.0;  // gain
  for (const char* text : {"n.x ^ 2", "pow(n.x, 2)", "n.x ^ gain", "pow(n.x, gain)"}) {
    INFO(text);
    CHECK(eval(text) == x * x);
    kbc::CompileError error;
    const auto expression = kbc::compile_expression(text, eval.names, error);
    REQUIRE(expression);
    const double* facts[1] = {eval.slots};
    kbc::EvalContext context;
    context.facts = facts;
    context.parameters = eval.parameters;
    CHECK(kbc::evaluate_reference(*expression, context) == x * x);
  }
  CHECK(eval("n.x ^ 3") == kbc::runtime_pow(x, 3));  // other powers: the library's
  eval.slots[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(eval("n.x ^ 2")));
  eval.slots[0] = -std::numeric_limits<double>::infinity();
  CHECK(eval("n.x ^ 2") == std::numeric_limits<double>::infinity());
}

TEST_CASE("multiplication, division and remainder bind tighter than addition and all associate left", "[expression]") {
  Evaluator eval;
  CHECK(eval("1 + 2 * 3") == 7);
  CHECK(eval("(1 + 2) * 3") == 9);
  CHECK(eval("10 - 4 - 3") == 3);
  CHECK(eval("8 / 4 / 2") == 1);
  CHECK(eval("7 % 3") == 1);
  CHECK(eval("7.5 % 2") == 1.5);
  CHECK(eval("1 + 7 % 4 * 2") == 7);  // 1 + ((7 % 4) * 2)
  CHECK(eval("2 * 3 % 4") == 2);      // (2 * 3) % 4, not 2 * (3 % 4) = 6
  CHECK(eval("1e3 + .5") == 1000.5);
  CHECK(eval("true + true + false") == 2);
}

TEST_CASE("^ binds tighter than unary minus and associates right: -2^2 is -4, 2^3^2 is 512", "[expression]") {
  Evaluator eval;
  CHECK(eval("-2^2") == -4);
  CHECK(eval("2^3^2") == 512);
  CHECK(eval("(-2)^2") == 4);
  CHECK(eval("2 * 3^2") == 18);
  CHECK(eval("2^-1") == 0.5);
  CHECK(eval("- -3") == 3);
}

TEST_CASE("comparisons give 1 or 0 and bind looser than arithmetic", "[expression]") {
  Evaluator eval;
  CHECK(eval("1 + 1 == 2") == 1);
  CHECK(eval("3 < 2") == 0);
  CHECK(eval("2 <= 2") == 1);
  CHECK(eval("2 >= 3") == 0);
  CHECK(eval("3 > 2") == 1);
  CHECK(eval("2 != 2") == 0);
  CHECK(eval("2 * 2 != 5") == 1);
  CHECK(eval("1 < 2 == 2 < 3") == 1);  // relational before equality
  eval.slots[0] = 4;
  CHECK(eval("n.x * gain >= 8") == 1);
  CHECK(eval("n.x * gain > limit") == 0);
}

TEST_CASE("and, or and not are the same operators as &&, || and !, with && binding tighter than ||", "[expression]") {
  Evaluator eval;
  CHECK(eval("1 and 0") == 0);
  CHECK(eval("1 && 0") == 0);
  CHECK(eval("2 && 3") == 1);
  CHECK(eval("2 and 3") == 1);
  CHECK(eval("0 or 0") == 0);
  CHECK(eval("0 || 0") == 0);
  CHECK(eval("0 or 5") == 1);
  CHECK(eval("0 || 5") == 1);
  CHECK(eval("not 0") == 1);
  CHECK(eval("!0") == 1);
  CHECK(eval("not 3") == 0);
  CHECK(eval("!3") == 0);
  CHECK(eval("1 || 0 && 0") == 1);  // 1 || (0 && 0); (1 || 0) && 0 would be 0
  CHECK(eval("1 or 0 and 0") == 1);
  CHECK(eval("!1 == 0") == 1);    // (!1) == 0
  CHECK(eval("not 1 < 2") == 1);  // (not 1) < 2; not (1 < 2) would be 0
}

TEST_CASE("the right side of && and || is not evaluated when the left side decides", "[expression]") {
  Evaluator eval;
  CHECK(eval("0 && count(1)") == 0);
  CHECK(eval("false and count(1)") == 0);
  CHECK(eval("1 || count(0)") == 1);
  CHECK(eval("true or count(0)") == 1);
  CHECK(eval.calls == 0);
  CHECK(eval("1 && count(1)") == 1);
  CHECK(eval.calls == 1);
  CHECK(eval("0 || count(0)") == 0);
  CHECK(eval.calls == 2);
  CHECK(eval("0 && count(1) || 1 || count(1)") == 1);
  CHECK(eval.calls == 2);
}

TEST_CASE("a short-circuited host call in a rule's action is not made", "[expression]") {
  engine_test::Bench bench(R"yaml(
kbc: 1
name: short_circuit
templates:
  item: {x: 0, y: -1}
functions:
  count: {args: 1}
rules:
  - name: compute
    match: {n: item}
    if: n.y == -1
    then:
      - set: {n.y: n.x > 0 && count(7) > 0}
)yaml");
  int calls = 0;
  bench.engine.bind_function("count", [&calls](const double* args, int) {
    ++calls;
    return args[0];
  });
  const auto off = bench.add("item", {{"x", 0}});
  bench.engine.run();
  CHECK(bench.get(off, "y") == 0);
  CHECK(calls == 0);
  const auto on = bench.add("item", {{"x", 1}});
  bench.engine.run();
  CHECK(bench.get(on, "y") == 1);
  CHECK(calls == 1);
}

TEST_CASE("a ternary evaluates only the branch it picks, binds loosest and nests to the right", "[expression]") {
  Evaluator eval;
  CHECK(eval("1 ? 2 : 3") == 2);
  CHECK(eval("0 ? 2 : 3") == 3);
  CHECK(eval("0 ? 1 : 0 ? 2 : 3") == 3);
  CHECK(eval("1 ? 0 ? 5 : 6 : 7") == 6);
  CHECK(eval("0 || 1 ? 10 : 20") == 10);
  CHECK(eval("1 + 1 ? 4 : 5") == 4);
  CHECK(eval("1 ? count(8) : count(9)") == 8);
  CHECK(eval.calls == 1);
  CHECK(eval("0 ? count(8) : count(9)") == 9);
  CHECK(eval.calls == 2);
}

TEST_CASE("every builtin computes its mathematical function", "[expression]") {
  Evaluator eval;
  CHECK(eval("abs(-3)") == 3);
  CHECK(eval("abs(2.5)") == 2.5);
  CHECK(eval("min(3, 1, 2)") == 1);
  CHECK(eval("min(5, 3, 9, 1, 7, 2, 8, 4)") == 1);
  CHECK(eval("max(1, 5, 2)") == 5);
  CHECK(eval("max(-1, -5)") == -1);
  CHECK(eval("sign(-2)") == -1);
  CHECK(eval("sign(0)") == 0);
  CHECK(eval("sign(0.1)") == 1);
  CHECK(eval("sqrt(16)") == 4);
  CHECK(eval("exp(0)") == 1);
  CHECK(eval("exp(1)") == Approx(2.718281828459045));
  CHECK(eval("log(1)") == 0);
  CHECK(eval("log(exp(2))") == Approx(2.0));
  CHECK(eval("clamp(5, 0, 3)") == 3);
  CHECK(eval("clamp(-1, 0, 3)") == 0);
  CHECK(eval("clamp(2, 0, 3)") == 2);
  CHECK(eval("pow(2, 10)") == 1024);
  CHECK(eval("pow(9, 0.5)") == 3);
  CHECK(eval("floor(2.7)") == 2);
  CHECK(eval("floor(-1.5)") == -2);
  CHECK(eval("ceil(2.1)") == 3);
  CHECK(eval("ceil(-1.5)") == -1);
  CHECK(eval("zero() + 1") == 1);
}

TEST_CASE("names resolve to slots and parameters, and the expression lists what it reads", "[expression]") {
  TestNames names;
  kbc::CompileError error;
  auto e = kbc::compile_expression("limit + n.y * gain + limit", names, error);
  REQUIRE(e);
  CHECK(e->parameters_used == std::vector<int>{0, 1});
  CHECK(e->patterns_used == 1u);
  CHECK(e->last_pattern() == 0);
  CHECK_FALSE(e->calls_host);
  auto constant = kbc::compile_expression("1 + 2", names, error);
  REQUIRE(constant);
  CHECK(constant->parameters_used.empty());
  CHECK(constant->last_pattern() == -1);
  auto host = kbc::compile_expression("count(1)", names, error);
  REQUIRE(host);
  CHECK(host->calls_host);
  Evaluator eval;
  eval.slots[1] = 3;
  CHECK(eval("limit + n.y * gain + limit") == 26);
}

TEST_CASE("every comparison with NaN is false, != included", "[expression]") {
  Evaluator eval;
  eval.slots[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(eval("n.x < 1") == 0);
  CHECK(eval("n.x <= 1") == 0);
  CHECK(eval("n.x > 1") == 0);
  CHECK(eval("n.x >= 1") == 0);
  CHECK(eval("n.x == n.x") == 0);
  CHECK(eval("n.x != 0") == 0);
  CHECK(eval("0 != n.x") == 0);
  CHECK(eval("n.x != n.x") == 0);
  CHECK(eval("n.y != 1") == 1);  // a number still compares as usual
}

TEST_CASE("a condition whose value is NaN counts as false", "[expression]") {
  Evaluator eval;
  REQUIRE(std::isnan(eval("sqrt(-1)")));
  CHECK(eval("sqrt(-1) ? 1 : 2") == 2);
  CHECK(eval("sqrt(-1) && 1") == 0);
  CHECK(eval("sqrt(-1) || 0") == 0);
  CHECK(eval("0 || sqrt(-1)") == 0);
  CHECK(eval("1 && sqrt(-1)") == 0);
  CHECK(eval("sqrt(-1) || 1") == 1);

  engine_test::Bench bench(R"yaml(
kbc: 1
name: nan
templates:
  item: {x: 1}
rules:
  - name: truthy
    match: {n: item}
    if: n.x
    then:
      - call: note(n.x)
functions:
  note: {args: 1}
)yaml");
  bench.add("item", {{"x", std::numeric_limits<double>::quiet_NaN()}});
  CHECK(bench.run_notes().empty());
  bench.add("item", {{"x", 2}});  // the same rule does fire on a true value
  CHECK(bench.run_notes() == std::vector<std::vector<double>>{{2}});
}

TEST_CASE("an unknown name is reported at its offset with a suggestion", "[expression][errors]") {
  const auto error = error_of("1 + gian * 2");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("unknown name 'gian'") && Catch::Contains("did you mean 'gain'"));
}

TEST_CASE("an unknown slot is reported at the start of var.slot with the resolver's reason", "[expression][errors]") {
  const auto error = error_of("n.x + n.z");
  CHECK(error.offset == 6);
  CHECK_THAT(error.message, Catch::Contains("no slot 'z'"));
}

TEST_CASE("an unknown function is reported at its name with a suggestion", "[expression][errors]") {
  const auto error = error_of("2 * sqr(4)");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("unknown function 'sqr'") && Catch::Contains("did you mean 'sqrt'"));
}

TEST_CASE("a call with the wrong number of arguments is reported at the function's name", "[expression][errors]") {
  auto error = error_of("1 + clamp(1, 2)");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("'clamp' takes 3 arguments, got 2"));
  error = error_of("abs()");
  CHECK(error.offset == 0);
  CHECK_THAT(error.message, Catch::Contains("'abs' takes 1 argument, got 0"));
  error = error_of("  pow(2)");
  CHECK(error.offset == 2);
  CHECK_THAT(error.message, Catch::Contains("'pow' takes 2 arguments, got 1"));
  error = error_of("min(1)");
  CHECK(error.offset == 0);
  CHECK_THAT(error.message, Catch::Contains("'min' takes"));
  error = error_of("n.x + count(1, 2)");
  CHECK(error.offset == 6);
  CHECK_THAT(error.message, Catch::Contains("'count' takes 1 argument, got 2"));
}

TEST_CASE("a host function where host calls are not allowed is reported at its name", "[expression][errors]") {
  const auto error = error_of("n.x > count(1)", false);
  CHECK(error.offset == 6);
  CHECK_THAT(error.message, Catch::Contains("only in actions"));
}

TEST_CASE("'=' instead of '==' is reported at the '=' with a hint to use '=='", "[expression][errors]") {
  auto error = error_of("gain = 1");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("'=='"));
  error = error_of("n.x == 1 || n.y = 2");
  CHECK(error.offset == 16);
  CHECK_THAT(error.message, Catch::Contains("'=='"));
  error = error_of("(n.x = 1)");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("'=='"));
  error = error_of("max(n.x = 1, 2)");
  CHECK(error.offset == 8);
  CHECK_THAT(error.message, Catch::Contains("'=='"));
  error = error_of("1 == = 1");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("'=='"));
}

TEST_CASE("a single '&' or '|' is reported at the operator with a hint to double it", "[expression][errors]") {
  auto error = error_of("n.x & 1");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("'&&'"));
  error = error_of("n.x | 1");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("'||'"));
}

TEST_CASE("unbalanced parentheses are reported where the parenthesis is missing or extra", "[expression][errors]") {
  auto error = error_of("(1 + 2");
  CHECK(error.offset == 6);
  CHECK_THAT(error.message, Catch::Contains("expected ')'"));
  error = error_of("(1 + (2 * 3)");
  CHECK(error.offset == 12);
  CHECK_THAT(error.message, Catch::Contains("expected ')'"));
  error = error_of("1 + 2)");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("unexpected ')'"));
  error = error_of("abs(1");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("')'"));
  error = error_of("()");
  CHECK(error.offset == 1);
}

TEST_CASE("a trailing or doubled operator is reported where the missing value should be", "[expression][errors]") {
  auto error = error_of("1 +");
  CHECK(error.offset == 3);
  CHECK_THAT(error.message, Catch::Contains("expected"));
  error = error_of("gain *");
  CHECK(error.offset == 6);
  error = error_of("1 + * 2");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("'*'"));
  error = error_of("n.x > 1 &&");
  CHECK(error.offset == 10);
  error = error_of("1 ? 2");
  CHECK(error.offset == 5);
  CHECK_THAT(error.message, Catch::Contains("':'"));
}

TEST_CASE("an empty expression is reported at offset 0", "[expression][errors]") {
  auto error = error_of("");
  CHECK(error.offset == 0);
  CHECK_THAT(error.message, Catch::Contains("empty"));
  error = error_of("   ");
  CHECK(error.offset == 0);
  CHECK_THAT(error.message, Catch::Contains("empty"));
}

TEST_CASE("stray characters and malformed numbers are reported at their offset", "[expression][errors]") {
  auto error = error_of("1 # 2");
  CHECK(error.offset == 2);
  CHECK_THAT(error.message, Catch::Contains("'#'"));
  error = error_of("2 * 1.2.3");
  CHECK(error.offset == 4);
  CHECK_THAT(error.message, Catch::Contains("1.2.3"));
}

TEST_CASE("too deep nesting is a compile error pointing into the nesting, never a crash", "[expression][errors]") {
  SECTION("200 nested parentheses") {
    const std::string text = nested("(", "1", ")", 200);
    const auto error = error_of(text);
    CHECK_THAT(error.message, Catch::Contains("too deeply nested"));
    REQUIRE(error.offset > 0);
    REQUIRE(error.offset < 200);
    CHECK(text[static_cast<std::size_t>(error.offset)] == '(');
  }
  SECTION("200 nested calls") {
    const auto error = error_of(nested("abs(", "1", ")", 200));
    CHECK_THAT(error.message, Catch::Contains("too deeply nested"));
    CHECK(error.offset % 4 == 0);  // at one of the 'abs' names
  }
  SECTION("200 unary minus signs") {
    const auto error = error_of(nested("-", "1", "", 200));
    CHECK_THAT(error.message, Catch::Contains("too deeply nested"));
    CHECK(error.offset < 200);
  }
  SECTION("a chain of 200 powers") {
    std::string text = "2";
    for (int i = 0; i < 200; ++i) text += "^2";
    const auto error = error_of(text);
    CHECK_THAT(error.message, Catch::Contains("too deeply nested"));
  }
  SECTION("calls whose pending arguments need more stack than the evaluator has") {
    // Each level leaves 7 arguments on the stack while the 8th is evaluated: 10 levels need > 64.
    const auto error = error_of(nested("min(1, 1, 1, 1, 1, 1, 1, ", "1", ")", 10));
    CHECK_THAT(error.message, Catch::Contains("too deeply nested"));
  }
  SECTION("a text longer than the limit") {
    std::string text = "1";
    for (int i = 0; i < 3000; ++i) text += "+1";
    const auto error = error_of(text);
    CHECK(error.offset == 0);
  }
}

TEST_CASE("moderate nesting and long flat expressions compile and evaluate", "[expression]") {
  Evaluator eval;
  CHECK(eval(nested("(", "1", ")", 20)) == 1);
  CHECK(eval(nested("abs(", "-2", ")", 20)) == 2);
  CHECK(eval(nested("min(9, 9, 9, 9, 9, 9, 9, ", "1", ")", 3)) == 1);
  std::string sum = "1";
  for (int i = 0; i < 999; ++i) sum += "+1";
  CHECK(eval(sum) == 1000);
}
