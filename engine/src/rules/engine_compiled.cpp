// Compiling conditions: native shapes of comparisons.
#include "rules/engine_compiled.hpp"

#include <utility>

namespace kbc::detail {

namespace {

enum class Left : std::uint8_t { slot, abs_slot, parameter_minus_slot, slot_minus_parameter, slot_minus_slot };
enum class Right : std::uint8_t { slot, abs_slot, parameter, negated_parameter, constant };
enum class Cmp : std::uint8_t { lt, le, gt, ge, eq, ne };

template <Left k>
inline double left_value(const Direct& d, const double* const* s, const double* p) noexcept {
  if constexpr (k == Left::slot) return s[d.lp][d.l];
  else if constexpr (k == Left::abs_slot) return std::fabs(s[d.lp][d.l]);
  else if constexpr (k == Left::parameter_minus_slot) return p[d.l] - s[d.lp2][d.l2];
  else if constexpr (k == Left::slot_minus_parameter) return s[d.lp][d.l] - p[d.l2];
  else return s[d.lp][d.l] - s[d.lp2][d.l2];
}
template <Right k>
inline double right_value(const Direct& d, const double* const* s, const double* p) noexcept {
  if constexpr (k == Right::slot) return s[d.rp][d.r];
  else if constexpr (k == Right::abs_slot) return std::fabs(s[d.rp][d.r]);
  else if constexpr (k == Right::parameter) return p[d.r];
  else if constexpr (k == Right::negated_parameter) return -p[d.r];
  else return d.c;
}
template <Cmp op>
inline bool compare(double l, double r) noexcept {
  if constexpr (op == Cmp::lt) return l < r;
  else if constexpr (op == Cmp::le) return l <= r;
  else if constexpr (op == Cmp::gt) return l > r;
  else if constexpr (op == Cmp::ge) return l >= r;
  else if constexpr (op == Cmp::eq) return l == r;
  else return l != r && !std::isnan(l) && !std::isnan(r);  // a comparison with NaN is false
}
template <Left L, Right R, Cmp op>
bool direct(const Direct& d, const double* const* s, const double* p) noexcept {
  return compare<op>(left_value<L>(d, s, p), right_value<R>(d, s, p));
}
template <Left L, Right R>
DirectFn direct_for(Cmp op) {
  switch (op) {
    case Cmp::lt: return &direct<L, R, Cmp::lt>;
    case Cmp::le: return &direct<L, R, Cmp::le>;
    case Cmp::gt: return &direct<L, R, Cmp::gt>;
    case Cmp::ge: return &direct<L, R, Cmp::ge>;
    case Cmp::eq: return &direct<L, R, Cmp::eq>;
    case Cmp::ne: return &direct<L, R, Cmp::ne>;
  }
  return nullptr;
}
template <Left L>
DirectFn direct_for(Right r, Cmp op) {
  switch (r) {
    case Right::slot: return direct_for<L, Right::slot>(op);
    case Right::abs_slot: return direct_for<L, Right::abs_slot>(op);
    case Right::parameter: return direct_for<L, Right::parameter>(op);
    case Right::negated_parameter: return direct_for<L, Right::negated_parameter>(op);
    case Right::constant: return direct_for<L, Right::constant>(op);
  }
  return nullptr;
}
DirectFn direct_for(Left l, Right r, Cmp op) {
  switch (l) {
    case Left::slot: return direct_for<Left::slot>(r, op);
    case Left::abs_slot: return direct_for<Left::abs_slot>(r, op);
    case Left::parameter_minus_slot: return direct_for<Left::parameter_minus_slot>(r, op);
    case Left::slot_minus_parameter: return direct_for<Left::slot_minus_parameter>(r, op);
    case Left::slot_minus_slot: return direct_for<Left::slot_minus_slot>(r, op);
  }
  return nullptr;
}

bool plain(const Term& t) { return !t.abs && !t.negate; }

bool left_shape(const Operand& o, Left& k, Direct& d) {
  const Term& a = o.a;
  const Term& b = o.b;
  if (o.single()) {
    if (a.kind != Term::slot || a.negate) return false;
    k = a.abs ? Left::abs_slot : Left::slot;
    d.lp = a.pattern;
    d.l = a.index;
    return true;
  }
  if (o.combine != OpCode::subtract || !plain(a) || !plain(b)) return false;
  if (a.kind == Term::parameter && b.kind == Term::slot) k = Left::parameter_minus_slot;
  else if (a.kind == Term::slot && b.kind == Term::parameter) k = Left::slot_minus_parameter;
  else if (a.kind == Term::slot && b.kind == Term::slot) k = Left::slot_minus_slot;
  else return false;
  d.lp = a.pattern;
  d.l = a.index;
  d.lp2 = b.pattern;
  d.l2 = b.index;
  return true;
}

bool right_shape(const Operand& o, Right& k, Direct& d) {
  if (!o.single()) return false;
  const Term& t = o.a;
  switch (t.kind) {
    case Term::slot:
      if (t.negate) return false;
      k = t.abs ? Right::abs_slot : Right::slot;
      d.rp = t.pattern;
      d.r = t.index;
      return true;
    case Term::parameter:
      if (t.abs) return false;
      k = t.negate ? Right::negated_parameter : Right::parameter;
      d.r = t.index;
      return true;
    case Term::constant:
      k = Right::constant;
      d.c = t.value;
      return true;
  }
  return false;
}

Cmp cmp_of(OpCode op) {
  switch (op) {
    case OpCode::less: return Cmp::lt;
    case OpCode::less_equal: return Cmp::le;
    case OpCode::greater: return Cmp::gt;
    case OpCode::greater_equal: return Cmp::ge;
    case OpCode::equal: return Cmp::eq;
    default: return Cmp::ne;
  }
}
Cmp flipped(Cmp op) {  // x op y == y flipped(op) x, NaN included
  switch (op) {
    case Cmp::lt: return Cmp::gt;
    case Cmp::le: return Cmp::ge;
    case Cmp::gt: return Cmp::lt;
    case Cmp::ge: return Cmp::le;
    default: return op;
  }
}

// The direct form of a comparison, when its sides have one of the shapes (either way round).
Direct direct_of(const Test& t) {
  Direct d;
  Left l{};
  Right r{};
  if (left_shape(t.lhs, l, d) && right_shape(t.rhs, r, d)) d.fn = direct_for(l, r, cmp_of(t.op));
  else if (Direct e; left_shape(t.rhs, l, e) && right_shape(t.lhs, r, e)) {
    d = e;
    d.fn = direct_for(l, r, flipped(cmp_of(t.op)));
  }
  return d;
}

// A slot, parameter or constant, then any abs() and minus signs applied to it.
int parse_term(const std::vector<Instruction>& code, int i, int end, Term& o) {
  if (i >= end) return -1;
  const Instruction& in = code[i];
  if (in.op == OpCode::slot) {
    o.kind = Term::slot;
    o.pattern = in.count;
    o.index = in.index;
  } else if (in.op == OpCode::parameter) {
    o.kind = Term::parameter;
    o.index = in.index;
  } else if (in.op == OpCode::constant) {
    o.kind = Term::constant;
    o.value = in.value;
  } else return -1;
  for (++i; i < end; ++i) {
    if (code[i].op == OpCode::negate) o.negate = !o.negate;
    else if (code[i].op == OpCode::builtin && code[i].count == 1 && code[i].index == static_cast<int>(Builtin::abs)) {
      o.abs = true;  // abs(-x) = abs(x)
      o.negate = false;
    } else {
      break;
    }
  }
  if (o.kind == Term::constant) {  // fold
    o.value = term_value(o, nullptr, nullptr);
    o.abs = o.negate = false;
  }
  return i;
}

bool is_arithmetic(OpCode op) {
  return op == OpCode::add || op == OpCode::subtract || op == OpCode::multiply || op == OpCode::divide;
}

int parse_operand(const std::vector<Instruction>& code, int i, int end, Operand& o) {
  i = parse_term(code, i, end, o.a);
  if (i < 0) return -1;
  Term b;
  const int j = parse_term(code, i, end, b);
  if (j >= 0 && j < end) {
    if (is_arithmetic(code[j].op)) {
      o.b = b;
      o.combine = code[j].op;
      return j + 1;
    }
  }
  return i;
}

// code[begin, end) as a comparison; false when it is anything else.
bool parse_test(const std::vector<Instruction>& code, int begin, int end, Test& t) {
  Operand lhs, rhs;
  int i = parse_operand(code, begin, end, lhs);
  if (i >= 0) i = parse_operand(code, i, end, rhs);
  if (i < 0 || i + 1 != end) return false;
  switch (code[i].op) {
    case OpCode::less:
    case OpCode::less_equal:
    case OpCode::greater:
    case OpCode::greater_equal:
    case OpCode::equal:
    case OpCode::not_equal:
      t.kind = Test::compare;
      t.op = code[i].op;
      t.lhs = lhs;
      t.rhs = rhs;
      t.direct = direct_of(t);
      return true;
    default: return false;
  }
}

}  // namespace

Test compile_test(const Expression& e) {
  Test t;
  if (!parse_test(e.code, 0, static_cast<int>(e.code.size()), t)) t = Test{};
  t.code = &e;
  return t;
}

// The same condition: the same code, wherever its pattern sits in its rule.
bool same_test(const Test& a, const Test& b) {
  const auto& x = a.code->code;
  const auto& y = b.code->code;
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].op != y[i].op || x[i].index != y[i].index) return false;
    if (x[i].op != OpCode::slot && x[i].count != y[i].count) return false;  // a slot's count is its pattern
    if (x[i].op == OpCode::constant && std::memcmp(&x[i].value, &y[i].value, sizeof(double)) != 0) return false;
  }
  return true;
}

}  // namespace kbc::detail
