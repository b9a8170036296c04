// The machines that evaluate compiled expressions: no allocation, no exceptions. evaluate() runs the
// fused accumulator program (expression.hpp), evaluate_reference() the plain stack program it must match.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "kbc/rules/builtins.hpp"
#include "kbc/rules/expression.hpp"

namespace kbc {

namespace {
// The truth of a value: NaN is false (rules/README.md).
inline bool truthy(double x) noexcept { return x != 0.0 && !std::isnan(x); }
inline double as_value(bool b) noexcept { return b ? 1.0 : 0.0; }
// `!=` with NaN on either side is false, like every comparison with NaN; islessgreater is exactly that.
inline bool differs(double a, double b) noexcept { return std::islessgreater(a, b); }
// A store_* instruction's write, as a rule's `set` writes: an equal value (-0 for 0, the same NaN) is no change.
inline void store(const EvalContext& context, const FusedInstruction* pc, double value) noexcept {
  double& current = context.targets[pc->to_pattern][pc->to_slot];
  if (std::memcmp(&current, &value, sizeof value) == 0 || current == value) return;
  current = value;
  context.written[pc->to_pattern] |= 1u << pc->to_slot;
}
}  // namespace

double evaluate_reference(const Expression& expression, const EvalContext& context) noexcept {
  double stack[max_expression_stack];
  int top = -1;
  const Instruction* code = expression.code.data();
  const int size = static_cast<int>(expression.code.size());
  for (int pc = 0; pc < size; ++pc) {
    const Instruction& in = code[pc];
    // (unformatted: one operation a line)
    // clang-format off
    switch (in.op) {
      case OpCode::constant: stack[++top] = in.value; break;
      case OpCode::slot: stack[++top] = context.facts[in.count][in.index]; break;
      case OpCode::parameter: stack[++top] = context.parameters[in.index]; break;
      case OpCode::negate: stack[top] = -stack[top]; break;
      case OpCode::logical_not: stack[top] = stack[top] == 0.0 ? 1.0 : 0.0; break;
      case OpCode::truth: stack[top] = stack[top] != 0.0 && !std::isnan(stack[top]) ? 1.0 : 0.0; break;
      case OpCode::add: --top; stack[top] += stack[top + 1]; break;
      case OpCode::subtract: --top; stack[top] -= stack[top + 1]; break;
      case OpCode::multiply: --top; stack[top] *= stack[top + 1]; break;
      case OpCode::divide: --top; stack[top] /= stack[top + 1]; break;
      case OpCode::modulo: --top; stack[top] = std::fmod(stack[top], stack[top + 1]); break;
      case OpCode::power: --top; stack[top] = power(stack[top], stack[top + 1]); break;
      case OpCode::less: --top; stack[top] = stack[top] < stack[top + 1] ? 1.0 : 0.0; break;
      case OpCode::less_equal: --top; stack[top] = stack[top] <= stack[top + 1] ? 1.0 : 0.0; break;
      case OpCode::greater: --top; stack[top] = stack[top] > stack[top + 1] ? 1.0 : 0.0; break;
      case OpCode::greater_equal: --top; stack[top] = stack[top] >= stack[top + 1] ? 1.0 : 0.0; break;
      case OpCode::equal: --top; stack[top] = stack[top] == stack[top + 1] ? 1.0 : 0.0; break;
      case OpCode::not_equal:  // a comparison with NaN is false (rules/README.md), unlike IEEE's !=
        --top;
        stack[top] = stack[top] != stack[top + 1] && !std::isnan(stack[top]) && !std::isnan(stack[top + 1]) ? 1.0 : 0.0;
        break;
      case OpCode::jump: pc = in.index - 1; break;
      case OpCode::jump_if_false:
        if (!(stack[top--] != 0.0) || std::isnan(stack[top + 1])) pc = in.index - 1;
        break;
      case OpCode::and_jump:  // a && b: a false -> result 0 without evaluating b
        if (!(stack[top] != 0.0) || std::isnan(stack[top])) { stack[top] = 0.0; pc = in.index - 1; } else { --top; }
        break;
      case OpCode::or_jump:
        if (stack[top] != 0.0 && !std::isnan(stack[top])) { stack[top] = 1.0; pc = in.index - 1; } else { --top; }
        break;
      case OpCode::builtin:
        top -= in.count - 1;
        stack[top] = call_builtin(static_cast<Builtin>(in.index), &stack[top], in.count);
        break;
      case OpCode::host:
        top -= in.count - 1;
        stack[top] = context.host[in.index](&stack[top], in.count);
        break;
    }
  }
  // clang-format on
  return top >= 0 ? stack[top] : 0.0;
}

// (unformatted: the machine's macros and its operations as a table, one a line)
// clang-format off
// The accumulator machine. Each operation is written once below, between OP(name) and NEXT; with GCC or
// clang they are labels reached by computed goto (one indirect jump per instruction, no bounds check),
// otherwise cases of a switch. Invariant: with d values on the stack, the top is `acc` and the other
// d - 1 are stack[0..top], top = d - 2; the compiler picked load_ or push_, and a plain or _pop jump,
// knowing d. -DKBC_EXPRESSION_SWITCH builds the switch with GCC too, to test it.
#if defined(__GNUC__) && !defined(KBC_EXPRESSION_SWITCH)
#define KBC_COMPUTED_GOTO 1
#else
#define KBC_COMPUTED_GOTO 0
#endif
#if KBC_COMPUTED_GOTO
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // labels as values
#define KBC_LABEL(name) &&op_##name,
#define OP(name) op_##name:
#define DISPATCH goto* dispatch[static_cast<int>(pc->op)]
#else
#define OP(name) case FusedOp::name:
#define DISPATCH continue
#endif
#define NEXT \
  ++pc;      \
  DISPATCH
#define SLOT (context.facts[pc->count][pc->index])
#define PARAMETER (context.parameters[pc->index])
#define CONSTANT (pc->value)
#define POP (stack[top--])
// One operation: acc = expr_of_a_b with a and b taken from `left` and `right`.
#define APPLY(label, left, right, expr_of_a_b) \
  OP(label) {                                  \
    const double a = left, b = right;          \
    acc = (expr_of_a_b);                       \
  }                                            \
  NEXT;
// op with the left operand popped, or the leaf operand from the instruction on the right...
#define BINARY(name, expr_of_a_b)                        \
  APPLY(name, POP, acc, expr_of_a_b)                     \
  APPLY(name##_slot, acc, SLOT, expr_of_a_b)             \
  APPLY(name##_parameter, acc, PARAMETER, expr_of_a_b)   \
  APPLY(name##_constant, acc, CONSTANT, expr_of_a_b)
// ... or on the left (the r-forms).
#define REVERSED(name, expr_of_a_b)                         \
  APPLY(r##name##_slot, SLOT, acc, expr_of_a_b)             \
  APPLY(r##name##_parameter, PARAMETER, acc, expr_of_a_b)   \
  APPLY(r##name##_constant, CONSTANT, acc, expr_of_a_b)

double evaluate(const Expression& expression, const EvalContext& context) noexcept {
  if (expression.fused.empty()) return evaluate_reference(expression, context);
#if KBC_COMPUTED_GOTO
  static void* const dispatch[] = {KBC_FUSED_OPS(KBC_LABEL)};
#endif
  double stack[max_expression_stack];
  int top = -1;
  double acc = 0.0;
  const FusedInstruction* const code = expression.fused.data();
  const FusedInstruction* pc = code;
#if !KBC_COMPUTED_GOTO
  for (;;) switch (pc->op) {
#endif
  DISPATCH;
  OP(load_slot) acc = SLOT; NEXT;
  OP(load_parameter) acc = PARAMETER; NEXT;
  OP(load_constant) acc = CONSTANT; NEXT;
  OP(push_slot) stack[++top] = acc; acc = SLOT; NEXT;
  OP(push_parameter) stack[++top] = acc; acc = PARAMETER; NEXT;
  OP(push_constant) stack[++top] = acc; acc = CONSTANT; NEXT;
  OP(negate) acc = -acc; NEXT;
  OP(logical_not) acc = as_value(acc == 0.0); NEXT;
  OP(truth) acc = as_value(truthy(acc)); NEXT;
  BINARY(add, a + b)
  BINARY(subtract, a - b)
  REVERSED(subtract, a - b)
  BINARY(multiply, a * b)
  BINARY(divide, a / b)
  REVERSED(divide, a / b)
  OP(modulo) { const double a = POP; acc = std::fmod(a, acc); } NEXT;
  OP(power) { const double a = POP; acc = power(a, acc); } NEXT;
  OP(power_constant) acc = power(acc, CONSTANT); NEXT;
  // A leaf on the left of a comparison is compiled as the mirrored comparison, so there are no r-forms.
  BINARY(less, as_value(a < b))
  BINARY(less_equal, as_value(a <= b))
  BINARY(greater, as_value(a > b))
  BINARY(greater_equal, as_value(a >= b))
  BINARY(equal, as_value(a == b))
  BINARY(not_equal, as_value(differs(a, b)))
  OP(jump) pc = code + pc->index; DISPATCH;
  OP(jump_if_false) if (!truthy(acc)) { pc = code + pc->index; DISPATCH; } NEXT;
  OP(jump_if_false_pop) {
    const bool holds = truthy(acc);
    acc = POP;
    if (!holds) { pc = code + pc->index; DISPATCH; }
  }
  NEXT;
  // a && b: a false -> result 0 without evaluating b; a || b: a true -> 1.
  OP(and_jump) if (!truthy(acc)) { acc = 0.0; pc = code + pc->index; DISPATCH; } NEXT;
  OP(and_jump_pop) if (!truthy(acc)) { acc = 0.0; pc = code + pc->index; DISPATCH; } acc = POP; NEXT;
  OP(or_jump) if (truthy(acc)) { acc = 1.0; pc = code + pc->index; DISPATCH; } NEXT;
  OP(or_jump_pop) if (truthy(acc)) { acc = 1.0; pc = code + pc->index; DISPATCH; } acc = POP; NEXT;
  // The builtins as call_builtin computes them, on acc and the stack.
  OP(abs) acc = std::fabs(acc); NEXT;
  OP(sign) acc = acc > 0 ? 1.0 : acc < 0 ? -1.0 : 0.0; NEXT;
  OP(sqrt) acc = std::sqrt(acc); NEXT;
  OP(exp) acc = std::exp(acc); NEXT;
  OP(log) acc = std::log(acc); NEXT;
  OP(floor) acc = std::floor(acc); NEXT;
  OP(ceil) acc = std::ceil(acc); NEXT;
  OP(min2) { const double a = POP; acc = acc < a ? acc : a; } NEXT;  // *std::min_element of {a, acc}
  OP(max2) { const double a = POP; acc = a < acc ? acc : a; } NEXT;  // *std::max_element of {a, acc}
  OP(clamp) {
    const double high = acc, low = POP, x = POP;
    acc = std::min(std::max(x, low), high);
  }
  NEXT;
  OP(builtin) {
    stack[++top] = acc;
    top -= pc->count;
    acc = call_builtin(static_cast<Builtin>(pc->index), &stack[top + 1], pc->count);
  }
  NEXT;
  OP(host) {
    stack[++top] = acc;
    top -= pc->count;
    acc = context.host[pc->index](&stack[top + 1], pc->count);
  }
  NEXT;
  OP(host_empty_stack) acc = context.host[pc->index](stack, 0); NEXT;  // a call without arguments, first
  // The stack is empty after a store: the next value starts with a load.
  OP(store_slot) store(context, pc, acc); NEXT;
  OP(store_copy_slot) store(context, pc, SLOT); NEXT;
  OP(store_parameter) store(context, pc, PARAMETER); NEXT;
  OP(store_constant) store(context, pc, CONSTANT); NEXT;
  OP(end) return acc;
#if !KBC_COMPUTED_GOTO
  }
#endif
}

// clang-format on

#undef REVERSED
#undef BINARY
#undef APPLY
#undef POP
#undef CONSTANT
#undef PARAMETER
#undef SLOT
#undef NEXT
#undef DISPATCH
#undef OP
#if KBC_COMPUTED_GOTO
#undef KBC_LABEL
#pragma GCC diagnostic pop
#endif
#undef KBC_COMPUTED_GOTO

}  // namespace kbc
