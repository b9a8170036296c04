// Conditions compiled for matching, with their inline evaluators (internal).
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
// function made for that shape; anything else (`a && b`, `a || b` too) runs on the expression machine.
// Slots are read as slots[pattern][slot].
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
  enum Kind : std::uint8_t { compare, expression };
  Kind kind = expression;
  OpCode op = OpCode::less;
  Operand lhs, rhs;
  Direct direct;                     // compare: its direct form, if it has one
  const Expression* code = nullptr;  // the condition as written
  int cost() const { return kind == expression ? 100 : direct.fn ? 1 : 2; }
};

// Compiling (engine_compiled.cpp).
Test compile_test(const Expression& e);
bool same_test(const Test& a, const Test& b);  // the same condition, wherever its pattern sits in its rule

namespace {

inline double term_value(const Term& o, const double* const* slots, const double* parameters) noexcept {
  double v = o.kind == Term::slot        ? slots[o.pattern][o.index]
             : o.kind == Term::parameter ? parameters[o.index]
                                         : o.value;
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

}  // namespace

}  // namespace kbc::detail
