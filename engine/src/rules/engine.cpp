// Incremental matching, forward chaining and firing (see engine.hpp for the semantics).
//
// What makes matching cheap, without changing what matches (each is exact, never a heuristic):
// - A condition `x op y`, where x and y are a slot, a parameter or a constant (under abs() or a
//   minus), is compared natively; any other condition runs on the expression machine. Conditions
//   have no side effects (they cannot call the host), so they are tested cheapest first.
// - Conditions that read parameters only are a rule's gate, evaluated when a parameter changes; a
//   rule whose gate is false is not matched at all.
// - Conditions that read one pattern only (its "own" conditions) are tested once per change of a
//   fact, shared by every pattern of that template with the same condition, and the outcome is kept
//   as one bit per (fact, pattern): a join tests the bit instead of the conditions, and a rule one of
//   whose patterns no live fact passes (an empty alpha memory) is not matched at all.
// - The constant bands among a pattern's own conditions (`slot < 3`, `slot == 0`, `2 < slot`)
//   index the patterns of each template: a changed fact is tested only against the patterns whose
//   band on their key slot contains the fact's value there.
// - An equality join `p.slot == q.slot` finds its partners in a sorted index instead of a scan.
// - The agenda keeps a heap per group and, per fact, the list of activations that contain it.
#include "kbc/rules/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

namespace kbc {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::finished: return "finished";
    case RunStatus::halted: return "halted";
    case RunStatus::firing_cap: return "firing_cap";
    case RunStatus::capacity_exceeded: return "capacity_exceeded";
    case RunStatus::deadline: return "deadline";
  }
  return "unknown";
}

