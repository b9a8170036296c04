// Conditions and action values compiled for matching and firing, with their inline evaluators (internal).
// engine_compiled.cpp compiles them. The evaluators are inline and of internal linkage, as they were in
// the single engine.cpp, so that the optimiser still inlines them on the hot paths of every engine_*.cpp.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "kbc/rules/expression.hpp"

namespace kbc::detail {

// A condition compiled for matching. `x op y` where x and y are one of a few common shapes
// (a slot, abs(slot), a slot minus a parameter, ...; a parameter, a constant) is a direct call to a
// function made for that shape; `a && b`, `a || b` are all/any of such tests; anything else runs on
// the expression machine. Slots are read as slots[pattern][slot].
struct Term {
  enum Kind : std::uint8_t { slot, parameter, constant };
  Kind kind = constant;
  bool abs = false, negate = false;  // value -> |value| (if abs) -> -value (if negate)
  std::uint8_t pattern = 0;
  std::int32_t index = 0;
  double value = 0.0;
};
struct Operand {  // a, or a (+ - * /) b
  Term a, b;
  OpCode combine = OpCode::constant;  // constant: a alone
  bool single() const { return combine == OpCode::constant; }
};

struct Direct;
using DirectFn = bool (*)(const Direct&, const double* const* slots, const double* parameters) noexcept;
struct Direct {
  DirectFn fn = nullptr;
  std::uint8_t lp = 0, lp2 = 0, rp = 0;  // patterns of the left side's terms and of the right side
  std::int32_t l = 0, l2 = 0, r = 0;     // their slot or parameter indexes
  double c = 0.0;                        // the right side's constant
};

struct Test {
  enum Kind : std::uint8_t { compare, all, any, expression };
  Kind kind = expression;
  OpCode op = OpCode::less;
  Operand lhs, rhs;
  Direct direct;                     // compare: its direct form, if it has one
  std::vector<Test> children;        // all, any
  const Expression* code = nullptr;  // the condition as written (always set at the top)
  int cost() const {
    if (kind == compare) return direct.fn ? 1 : 2;
    if (kind == expression) return 100;
    int c = 1;
    for (const Test& t : children) c += t.cost();
    return c;
  }
};

// A value an action computes: a slot, parameter or constant, or two of them combined, natively; a
// host function of such terms, then combined with one (`predict(n.axis, n.c) - n.target`),
// natively; anything else on the expression machine. (A tree evaluated by recursion was tried: it
// cost more than the machine with its top of stack in a register.)
struct Value {
  enum Kind : std::uint8_t { on_machine, native_operand, native_call, native_slot, native_constant };
  Kind kind = on_machine;
  Operand operand;                    // native_operand: the value; native_call: its b and combine apply to the result;
                                      // native_slot, native_constant: operand.a is the plain slot or the constant
  std::uint8_t arity = 0;             // native_call
  std::int32_t function = 0;          // native_call: host function index
  std::array<Term, 4> arguments{};    // native_call
  const Expression* code = nullptr;
};

// Compiling (engine_compiled.cpp).
Test compile_test(const Expression& e);
bool same_test(const Test& a, const Test& b);  // the same condition, wherever its pattern sits in its rule
Value compile_value(const Expression& e);

namespace {

inline double term_value(const Term& o, const double* const* slots, const double* parameters) noexcept {
  double v = o.kind == Term::slot ? slots[o.pattern][o.index] : o.kind == Term::parameter ? parameters[o.index] : o.value;
  if (o.abs) v = std::fabs(v);
  return o.negate ? -v : v;
}

inline double combined(OpCode op, double a, double b) noexcept {
  switch (op) {
    case OpCode::add: return a + b;
    case OpCode::subtract: return a - b;
    case OpCode::multiply: return a * b;
    case OpCode::divide: return a / b;
    default: return a;
  }
}

inline double operand_value(const Operand& o, const double* const* slots, const double* parameters) noexcept {
  const double a = term_value(o.a, slots, parameters);
  return o.single() ? a : combined(o.combine, a, term_value(o.b, slots, parameters));
}

inline bool holds(const Test& t, const double* const* slots, const double* parameters) noexcept {
  switch (t.kind) {
    case Test::compare: {
      if (t.direct.fn) return t.direct.fn(t.direct, slots, parameters);
      const double l = operand_value(t.lhs, slots, parameters), r = operand_value(t.rhs, slots, parameters);
      switch (t.op) {
        case OpCode::less: return l < r;
        case OpCode::less_equal: return l <= r;
        case OpCode::greater: return l > r;
        case OpCode::greater_equal: return l >= r;
        case OpCode::equal: return l == r;
        default: return l != r && !std::isnan(l) && !std::isnan(r);  // not_equal: false with NaN
      }
    }
    case Test::all:
      for (const Test& c : t.children)
        if (!(c.direct.fn ? c.direct.fn(c.direct, slots, parameters) : holds(c, slots, parameters))) return false;
      return true;
    case Test::any:
      for (const Test& c : t.children)
        if (c.direct.fn ? c.direct.fn(c.direct, slots, parameters) : holds(c, slots, parameters)) return true;
      return false;
    case Test::expression: break;
  }
  EvalContext context;
  context.facts = slots;
  context.parameters = parameters;
  const double v = evaluate(*t.code, context);
  return v != 0.0 && v == v;
}

inline bool check(const Test& t, const double* const* slots, const double* parameters) noexcept {
  return t.direct.fn ? t.direct.fn(t.direct, slots, parameters) : holds(t, slots, parameters);
}

inline double value_of(const Value& v, const EvalContext& context) noexcept {
  switch (v.kind) {
    case Value::native_slot: return context.facts[v.operand.a.pattern][v.operand.a.index];
    case Value::native_constant: return v.operand.a.value;
    case Value::native_operand: return operand_value(v.operand, context.facts, context.parameters);
    case Value::native_call: {
      double arguments[4];
      for (int i = 0; i < v.arity; ++i) arguments[i] = term_value(v.arguments[i], context.facts, context.parameters);
      const double result = context.host[v.function](arguments, v.arity);
      if (v.operand.single()) return result;
      return combined(v.operand.combine, result, term_value(v.operand.b, context.facts, context.parameters));
    }
    case Value::on_machine: break;
  }
  return evaluate(*v.code, context);
}

}  // namespace

}  // namespace kbc::detail
