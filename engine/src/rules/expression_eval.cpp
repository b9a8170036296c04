// The stack machine that evaluates compiled expressions: no allocation, no exceptions.
#include <algorithm>
#include <cmath>

#include "kbc/rules/expression.hpp"

namespace kbc {

namespace {
double call_builtin(Builtin id, const double* a, int n) noexcept {
  switch (id) {
    case Builtin::abs: return std::fabs(a[0]);
    case Builtin::min: return *std::min_element(a, a + n);
    case Builtin::max: return *std::max_element(a, a + n);
    case Builtin::sign: return a[0] > 0 ? 1.0 : a[0] < 0 ? -1.0 : 0.0;
    case Builtin::sqrt: return std::sqrt(a[0]);
    case Builtin::exp: return std::exp(a[0]);
    case Builtin::log: return std::log(a[0]);
    case Builtin::clamp: return std::min(std::max(a[0], a[1]), a[2]);
    case Builtin::pow: return std::pow(a[0], a[1]);
    case Builtin::floor: return std::floor(a[0]);
    case Builtin::ceil: return std::ceil(a[0]);
  }
  return 0.0;
}
}  // namespace

double evaluate(const Expression& expression, const EvalContext& context) noexcept {
  double stack[max_expression_stack];
  int top = -1;
  const Instruction* code = expression.code.data();
  const int size = static_cast<int>(expression.code.size());
  for (int pc = 0; pc < size; ++pc) {
    const Instruction& in = code[pc];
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
      case OpCode::power: --top; stack[top] = std::pow(stack[top], stack[top + 1]); break;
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
  return top >= 0 ? stack[top] : 0.0;
}

}  // namespace kbc