namespace {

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

inline double term_value(const Term& o, const double* const* slots, const double* parameters) noexcept {
  double v = o.kind == Term::slot ? slots[o.pattern][o.index] : o.kind == Term::parameter ? parameters[o.index] : o.value;
  if (o.abs) v = std::fabs(v);
  return o.negate ? -v : v;
}

inline double operand_value(const Operand& o, const double* const* slots, const double* parameters) noexcept {
  const double a = term_value(o.a, slots, parameters);
  switch (o.combine) {
    case OpCode::add: return a + term_value(o.b, slots, parameters);
    case OpCode::subtract: return a - term_value(o.b, slots, parameters);
    case OpCode::multiply: return a * term_value(o.b, slots, parameters);
    case OpCode::divide: return a / term_value(o.b, slots, parameters);
    default: return a;
  }
}

bool holds(const Test& t, const double* const* slots, const double* parameters) noexcept {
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

// A slot, parameter or constant, then any abs() and minus signs applied to it.
int parse_term(const std::vector<Instruction>& code, int i, int end, Term& o) {
  if (i >= end) return -1;
  const Instruction& in = code[i];
  if (in.op == OpCode::slot) { o.kind = Term::slot; o.pattern = in.count; o.index = in.index; }
  else if (in.op == OpCode::parameter) { o.kind = Term::parameter; o.index = in.index; }
  else if (in.op == OpCode::constant) { o.kind = Term::constant; o.value = in.value; }
  else return -1;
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

int parse_operand(const std::vector<Instruction>& code, int i, int end, Operand& o) {
  i = parse_term(code, i, end, o.a);
  if (i < 0) return -1;
  Term b;
  const int j = parse_term(code, i, end, b);
  if (j >= 0 && j < end) {
    const OpCode op = code[j].op;
    if (op == OpCode::add || op == OpCode::subtract || op == OpCode::multiply || op == OpCode::divide) {
      o.b = b;
      o.combine = op;
      return j + 1;
    }
  }
  return i;
}

// code[begin, end) as a comparison, or `x && y` / `x || y` of such (as the compiler lays them out:
// x, and_jump/or_jump to end, y, truth); false when it is anything else.
bool parse_test(const std::vector<Instruction>& code, int begin, int end, Test& t) {
  if (end - begin >= 3 && code[end - 1].op == OpCode::truth) {
    for (int j = begin; j < end - 1; ++j) {
      if ((code[j].op != OpCode::and_jump && code[j].op != OpCode::or_jump) || code[j].index != end) continue;
      Test left, right;
      if (!parse_test(code, begin, j, left) || !parse_test(code, j + 1, end - 1, right)) return false;
      t.kind = code[j].op == OpCode::and_jump ? Test::all : Test::any;
      for (Test* side : {&left, &right}) {
        if (side->kind == t.kind) for (Test& c : side->children) t.children.push_back(std::move(c));
        else t.children.push_back(std::move(*side));
      }
      return true;
    }
    return false;
  }
  Operand lhs, rhs;
  int i = parse_operand(code, begin, end, lhs);
  if (i >= 0) i = parse_operand(code, i, end, rhs);
  if (i < 0 || i + 1 != end) return false;
  switch (code[i].op) {
    case OpCode::less: case OpCode::less_equal: case OpCode::greater: case OpCode::greater_equal:
    case OpCode::equal: case OpCode::not_equal:
      t.kind = Test::compare;
      t.op = code[i].op;
      t.lhs = lhs;
      t.rhs = rhs;
      t.direct = direct_of(t);
      return true;
    default: return false;
  }
}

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

inline bool check(const Test& t, const double* const* slots, const double* parameters) noexcept {
  return t.direct.fn ? t.direct.fn(t.direct, slots, parameters) : holds(t, slots, parameters);
}

// A value an action computes: a slot, parameter or constant, or two of them combined, natively; a
// host function of such terms, then combined with one (`predict(n.axis, n.c) - n.target`),
// natively; anything else on the expression machine. (A tree evaluated by recursion was tried: it
// cost more than the machine with its top of stack in a register.)
struct Value {
  enum Kind : std::uint8_t { on_machine, native_operand, native_call };
  Kind kind = on_machine;
  Operand operand;                    // native_operand: the value; native_call: its b and combine apply to the result
  std::uint8_t arity = 0;             // native_call
  std::int32_t function = 0;          // native_call: host function index
  std::array<Term, 4> arguments{};    // native_call
  const Expression* code = nullptr;
};
// code[0, end) as `f(t1, ..., tn)` or `f(t1, ..., tn) op t` of terms; false otherwise.
bool parse_call(const std::vector<Instruction>& code, int end, Value& v) {
  int i = 0, n = 0;
  while (i < end && code[i].op != OpCode::host) {
    if (n == static_cast<int>(v.arguments.size())) return false;
    i = parse_term(code, i, end, v.arguments[n++]);
    if (i < 0) return false;
  }
  if (i >= end || code[i].count != n) return false;
  v.arity = static_cast<std::uint8_t>(n);
  v.function = code[i].index;
  if (++i == end) return true;
  const int j = parse_term(code, i, end, v.operand.b);
  if (j < 0 || j + 1 != end) return false;
  const OpCode op = code[j].op;
  if (op != OpCode::add && op != OpCode::subtract && op != OpCode::multiply && op != OpCode::divide) return false;
  v.operand.combine = op;
  return true;
}
Value compile_value(const Expression& e) {
  Value v;
  v.code = &e;
  const int end = static_cast<int>(e.code.size());
  if (end > 0 && parse_operand(e.code, 0, end, v.operand) == end) {
    v.kind = Value::native_operand;
  } else {
    Value c;
    c.code = &e;
    if (end > 0 && parse_call(e.code, end, c)) {
      c.kind = Value::native_call;
      v = c;
    }
  }
  return v;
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
inline double value_of(const Value& v, const EvalContext& context) noexcept {
  switch (v.kind) {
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

void cheap_first(std::vector<Test>& tests) {
  std::stable_sort(tests.begin(), tests.end(), [](const Test& a, const Test& b) { return a.cost() < b.cost(); });
}

// A band of one slot: lo < x (or <=), x < hi (or <=); a missing side is unbounded.
struct Band {
  bool has_lo = false, has_hi = false, lo_closed = false, hi_closed = false, empty = false;
  double lo = 0, hi = 0;
  void above(double v, bool closed) {
    if (std::isnan(v)) { empty = true; return; }
    if (!has_lo || v > lo || (v == lo && !closed)) { lo = v; lo_closed = closed; has_lo = true; }
  }
  void below(double v, bool closed) {
    if (std::isnan(v)) { empty = true; return; }
    if (!has_hi || v < hi || (v == hi && !closed)) { hi = v; hi_closed = closed; has_hi = true; }
  }
  bool never() const {
    return empty || (has_lo && has_hi && (lo > hi || (lo == hi && !(lo_closed && hi_closed))));
  }
};

// The band a compare test puts on one slot of its pattern, if it is `slot op constant` (either way
// round) with op one of < <= > >= ==, or abs(slot) < constant (or <=).
bool band_of(const Test& t, int& slot, Band& band) {
  if (t.kind != Test::compare || t.op == OpCode::not_equal || !t.lhs.single() || !t.rhs.single()) return false;
  const Term* s = nullptr;
  const Term* c = nullptr;
  OpCode op = t.op;
  if (t.lhs.a.kind == Term::slot && t.rhs.a.kind == Term::constant) { s = &t.lhs.a; c = &t.rhs.a; }
  else if (t.rhs.a.kind == Term::slot && t.lhs.a.kind == Term::constant) {
    s = &t.rhs.a;
    c = &t.lhs.a;
    switch (op) {  // c op x  ==  x op' c
      case OpCode::less: op = OpCode::greater; break;
      case OpCode::less_equal: op = OpCode::greater_equal; break;
      case OpCode::greater: op = OpCode::less; break;
      case OpCode::greater_equal: op = OpCode::less_equal; break;
      default: break;
    }
  } else {
    return false;
  }
  if (s->negate) return false;
  const double v = c->value;
  slot = s->index;
  if (s->abs) {
    if (op != OpCode::less && op != OpCode::less_equal) return false;
    const bool closed = op == OpCode::less_equal;
    band.above(-v, closed);
    band.below(v, closed);
    return true;
  }
  switch (op) {
    case OpCode::less: band.below(v, false); break;
    case OpCode::less_equal: band.below(v, true); break;
    case OpCode::greater: band.above(v, false); break;
    case OpCode::greater_equal: band.above(v, true); break;
    case OpCode::equal: band.above(v, true); band.below(v, true); break;
    default: return false;
  }
  return true;
}

bool reads_one_pattern(std::uint32_t patterns) { return patterns != 0 && (patterns & (patterns - 1)) == 0; }
int pattern_of(std::uint32_t patterns) {
  int p = 0;
  while (!(patterns & 1u)) { patterns >>= 1; ++p; }
  return p;
}

constexpr std::size_t max_range_entries = std::size_t{1} << 22;  // memory guard for pathological bands

}  // namespace

struct Engine::Plan {
  struct Step {  // an action, compactly: what execute() needs for a set_slot
    ActionKind kind = ActionKind::halt;
    bool indexed = false;     // set_slot of a slot an equality index keeps
    std::uint8_t pattern = 0;
    std::int32_t slot = 0;
  };
  struct Join { int other; int other_slot; int index; };  // this pattern's slot == other's slot, by index
  struct RulePlan {
    std::vector<Test> gate;                 // conditions on parameters only
    std::vector<std::vector<Test>> stage;   // every condition of each stage, cheapest first
    std::vector<std::vector<Test>> beta;    // the stage's conditions that read an earlier pattern too
    std::vector<std::vector<Join>> joins;   // per position: equality joins that can look it up
    std::vector<int> ref;                   // per position: its reference in the template's plan
    std::vector<int> gate_parameters;
    int patterns = 0, salience = 0, group = 0;
    std::vector<Value> values;              // per action (an assertion: per slot), in order
    std::vector<Step> steps;                // per action
    std::vector<int> templates, bits;       // per position: its template and pass bit
    std::vector<std::uint32_t> reads;       // per position: the slots any of the rule's conditions read there
    // [position * (max_patterns_per_rule + 1) + fixed position + 1]: the join that looks this
    // position up when `fixed position` (-1: none) is bound first, or -1.
    std::vector<int> join_for;
  };
  struct Ref {
    int rule = 0, position = 0;
    int bit = -1;            // -1: no own conditions, the pattern passes every live fact
    std::vector<int> alpha;  // its own conditions: indexes into TemplatePlan::alpha, cheapest first
    std::uint32_t reads = 0; // slots its own conditions read
  };
  struct Range {  // the references keyed on one slot, by the cell of the slot's value
    int slot = 0;
    std::vector<double> ends;  // distinct endpoints, sorted; cell 2i+1 is ends[i], cell 2i the gap before it
    std::vector<int> offsets;  // cell c holds refs[offsets[c] .. offsets[c+1])
    std::vector<int> refs;
    std::vector<std::uint64_t> cell_bits;  // small templates: the pass bits of each cell's references
    int cell(double v) const {
      if (std::isnan(v)) return -1;
      const auto i = static_cast<int>(std::lower_bound(ends.begin(), ends.end(), v) - ends.begin());
      return i < static_cast<int>(ends.size()) && ends[i] == v ? 2 * i + 1 : 2 * i;
    }
  };
  struct TemplatePlan {
    std::vector<Ref> refs;
    std::vector<int> bit_ref;     // bit -> reference
    int words = 0;                // 64-bit words of pass bits per fact
    std::vector<Test> alpha;      // distinct own conditions of the template's patterns, cheapest first
    std::vector<int> ref_rule, ref_bit, ref_conds_begin, ref_conds;  // per reference (flat): rule, bit, own conditions
    std::vector<std::uint32_t> ref_reads;
    std::vector<std::uint64_t> ref_need;       // per reference: its own conditions as a mask (small templates)
    std::vector<std::uint64_t> slot_readers;   // per slot: the own conditions that read it (small templates)
    bool small = false;                        // at most 64 own conditions and 64 references with some
    // Small templates, by pass bit: the references not indexed, each bit's own conditions, and per
    // slot the bits whose own conditions read it.
    std::uint64_t unindexed_bits = 0;
    std::uint64_t joined_bits = 0;  // the bits of rules with more than one pattern (their memories are counted)
    std::vector<std::uint64_t> bit_need, slot_bits;
    std::vector<int> unindexed;   // references with own conditions but no constant band to index them by
    std::vector<int> open;        // references without own conditions
    std::vector<Range> ranges;
    std::vector<int> slot_index;  // per slot: its equality index, or -1
  };
  std::vector<RulePlan> rules;
  std::vector<TemplatePlan> templates;
  std::vector<std::pair<int, int>> equality;                            // index -> (template, slot)
  std::vector<std::vector<std::pair<int, int>>> alpha_by_parameter;     // parameter -> (template, reference)
  std::vector<std::vector<std::pair<int, int>>> conditions_by_parameter;  // parameter -> (template, own condition)
  std::vector<std::vector<int>> gates_by_parameter;                    // parameter -> rules
  std::vector<std::vector<int>> rules_by_parameter;                    // parameter -> forward rules reading it
  int max_words = 0;
  std::size_t max_refs = 0;

  explicit Plan(const RuleBase& base);
  int equality_index(int template_index, int slot) {
    int& id = templates[template_index].slot_index[slot];
    if (id < 0) {
      id = static_cast<int>(equality.size());
      equality.emplace_back(template_index, slot);
    }
    return id;
  }
};

Engine::Plan::Plan(const RuleBase& base) {
  rules.resize(base.rules.size());
  templates.resize(base.templates.size());
  for (std::size_t t = 0; t < base.templates.size(); ++t) templates[t].slot_index.assign(base.templates[t].slots.size(), -1);
  alpha_by_parameter.resize(base.parameters.size());
  conditions_by_parameter.resize(base.parameters.size());
  gates_by_parameter.resize(base.parameters.size());
  rules_by_parameter.resize(base.parameters.size());
  for (std::size_t r = 0; r < base.rules.size(); ++r)
    if (!base.rules[r].is_goal_rule())
      for (int param : base.rules[r].parameters_read) rules_by_parameter[param].push_back(static_cast<int>(r));

  // Conditions, sorted into gates, stages, own conditions and joins.
  std::vector<std::vector<Band>> bands(base.rules.size());
  std::vector<std::vector<std::map<int, Band>>> ref_bands(base.rules.size());
  for (std::size_t ri = 0; ri < base.rules.size(); ++ri) {
    const Rule& r = base.rules[ri];
    RulePlan& rp = rules[ri];
    const int n = static_cast<int>(r.patterns.size());
    const bool forward = !r.is_goal_rule();
    rp.stage.resize(std::max(n, 1));
    rp.beta.resize(std::max(n, 1));
    rp.joins.resize(std::max(n, 1));
    rp.ref.assign(n, -1);
    rp.patterns = n;
    rp.salience = r.salience;
    rp.group = r.group;
    for (const Action& action : r.actions) {
      Step step;
      step.kind = action.kind;
      if (action.kind == ActionKind::set_slot) {
        step.pattern = static_cast<std::uint8_t>(action.pattern);
        step.slot = action.slot;
      }
      rp.steps.push_back(step);
      if (action.kind == ActionKind::assert_fact)
        for (const auto& sv : action.slot_values) rp.values.push_back(compile_value(sv.second));
      else
        rp.values.push_back(compile_value(action.value));
    }
    if (forward)
      for (int p = 0; p < n; ++p) {
        TemplatePlan& tp = templates[r.patterns[p].template_index];
        rp.ref[p] = static_cast<int>(tp.refs.size());
        tp.refs.push_back({static_cast<int>(ri), p, -1, {}});
      }
    ref_bands[ri].resize(n);
    for (const Condition& c : r.conditions) {
      const Test t = compile_test(c.test);
      const std::uint32_t used = c.test.patterns_used;
      rp.stage[std::max(0, c.test.last_pattern())].push_back(t);
      if (used == 0) {
        rp.gate.push_back(t);
        for (int q : c.test.parameters_used) rp.gate_parameters.push_back(q);
        continue;
      }
      if (!forward) continue;
      if (reads_one_pattern(used)) {
        const int p = pattern_of(used);
        TemplatePlan& tp = templates[r.patterns[p].template_index];
        int id = 0;
        while (id < static_cast<int>(tp.alpha.size()) && !same_test(tp.alpha[id], t)) ++id;
        std::uint32_t reads = 0;
        for (const Instruction& in : c.test.code)
          if (in.op == OpCode::slot) reads |= 1u << in.index;
        if (id == static_cast<int>(tp.alpha.size())) {
          tp.alpha.push_back(t);
          for (int q : c.test.parameters_used) conditions_by_parameter[q].emplace_back(r.patterns[p].template_index, id);
        }
        Ref& ref = tp.refs[rp.ref[p]];
        ref.reads |= reads;
        if (std::find(ref.alpha.begin(), ref.alpha.end(), id) == ref.alpha.end()) ref.alpha.push_back(id);
        int slot = 0;
        Band band;
        if (band_of(t, slot, band)) {
          Band& b = ref_bands[ri][p][slot];
          if (band.has_lo) b.above(band.lo, band.lo_closed);
          if (band.has_hi) b.below(band.hi, band.hi_closed);
          b.empty = b.empty || band.empty;
        }
        for (int q : c.test.parameters_used) {
          auto& list = alpha_by_parameter[q];
          const std::pair<int, int> key{r.patterns[p].template_index, rp.ref[p]};
          if (std::find(list.begin(), list.end(), key) == list.end()) list.push_back(key);
        }
        continue;
      }
      const int stage = c.test.last_pattern();
      rp.beta[stage].push_back(t);
      const Term& x = t.lhs.a;
      const Term& y = t.rhs.a;
      if (t.kind == Test::compare && t.op == OpCode::equal && t.lhs.single() && t.rhs.single() && x.kind == Term::slot &&
          y.kind == Term::slot && !x.abs && !x.negate && !y.abs && !y.negate && x.pattern != y.pattern) {
        const int a = x.pattern, b = y.pattern;
        rp.joins[a].push_back({b, y.index, equality_index(r.patterns[a].template_index, x.index)});
        rp.joins[b].push_back({a, x.index, equality_index(r.patterns[b].template_index, y.index)});
      }
    }
    for (auto& s : rp.stage) cheap_first(s);
    for (auto& s : rp.beta) cheap_first(s);
    std::sort(rp.gate_parameters.begin(), rp.gate_parameters.end());
    rp.gate_parameters.erase(std::unique(rp.gate_parameters.begin(), rp.gate_parameters.end()), rp.gate_parameters.end());
    for (int q : rp.gate_parameters) gates_by_parameter[q].push_back(static_cast<int>(ri));
  }

  // Per template: pass bits, and the range indexes over the constant bands.
  std::vector<std::vector<int>> renumbered(templates.size());
  for (std::size_t ti = 0; ti < templates.size(); ++ti) {
    TemplatePlan& tp = templates[ti];
    // Number the own conditions cheapest first, so that a reference's ascending ids are cheapest first.
    std::vector<int> order(tp.alpha.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return tp.alpha[a].cost() < tp.alpha[b].cost(); });
    std::vector<int>& id_of = renumbered[ti];
    id_of.assign(order.size(), 0);
    std::vector<Test> sorted;
    for (std::size_t i = 0; i < order.size(); ++i) {
      id_of[order[i]] = static_cast<int>(i);
      sorted.push_back(std::move(tp.alpha[order[i]]));
    }
    tp.alpha = std::move(sorted);
    for (Ref& ref : tp.refs) {
      for (int& id : ref.alpha) id = id_of[id];
      std::sort(ref.alpha.begin(), ref.alpha.end());
    }
    tp.slot_readers.assign(base.templates[ti].slots.size(), 0);
    for (std::size_t id = 0; id < tp.alpha.size() && id < 64; ++id)
      for (const Instruction& in : tp.alpha[id].code->code)
        if (in.op == OpCode::slot) tp.slot_readers[in.index] |= std::uint64_t{1} << id;
    tp.ref_conds_begin.push_back(0);
    for (std::size_t i = 0; i < tp.refs.size(); ++i) {
      Ref& ref = tp.refs[i];
      if (!ref.alpha.empty()) {
        ref.bit = static_cast<int>(tp.bit_ref.size());
        tp.bit_ref.push_back(static_cast<int>(i));
      } else {
        tp.open.push_back(static_cast<int>(i));
      }
      tp.ref_rule.push_back(ref.rule);
      tp.ref_bit.push_back(ref.bit);
      tp.ref_reads.push_back(ref.reads);
      tp.ref_conds.insert(tp.ref_conds.end(), ref.alpha.begin(), ref.alpha.end());
      tp.ref_conds_begin.push_back(static_cast<int>(tp.ref_conds.size()));
      std::uint64_t need = 0;
      for (int id : ref.alpha) need |= id < 64 ? std::uint64_t{1} << id : 0;
      tp.ref_need.push_back(need);
    }
    tp.small = tp.alpha.size() <= 64 && tp.bit_ref.size() <= 64;

    tp.words = static_cast<int>((tp.bit_ref.size() + 63) / 64);
    max_words = std::max(max_words, tp.words);
    max_refs = std::max(max_refs, tp.refs.size());

    // The key slot of a reference: of the slots its bands bound, the one whose bands (over all the
    // template's references) have the most distinct endpoints, i.e. the one that tells most apart.
    std::map<int, std::vector<double>> endpoints;
    for (const Ref& ref : tp.refs)
      for (const auto& [slot, band] : ref_bands[ref.rule][ref.position]) {
        if (band.has_lo) endpoints[slot].push_back(band.lo);
        if (band.has_hi) endpoints[slot].push_back(band.hi);
      }
    for (auto& [slot, ends] : endpoints) {
      std::sort(ends.begin(), ends.end());
      ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    }
    std::map<int, std::vector<int>> keyed;  // slot -> references keyed on it
    for (std::size_t i = 0; i < tp.refs.size(); ++i) {
      const Ref& ref = tp.refs[i];
      if (ref.bit < 0) continue;
      const auto& mine = ref_bands[ref.rule][ref.position];
      int key = -1;
      bool never = false;
      for (const auto& [slot, band] : mine) {
        if (band.never()) never = true;
        if (key < 0 || endpoints[slot].size() > endpoints[key].size()) key = slot;
      }
      if (never) continue;  // its own conditions cannot all hold: in no candidate list at all
      if (key < 0) tp.unindexed.push_back(static_cast<int>(i));
      else keyed[key].push_back(static_cast<int>(i));
    }
    for (auto& [slot, list] : keyed) {
      Range range;
      range.slot = slot;
      for (int i : list) {
        const Band& b = ref_bands[tp.refs[i].rule][tp.refs[i].position].at(slot);
        if (b.has_lo) range.ends.push_back(b.lo);
        if (b.has_hi) range.ends.push_back(b.hi);
      }
      std::sort(range.ends.begin(), range.ends.end());
      range.ends.erase(std::unique(range.ends.begin(), range.ends.end()), range.ends.end());
      const int m = static_cast<int>(range.ends.size());
      const int cells = 2 * m + 1;
      auto point = [&](double v) { return static_cast<int>(std::lower_bound(range.ends.begin(), range.ends.end(), v) - range.ends.begin()); };
      std::vector<std::pair<int, int>> spans;  // cells [first, last] per reference
      std::size_t entries = 0;
      for (int i : list) {
        const Band& b = ref_bands[tp.refs[i].rule][tp.refs[i].position].at(slot);
        const int first = !b.has_lo ? 0 : 2 * point(b.lo) + (b.lo_closed ? 1 : 2);
        const int last = !b.has_hi ? cells - 1 : 2 * point(b.hi) + (b.hi_closed ? 1 : 0);
        spans.emplace_back(first, last);
        if (last >= first) entries += static_cast<std::size_t>(last - first + 1);
      }
      if (entries > max_range_entries) {  // too many overlapping bands: test them all instead
        tp.unindexed.insert(tp.unindexed.end(), list.begin(), list.end());
        continue;
      }
      std::vector<int> count(cells + 1, 0);
      for (const auto& [first, last] : spans)
        for (int c = first; c <= last; ++c) ++count[c + 1];
      range.offsets.assign(cells + 1, 0);
      for (int c = 0; c < cells; ++c) range.offsets[c + 1] = range.offsets[c] + count[c + 1];
      range.refs.assign(range.offsets[cells], 0);
      std::vector<int> fill(range.offsets.begin(), range.offsets.end() - 1);
      for (std::size_t k = 0; k < list.size(); ++k)
        for (int c = spans[k].first; c <= spans[k].second; ++c) range.refs[fill[c]++] = list[k];
      tp.ranges.push_back(std::move(range));
    }
    if (tp.small) {
      for (int ref : tp.unindexed) tp.unindexed_bits |= std::uint64_t{1} << tp.refs[ref].bit;
      for (int bit = 0; bit < static_cast<int>(tp.bit_ref.size()); ++bit)
        if (base.rules[tp.refs[tp.bit_ref[bit]].rule].patterns.size() > 1) tp.joined_bits |= std::uint64_t{1} << bit;
      for (int ref : tp.bit_ref) tp.bit_need.push_back(tp.ref_need[ref]);
      tp.slot_bits.assign(base.templates[ti].slots.size(), 0);
      for (int bit = 0; bit < static_cast<int>(tp.bit_ref.size()); ++bit)
        for (std::size_t slot = 0; slot < tp.slot_bits.size(); ++slot)
          if (tp.refs[tp.bit_ref[bit]].reads & (1u << slot)) tp.slot_bits[slot] |= std::uint64_t{1} << bit;
      for (Range& range : tp.ranges) {
        range.cell_bits.assign(range.offsets.size() - 1, 0);
        for (std::size_t c = 0; c + 1 < range.offsets.size(); ++c)
          for (int i = range.offsets[c]; i < range.offsets[c + 1]; ++i)
            range.cell_bits[c] |= std::uint64_t{1} << tp.refs[range.refs[i]].bit;
      }
    }
  }
  for (auto& list : conditions_by_parameter)
    for (auto& [t, id] : list) id = renumbered[t][id];
  for (std::size_t ri = 0; ri < base.rules.size(); ++ri) {
    RulePlan& rp = rules[ri];
    const Rule& r = base.rules[ri];
    const int n = static_cast<int>(r.patterns.size());
    rp.reads.assign(n, 0);
    for (const Condition& c : r.conditions)
      for (const Instruction& in : c.test.code)
        if (in.op == OpCode::slot && in.count < n) rp.reads[in.count] |= 1u << in.index;
    for (int p = 0; p < n; ++p) {
      rp.templates.push_back(r.patterns[p].template_index);
      rp.bits.push_back(rp.ref[p] >= 0 ? templates[r.patterns[p].template_index].refs[rp.ref[p]].bit : -1);
    }
    for (Step& step : rp.steps)  // the indexes are known now
      if (step.kind == ActionKind::set_slot)
        step.indexed = templates[r.patterns[step.pattern].template_index].slot_index[step.slot] >= 0;
    rp.join_for.assign(static_cast<std::size_t>(std::max(n, 1)) * (max_patterns_per_rule + 1), -1);
    for (int p = 0; p < n; ++p)
      for (int fixed = -1; fixed < n; ++fixed)
        for (std::size_t j = 0; j < rp.joins[p].size(); ++j)
          if (rp.joins[p][j].other < p || rp.joins[p][j].other == fixed) {
            rp.join_for[p * (max_patterns_per_rule + 1) + fixed + 1] = static_cast<int>(j);
            break;
          }
  }
}

Engine::Engine(std::shared_ptr<const RuleBase> rules, EngineOptions options)
    : rules_(std::move(rules)),
      options_(options),
      memory_(*rules_, options.facts_per_template),
      agenda_(options.agenda_capacity) {
  const RuleBase& base = *rules_;
  plan_ = std::make_shared<const Plan>(base);
  for (const auto& p : base.parameters) parameters_.push_back(p.value);
  settled_parameters_ = parameters_;
  parameter_changed_.assign(parameters_.size(), 0);
  // Until the host binds them, host functions return NaN (conditions on NaN are false): calling
  // an empty std::function would throw inside run().
  host_.assign(base.functions.size(), [](const double*, int) { return std::nan(""); });
  host_bound_.assign(base.functions.size(), 0);
  rules_by_goal_.resize(base.goals.size());
  for (std::size_t r = 0; r < base.rules.size(); ++r)
    if (base.rules[r].is_goal_rule()) rules_by_goal_[base.rules[r].concludes].push_back(static_cast<int>(r));
  for (auto& goal_rules : rules_by_goal_)
    std::stable_sort(goal_rules.begin(), goal_rules.end(),
                     [&](int a, int b) { return base.rules[a].salience > base.rules[b].salience; });
  proof_stack_.reserve(options_.max_proof_depth + 1);
  changed_.reserve(memory_.capacity());
  is_changed_.assign(memory_.capacity(), 0);
  rule_firings_.assign(base.rules.size(), 0);
  agenda_.prepare(static_cast<int>(base.groups.size()), memory_.capacity());

  // Matching state: no facts yet, so every pattern of every rule is empty.
  const std::size_t templates = base.templates.size();
  template_first_.assign(templates, 0);
  for (FactId f = memory_.capacity() - 1; f >= 0; --f) template_first_[memory_.template_of(f)] = f;
  const std::size_t per_template = static_cast<std::size_t>(std::max(options_.facts_per_template, 0));
  pass_.resize(templates);
  passing_.resize(templates);
  passing_size_.resize(templates);
  frozen_.resize(templates);
  pass_count_.resize(templates);
  open_refs_.resize(templates);
  open_position_.resize(templates);
  alpha_valid_.resize(templates);
  alpha_true_.resize(templates);
  for (std::size_t t = 0; t < templates; ++t) {
    const Plan::TemplatePlan& tp = plan_->templates[t];
    pass_[t].assign(per_template * tp.words, 0);
    if (!tp.small) {
      passing_[t].assign(per_template * tp.bit_ref.size(), 0);
      passing_size_[t].assign(per_template, 0);
    }
    frozen_[t].assign(tp.words, 0);
    pass_count_[t].assign(tp.refs.size(), 0);
    open_refs_[t].reserve(tp.open.size());
    open_position_[t].assign(tp.refs.size(), -1);
    alpha_valid_[t].assign(tp.small ? per_template : 0, 0);
    alpha_true_[t].assign(tp.small ? per_template : 0, 0);
  }
  scratch_bits_.assign(plan_->max_words, 0);
  {
    std::size_t conditions = 0, bits = 0;
    for (const auto& tp : plan_->templates) {
      conditions = std::max(conditions, tp.alpha.size());
      bits = std::max(bits, tp.bit_ref.size());
    }
    seen_generation_.assign(conditions, 0);
    seen_value_.assign(conditions, 0);
    marked_.assign(bits, 0);
    scratch_refs_.reserve(bits);
  }
  equality_.resize(plan_->equality.size());
  for (auto& index : equality_) index.reserve(per_template);
  assert_order_.assign(memory_.capacity(), 0);
  changed_slots_.assign(memory_.capacity(), 0);
  facts_per_template_ = static_cast<int>(per_template);
  nothing_.resize(templates);
  for (std::size_t t = 0; t < templates; ++t) nothing_[t].assign(plan_->templates[t].refs.size() * per_template, 0);
  gate_.assign(base.rules.size(), 1);
  inactive_.assign(base.rules.size(), 0);
  for (std::size_t r = 0; r < base.rules.size(); ++r) {
    bool gate = true;
    for (const Test& t : plan_->rules[r].gate) gate = gate && holds(t, nullptr, parameters_.data());
    gate_[r] = gate;
    if (base.rules[r].is_goal_rule()) continue;
    inactive_[r] = static_cast<int>(base.rules[r].patterns.size()) + (gate ? 0 : 1);
    if (gate) continue;
    for (std::size_t p = 0; p < base.rules[r].patterns.size(); ++p) {
      const int t = base.rules[r].patterns[p].template_index;
      const int bit = plan_->templates[t].refs[plan_->rules[r].ref[p]].bit;
      if (bit >= 0) frozen_[t][bit / 64] |= std::uint64_t{1} << (bit % 64);
    }
  }
}

bool Engine::bind_function(std::string_view name, HostFunction function, std::string* error) {
  auto index = rules_->find_function(name);
  if (!index) {
    if (error) *error = "the rule base declares no function '" + std::string(name) + "'";
    return false;
  }
  if (!function) {
    if (error) *error = "function '" + std::string(name) + "' bound to nothing";
    return false;
  }
  host_[*index] = std::move(function);
  host_bound_[*index] = 1;
  return true;
}

std::vector<std::string> Engine::unbound_functions() const {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < host_.size(); ++i)
    if (!host_bound_[i]) out.push_back(rules_->functions[i].name);
  return out;
}

// --- Matching state -------------------------------------------------------------------------

// A rule gained (delta < 0) or lost (delta > 0) a reason not to match; when it becomes able to
// match, its patterns without own conditions join their template's open list, and leave it when not.
void Engine::activity_change(int rule, int delta) {
  const int before = inactive_[rule];
  inactive_[rule] += delta;
  if ((before == 0) == (inactive_[rule] == 0)) return;
  const Rule& r = rules_->rules[rule];
  const Plan::RulePlan& rp = plan_->rules[rule];
  for (std::size_t p = 0; p < r.patterns.size(); ++p) {
    const int t = r.patterns[p].template_index;
    const int ref = rp.ref[p];
    if (plan_->templates[t].refs[ref].bit >= 0) continue;
    auto& open = open_refs_[t];
    auto& position = open_position_[t];
    if (inactive_[rule] == 0) {
      position[ref] = static_cast<int>(open.size());
      open.push_back(ref);  // capacity reserved: at most every open reference
    } else {
      const int at = position[ref];
      position[open.back()] = at;
      open[at] = open.back();
      open.pop_back();
      position[ref] = -1;
    }
  }
}

void Engine::count_change(int template_index, int ref, int delta) {
  const int rule = plan_->templates[template_index].refs[ref].rule;
  if (plan_->rules[rule].patterns == 1) return;  // its pass bit says all: no memory to count
  int& count = pass_count_[template_index][ref];
  const int before = count;
  count += delta;
  if (before == 0 && count > 0) activity_change(rule, -1);
  else if (before > 0 && count == 0) activity_change(rule, +1);
}

// The template's live fact count went from 0 to 1 (delta +1) or from 1 to 0 (delta -1).
void Engine::live_change(int template_index, int delta) {
  for (int ref : plan_->templates[template_index].open)
    activity_change(plan_->templates[template_index].refs[ref].rule, -delta);
}

void Engine::set_pass(int template_index, int local, int ref, bool pass) {
  const Plan::TemplatePlan& tp = plan_->templates[template_index];
  const int bit = tp.refs[ref].bit;
  std::uint64_t& word = pass_[template_index][static_cast<std::size_t>(local) * tp.words + bit / 64];
  const std::uint64_t mask = std::uint64_t{1} << (bit % 64);
  if (((word & mask) != 0) == pass) return;
  word ^= mask;
  if (!tp.small) {
    int* list = passing_[template_index].data() + static_cast<std::size_t>(local) * tp.bit_ref.size();
    int& size = passing_size_[template_index][local];
    if (pass) {
      list[size++] = bit;
    } else {
      int i = 0;
      while (list[i] != bit) ++i;
      list[i] = list[--size];
    }
  }
  count_change(template_index, ref, pass ? +1 : -1);
}

// Whether a fact passes a pattern's own conditions; each condition's outcome is kept until a slot
// (or parameter) it reads changes.
bool Engine::alpha_holds(int template_index, int ref, int local, const double* slots) {
  const Plan::TemplatePlan& tp = plan_->templates[template_index];
  const double* const all[max_patterns_per_rule] = {slots, slots, slots, slots};  // one pattern: any position is it
  const double* parameters = parameters_.data();
  const int* id = tp.ref_conds.data() + tp.ref_conds_begin[ref];
  const int* end = tp.ref_conds.data() + tp.ref_conds_begin[ref + 1];
  if (!tp.small) {  // many conditions: tested afresh, cheapest first
    for (; id != end; ++id)
      if (!check(tp.alpha[*id], all, parameters)) return false;
    return true;
  }
  std::uint64_t& valid = alpha_valid_[template_index][local];
  std::uint64_t& value = alpha_true_[template_index][local];
  for (; id != end; ++id) {
    const std::uint64_t m = std::uint64_t{1} << *id;
    if (!(valid & m)) {
      valid |= m;
      if (check(tp.alpha[*id], all, parameters)) value |= m;
      else value &= ~m;
    }
    if (!(value & m)) return false;
  }
  return true;
}

// Recomputes which patterns a changed fact passes: only the candidates the range indexes give, and
// of those only the ones whose own conditions read a slot that changed.
void Engine::update_alpha(FactId fact) {
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  const std::uint32_t changed = changed_slots_[fact];  // cleared by match_fact
  if (tp.words == 0) return;
  const int local = local_of(fact);
  const double* slots = memory_.slots(fact);
  const double* const all[max_patterns_per_rule] = {slots, slots, slots, slots};
  const double* parameters = parameters_.data();
  std::uint64_t* row = pass_[t].data() + static_cast<std::size_t>(local) * tp.words;
  const int* rule_of = tp.ref_rule.data();
  const int* bit_of = tp.ref_bit.data();
  const std::uint32_t* reads = tp.ref_reads.data();
  const char* gate = gate_.data();

  if (tp.small) {  // one word of bits: candidates, conditions and passes all in registers
    std::uint64_t& valid_word = alpha_valid_[t][local];
    std::uint64_t& value_word = alpha_true_[t][local];
    std::uint64_t valid = valid_word, value = value_word, affected = 0;
    for (std::uint32_t left = changed; left; left &= left - 1) {
      const auto s = static_cast<std::size_t>(__builtin_ctz(left));
      if (s >= tp.slot_readers.size()) break;
      valid &= ~tp.slot_readers[s];
      affected |= tp.slot_bits[s];
    }
    std::uint64_t candidates = tp.unindexed_bits;
    for (const Plan::Range& range : tp.ranges) {
      const int cell = range.cell(slots[range.slot]);
      if (cell >= 0) candidates |= range.cell_bits[cell];
    }
    const std::uint64_t frozen = frozen_[t][0];  // a gated-off rule's bits wait until its gate opens
    const std::uint64_t old = row[0];
    candidates &= ~frozen;
    std::uint64_t fresh = (old & candidates & ~affected) | (old & frozen);  // nothing they read changed
    const std::uint64_t* need_of = tp.bit_need.data();
    const Test* conditions = tp.alpha.data();
    for (std::uint64_t todo = candidates & affected; todo; todo &= todo - 1) {
      const int bit = __builtin_ctzll(todo);
      const std::uint64_t need = need_of[bit];
      if (need & valid & ~value) continue;  // a condition already known false
      bool pass = true;
      for (std::uint64_t missing = need & ~valid; missing; missing &= missing - 1) {
        const int id = __builtin_ctzll(missing);  // cheapest first: ids are in order of cost
        const std::uint64_t m = std::uint64_t{1} << id;
        valid |= m;
        if (check(conditions[id], all, parameters)) {
          value |= m;
        } else {
          value &= ~m;
          pass = false;
          break;
        }
      }
      if (pass) fresh |= std::uint64_t{1} << bit;
    }
    valid_word = valid;
    value_word = value;
    row[0] = fresh;
    for (std::uint64_t diff = (old ^ fresh) & tp.joined_bits; diff; diff &= diff - 1) {
      const int b = __builtin_ctzll(diff);
      count_change(t, tp.bit_ref[b], (fresh >> b) & 1 ? +1 : -1);
    }
    return;
  }

  // Many patterns: the candidates' conditions, each tested at most once in this update.
  if (++generation_ == 0) {
    std::fill(seen_generation_.begin(), seen_generation_.end(), 0);
    std::fill(marked_.begin(), marked_.end(), 0);
    generation_ = 1;
  }
  const std::uint32_t now = generation_;
  const std::size_t bits = tp.bit_ref.size();
  int* list = passing_[t].data() + static_cast<std::size_t>(local) * bits;
  int& size = passing_size_[t][local];
  std::vector<int>& fresh = scratch_refs_;
  fresh.clear();
  auto condition = [&](int id) {
    if (seen_generation_[id] != now) {
      seen_generation_[id] = now;
      seen_value_[id] = check(tp.alpha[id], all, parameters);
    }
    return seen_value_[id] != 0;
  };
  auto consider = [&](int ref) {
    if (!gate[rule_of[ref]]) return;  // a gated-off rule's bits wait until its gate opens
    const int bit = bit_of[ref];
    if ((reads[ref] & changed) == 0) {
      if ((row[bit >> 6] >> (bit & 63)) & 1) fresh.push_back(bit);
      return;
    }
    for (int i = tp.ref_conds_begin[ref]; i < tp.ref_conds_begin[ref + 1]; ++i)
      if (!condition(tp.ref_conds[i])) return;
    fresh.push_back(bit);
  };
  for (int ref : tp.unindexed) consider(ref);
  for (const Plan::Range& range : tp.ranges) {
    const int cell = range.cell(slots[range.slot]);
    if (cell < 0) continue;
    for (int i = range.offsets[cell]; i < range.offsets[cell + 1]; ++i) consider(range.refs[i]);
  }
  for (int i = 0; i < size; ++i)  // a gated-off rule keeps its bits
    if (!gate[rule_of[tp.bit_ref[list[i]]]]) fresh.push_back(list[i]);
  for (int bit : fresh) marked_[bit] = now;
  for (int i = 0; i < size; ++i) {
    const int bit = list[i];
    if (marked_[bit] == now) continue;
    row[bit >> 6] &= ~(std::uint64_t{1} << (bit & 63));
    count_change(t, tp.bit_ref[bit], -1);
  }
  for (int bit : fresh) {
    const std::uint64_t m = std::uint64_t{1} << (bit & 63);
    if (row[bit >> 6] & m) continue;
    row[bit >> 6] |= m;
    count_change(t, tp.bit_ref[bit], +1);
  }
  std::copy(fresh.begin(), fresh.end(), list);
  size = static_cast<int>(fresh.size());
}

// Retests one pattern's own conditions on every live fact of its template.
void Engine::refresh_alpha(int template_index, int ref) {
  for (FactId fact : memory_.facts_of(template_index))
    set_pass(template_index, local_of(fact), ref, alpha_holds(template_index, ref, local_of(fact), memory_.slots(fact)));
}

// A parameter that own conditions read has changed: forget those conditions' outcomes on every
// fact, and retest the patterns that have them.
void Engine::refresh_alpha_for_parameter(int parameter) {
  for (const auto& [t, id] : plan_->conditions_by_parameter[parameter]) {
    if (!plan_->templates[t].small) continue;  // nothing kept
    for (std::uint64_t& valid : alpha_valid_[t]) valid &= ~(std::uint64_t{1} << id);
  }
  for (const auto& [t, ref] : plan_->alpha_by_parameter[parameter])
    if (gate_[plan_->templates[t].refs[ref].rule]) refresh_alpha(t, ref);
}

void Engine::update_gates(int parameter) {
  for (int rule : plan_->gates_by_parameter[parameter]) {
    bool gate = true;
    for (const Test& t : plan_->rules[rule].gate) gate = gate && holds(t, nullptr, parameters_.data());
    if (gate == static_cast<bool>(gate_[rule])) continue;
    gate_[rule] = gate;
    const Rule& r = rules_->rules[rule];
    if (r.is_goal_rule()) continue;
    for (std::size_t p = 0; p < r.patterns.size(); ++p) {
      const int t = r.patterns[p].template_index;
      const int ref = plan_->rules[rule].ref[p];
      const int bit = plan_->templates[t].refs[ref].bit;
      if (bit < 0) continue;
      frozen_[t][bit / 64] ^= std::uint64_t{1} << (bit % 64);
      if (gate) refresh_alpha(t, ref);  // its bits are stale
    }
    activity_change(rule, gate ? -1 : +1);
  }
}

// Equality indexes: the live facts of a template sorted by one slot's value, then assertion order.
void Engine::index_insert(int index, FactId fact) {
  const double value = memory_.slots(fact)[plan_->equality[index].second];
  if (std::isnan(value)) return;  // equal to nothing
  auto& entries = equality_[index];
  const IndexEntry entry{value, assert_order_[fact], fact};
  auto at = std::lower_bound(entries.begin(), entries.end(), entry, [](const IndexEntry& a, const IndexEntry& b) {
    return a.value < b.value || (!(b.value < a.value) && a.order < b.order);
  });
  entries.insert(at, entry);  // capacity reserved: at most every fact of the template
}

void Engine::index_erase(int index, FactId fact, double value) {
  if (std::isnan(value)) return;
  auto& entries = equality_[index];
  const IndexEntry entry{value, assert_order_[fact], fact};
  auto at = std::lower_bound(entries.begin(), entries.end(), entry, [](const IndexEntry& a, const IndexEntry& b) {
    return a.value < b.value || (!(b.value < a.value) && a.order < b.order);
  });
  if (at != entries.end() && at->fact == fact) entries.erase(at);
}

void Engine::write_slot(FactId fact, int slot, double value) {
  changed_slots_[fact] |= 1u << slot;
  double& current = memory_.slots(fact)[slot];
  const int index = plan_->templates[memory_.template_of(fact)].slot_index[slot];
  if (index < 0) {
    current = value;
    return;
  }
  index_erase(index, fact, current);
  current = value;
  index_insert(index, fact);
}

// --- Facts and parameters -------------------------------------------------------------------

FactId Engine::assert_fact(int template_index) {
  const FactId fact = memory_.assert_fact(template_index);
  if (fact == no_fact) {
    capacity_exceeded_ = true;
    return no_fact;
  }
  assert_order_[fact] = ++assertions_;
  changed_slots_[fact] = ~0u;  // every slot is new
  {
    const std::size_t refs = plan_->templates[template_index].refs.size();
    const std::size_t local = static_cast<std::size_t>(local_of(fact));
    for (std::size_t ref = 0; ref < refs; ++ref) nothing_[template_index][ref * facts_per_template_ + local] = 0;
  }
  const Plan::TemplatePlan& tp = plan_->templates[template_index];
  for (int index : tp.slot_index)
    if (index >= 0) index_insert(index, fact);
  if (memory_.facts_of(template_index).size() == 1) live_change(template_index, +1);
  mark_changed(fact);
  return fact;
}

void Engine::retract(FactId fact) {
  if (!memory_.alive(fact)) return;
  agenda_.remove_with_fact(fact);
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  std::uint64_t* row = pass_[t].data() + static_cast<std::size_t>(local_of(fact)) * tp.words;
  for (int w = 0; w < tp.words; ++w) {
    while (row[w]) {
      const int b = __builtin_ctzll(row[w]);
      row[w] &= row[w] - 1;
      count_change(t, tp.bit_ref[w * 64 + b], -1);
    }
  }
  if (!tp.small) passing_size_[t][local_of(fact)] = 0;
  for (std::size_t s = 0; s < tp.slot_index.size(); ++s)
    if (tp.slot_index[s] >= 0) index_erase(tp.slot_index[s], fact, memory_.slots(fact)[s]);
  memory_.retract(fact);
  if (memory_.facts_of(t).empty()) live_change(t, -1);
  is_changed_[fact] = 0;  // a stale entry in changed_ is skipped by settle()
}

namespace {
bool same_value(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || a == b; }
}  // namespace

void Engine::set_slot(FactId fact, int slot, double value) {
  const double current = memory_.slots(fact)[slot];
  if (same_value(current, value)) return;
  write_slot(fact, slot, value);
  memory_.touch(fact);  // recency is the time of the latest change, not of the first in a batch
  mark_changed(fact);
}

void Engine::set_parameter(int index, double value) {
  if (same_value(parameters_[index], value)) return;
  parameters_[index] = value;
  parameter_changed_[index] = 1;
  any_parameter_changed_ = true;
  update_gates(index);
}

void Engine::mark_changed(FactId fact) {
  if (is_changed_[fact]) return;
  is_changed_[fact] = 1;
  changed_.push_back(fact);
}

void Engine::set_tracing(bool on) {
  if (on) trace_.enable(options_.trace_capacity); else trace_.disable();
}

// --- Matching -------------------------------------------------------------------------------

bool Engine::stage_holds(const Rule& r, int position, const double* const* slots, const double* parameters) const {
  const auto& tests = plan_->rules[static_cast<std::size_t>(&r - rules_->rules.data())].stage[position];
  for (const Test& t : tests)
    if (!holds(t, slots, parameters)) return false;
  return true;
}

void Engine::add_activation(int rule) {
  ++instantiations_;
  const Plan::RulePlan& rp = plan_->rules[rule];
  const int n = rp.patterns;
  if (n > 1)  // an instantiation with these facts exists: their joins must run again
    for (int i = 0; i < n; ++i)
      nothing_[rp.templates[i]][static_cast<std::size_t>(rp.ref[i]) * facts_per_template_ + local_of(binding_[i])] = 0;
  Activation* a = agenda_.begin_add();
  if (!a) {
    capacity_exceeded_ = true;
    return;
  }
  a->rule = rule;
  a->salience = rp.salience;
  a->group = rp.group;
  a->fact_count = n;
  for (int i = 0; i < n; ++i) {
    a->facts[i] = binding_[i];
    a->recency[i] = memory_.stamp(binding_[i]);
  }
  for (int i = 1; i < n; ++i)  // newest first; at most max_patterns_per_rule stamps
    for (int j = i; j > 0 && a->recency[j - 1] < a->recency[j]; --j) std::swap(a->recency[j - 1], a->recency[j]);
  agenda_.end_add();
}

// Binds patterns from `position` on; `fixed_position` is already bound to `fixed_fact` (in
// binding_ and bound_slots_), whose own conditions hold. A pattern's own conditions are its pass
// bit; the conditions that join it to earlier patterns are tested here.
void Engine::extend(int rule, int position, int fixed_position, FactId fixed_fact) {
  const Plan::RulePlan& rp = plan_->rules[rule];
  if (position == rp.patterns) {
    add_activation(rule);
    return;
  }
  const double* parameters = parameters_.data();
  auto joined = [&]() {  // the conditions that join this pattern to the earlier ones
    for (const Test& test : rp.beta[position])
      if (!check(test, bound_slots_.data(), parameters)) return false;
    return true;
  };
  if (position == fixed_position) {
    for (int q = 0; q < position; ++q)
      if (binding_[q] == fixed_fact) return;  // facts in a tuple are distinct
    if (joined()) extend(rule, position + 1, fixed_position, fixed_fact);
    return;
  }
  const int t = rp.templates[position];
  const int bit = rp.bits[position];
  const int words = plan_->templates[t].words;
  const std::uint64_t* pass = pass_[t].data();
  const int first = template_first_[t];
  auto bind = [&](FactId fact) {
    for (int q = 0; q < position; ++q)
      if (binding_[q] == fact) return;  // facts in a tuple are distinct
    if (fixed_position > position && fact == fixed_fact) return;
    if (bit >= 0 && !((pass[static_cast<std::size_t>(fact - first) * words + (bit >> 6)] >> (bit & 63)) & 1)) return;
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (joined()) extend(rule, position + 1, fixed_position, fixed_fact);
  };
  const int j = rp.join_for[position * (max_patterns_per_rule + 1) + fixed_position + 1];
  if (j >= 0) {
    const Plan::Join& join = rp.joins[position][j];
    const double value = bound_slots_[join.other][join.other_slot];
    if (std::isnan(value)) return;
    const auto& entries = equality_[join.index];
    auto it = std::lower_bound(entries.begin(), entries.end(), value,
                               [](const IndexEntry& e, double v) { return e.value < v; });
    for (; it != entries.end() && it->value == value; ++it) bind(it->fact);
    return;
  }
  for (FactId fact : memory_.facts_of(t)) bind(fact);
}

void Engine::match_fact(FactId fact) {
  agenda_.remove_with_fact(fact);
  const int t = memory_.template_of(fact);
  const Plan::TemplatePlan& tp = plan_->templates[t];
  const int local = local_of(fact);
  const std::uint32_t changed = changed_slots_[fact];
  changed_slots_[fact] = 0;
  auto start = [&](int ref) {
    const Plan::Ref& rf = tp.refs[ref];
    binding_[rf.position] = fact;
    const Plan::RulePlan& rp = plan_->rules[rf.rule];
    if (rp.patterns == 1) {  // its conditions are its own and its gate: they hold
      add_activation(rf.rule);
      return;
    }
    char& nothing = nothing_[t][static_cast<std::size_t>(ref) * facts_per_template_ + local];
    if (nothing && (changed & rp.reads[rf.position]) == 0) return;  // no instantiation then, none now
    bound_slots_[rf.position] = memory_.slots(fact);
    const std::uint64_t before = instantiations_;
    extend(rf.rule, 0, rf.position, fact);
    nothing = instantiations_ == before;
  };
  // A single-pattern rule matches when its bit is set and its gate open; a join when it is active.
  auto can = [&](int rule) { return plan_->rules[rule].patterns == 1 ? gate_[rule] != 0 : inactive_[rule] == 0; };
  if (tp.small) {
    for (std::uint64_t bits = tp.words ? pass_[t][local] : 0; bits; bits &= bits - 1) {
      const int ref = tp.bit_ref[__builtin_ctzll(bits)];
      if (can(tp.refs[ref].rule)) start(ref);
    }
  } else {
    const int* list = passing_[t].data() + static_cast<std::size_t>(local) * tp.bit_ref.size();
    const int size = passing_size_[t][local];
    for (int i = 0; i < size; ++i) {
      const int ref = tp.bit_ref[list[i]];
      if (can(tp.refs[ref].rule)) start(ref);
    }
  }
  for (int ref : open_refs_[t]) start(ref);
}

// A parameter a rule's conditions read has changed: add instantiations that hold now but did not
// before, drop those that held before but do not now; those that hold throughout keep their state.
void Engine::match_rule_for_parameters(int rule) {
  const Rule& r = rules_->rules[rule];
  const int n = static_cast<int>(r.patterns.size());
  std::array<std::size_t, max_patterns_per_rule> index{};
  int position = 0;
  while (position >= 0) {
    const auto& facts = memory_.facts_of(r.patterns[position].template_index);
    if (index[position] >= facts.size()) {
      index[position] = 0;
      --position;
      if (position >= 0) ++index[position];
      continue;
    }
    const FactId fact = facts[index[position]];
    bool usable = !is_changed_[fact];  // tuples with changed facts were just matched afresh
    for (int q = 0; q < position && usable; ++q) usable = binding_[q] != fact;
    if (!usable) { ++index[position]; continue; }
    binding_[position] = fact;
    bound_slots_[position] = memory_.slots(fact);
    if (position + 1 < n) { ++position; continue; }
    bool held = true, holds_now = true;
    for (int p = 0; p < n; ++p) {
      held = held && stage_holds(r, p, bound_slots_.data(), settled_parameters_.data());
      holds_now = holds_now && stage_holds(r, p, bound_slots_.data(), parameters_.data());
    }
    if (holds_now && !held && !agenda_.contains(rule, binding_.data(), n)) add_activation(rule);
    if (held && !holds_now) agenda_.remove(rule, binding_.data(), n);
    ++index[position];
  }
}

void Engine::settle() {
  if (any_parameter_changed_)
    for (std::size_t p = 0; p < parameters_.size(); ++p)
      if (parameter_changed_[p]) refresh_alpha_for_parameter(static_cast<int>(p));
  // Every changed fact's pass bits first: a join reads the bits of the other changed facts.
  for (FactId fact : changed_)
    if (is_changed_[fact]) update_alpha(fact);
  for (FactId fact : changed_)
    if (is_changed_[fact]) match_fact(fact);
  if (any_parameter_changed_) {
    for (std::size_t p = 0; p < parameters_.size(); ++p) {
      if (!parameter_changed_[p]) continue;
      for (int rule : plan_->rules_by_parameter[p]) match_rule_for_parameters(rule);
      parameter_changed_[p] = 0;
    }
    settled_parameters_ = parameters_;  // same size: no allocation
    any_parameter_changed_ = false;
  }
  for (FactId fact : changed_) is_changed_[fact] = 0;
  changed_.clear();
}

// --- Firing ---------------------------------------------------------------------------------

void Engine::fire(const Activation& activation) {
  ++rule_firings_[activation.rule];
  Firing* record = trace_.enabled() ? trace_.begin_firing(memory_, activation.rule, activation.facts.data(),
                                                          activation.fact_count)
                                    : nullptr;
  current_firing_ = record ? static_cast<int>(trace_.firings().size()) - 1 : -1;
  execute(rules_->rules[activation.rule], activation.facts.data());
  if (record) trace_.end_firing(memory_, *record);
}

// Runs a rule's actions with its patterns bound to `facts`.
void Engine::execute(const Rule& r, const FactId* facts) {
  const Plan::RulePlan& rp = plan_->rules[static_cast<std::size_t>(&r - rules_->rules.data())];
  std::array<const double*, max_patterns_per_rule> slots{};
  for (int i = 0; i < rp.patterns; ++i) slots[i] = memory_.slots(facts[i]);
  EvalContext context;
  context.facts = slots.data();
  context.parameters = parameters_.data();
  context.host = host_.data();
  const Value* value = rp.values.data();
  const Plan::Step* step = rp.steps.data();
  const Plan::Step* const last = step + rp.steps.size();
  for (; step != last; ++step) {
    if (step->kind == ActionKind::set_slot) {  // the common case, without touching the Action
      const double v = value_of(*value++, context);
      const FactId fact = facts[step->pattern];
      if (step->indexed) {
        set_slot(fact, step->slot, v);
        continue;
      }
      double& current = memory_.slots(fact)[step->slot];  // set_slot without an index to keep
      if (same_value(current, v)) continue;
      current = v;
      changed_slots_[fact] |= 1u << step->slot;
      memory_.touch(fact);
      mark_changed(fact);
      continue;
    }
    const Action& action = r.actions[static_cast<std::size_t>(step - rp.steps.data())];
    switch (action.kind) {
      case ActionKind::set_slot: break;
      case ActionKind::set_parameter: {
        const double v = value_of(*value++, context);
        if (rules_->parameters[action.parameter].admits(v)) set_parameter(action.parameter, v);
        else ++rejected_parameter_writes_;
        break;
      }
      case ActionKind::assert_fact: {
        const FactId fact = assert_fact(action.template_index);
        for (const auto& sv : action.slot_values) {
          const Value& v = *value++;
          if (fact != no_fact) write_slot(fact, sv.first, value_of(v, context));
        }
        break;
      }
      case ActionKind::retract: ++value; retract(facts[action.pattern]); break;
      case ActionKind::call: (void)value_of(*value++, context); break;
      case ActionKind::halt: ++value; halted_ = true; break;
      case ActionKind::prove: {
        ++value;
        std::array<FactId, max_patterns_per_rule> arguments{};
        const int count = static_cast<int>(action.goal.argument_patterns.size());
        for (int i = 0; i < count; ++i) arguments[i] = facts[action.goal.argument_patterns[i]];
        (void)prove_goal(action.goal.goal, arguments.data(), count, 0);
        break;
      }
    }
  }
}

RunResult Engine::run() noexcept {
  RunResult result;
  halted_ = false;
  capacity_exceeded_ = false;
  if (trace_.enabled()) trace_.clear();
  settle();
  const int groups = static_cast<int>(rules_->groups.size());
  for (int group = 0; group < groups && !halted_; ++group) {
    for (;;) {
      const int next = agenda_.next(group);
      if (next < 0) break;
      if (result.firings >= options_.max_firings_per_run) {  // only a firing left undone hits the cap
        result.status = RunStatus::firing_cap;
        return result;
      }
      if (deadline_expired_ && deadline_expired_(deadline_context_)) {  // the host's clock says time is up
        result.status = RunStatus::deadline;
        return result;
      }
      const Activation activation = agenda_.take(next);
      fire(activation);
      ++result.firings;
      settle();
      if (halted_) break;
    }
  }
  if (capacity_exceeded_) result.status = RunStatus::capacity_exceeded;
  else if (halted_) result.status = RunStatus::halted;
  return result;
}

}  // namespace kbc
