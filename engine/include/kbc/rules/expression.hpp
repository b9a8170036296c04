// The rule language's expressions, compiled once at load into a flat stack program whose names are
// already resolved to slot and parameter indices, then evaluated without allocation.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kbc {

// (unformatted: the opcodes in groups of a kind, one line each)
// clang-format off
enum class OpCode : std::uint8_t {
  constant, slot, parameter,
  negate, logical_not, truth,
  add, subtract, multiply, divide, modulo, power,
  less, less_equal, greater, greater_equal, equal, not_equal,
  jump, jump_if_false, and_jump, or_jump,
  builtin, host,
};
// clang-format on

enum class Builtin : std::uint8_t { abs, min, max, sign, sqrt, exp, log, clamp, pow, floor, ceil };

struct Instruction {
  OpCode op;
  std::uint8_t count = 0;  // arguments of a call; pattern position of a slot
  std::int32_t index = 0;  // slot, parameter, builtin or host function index; jump target
  double value = 0.0;      // constant
};

// The program evaluate() runs: the same computation as `code`, with the top of the stack held in a local
// (the accumulator, "acc") and a slot, parameter or constant operand fused into the instruction that
// uses it, so `n.b - (n.b - n.c) * K` is 4 instructions instead of 7 and pushes nothing. Suffixes:
// _slot/_parameter/_constant take that operand from the instruction (acc = acc op operand); r-forms
// (rsubtract_slot) have it on the left (acc = operand op acc); no suffix: the left operand is popped
// (acc = popped op acc). load_* set acc on an empty stack, push_* push acc first; *_pop variants pop
// the next value into acc where the plain ones leave an empty stack. store_slot (only in the engine's action
// programs, detail::chain_stores) writes acc into a slot of EvalContext::targets, as a rule's `set` does;
// store_copy_slot, store_parameter and store_constant write that operand instead (a value that is one leaf).
// Listed once here so the enum and the evaluator's dispatch table cannot disagree.
// (unformatted: a table)
// clang-format off
#define KBC_FUSED_OPS(X)                                                                                   \
  X(load_slot) X(load_parameter) X(load_constant) X(push_slot) X(push_parameter) X(push_constant)          \
  X(negate) X(logical_not) X(truth)                                                                        \
  X(add) X(add_slot) X(add_parameter) X(add_constant)                                                      \
  X(subtract) X(subtract_slot) X(subtract_parameter) X(subtract_constant)                                  \
  X(rsubtract_slot) X(rsubtract_parameter) X(rsubtract_constant)                                           \
  X(multiply) X(multiply_slot) X(multiply_parameter) X(multiply_constant)                                  \
  X(divide) X(divide_slot) X(divide_parameter) X(divide_constant)                                          \
  X(rdivide_slot) X(rdivide_parameter) X(rdivide_constant)                                                 \
  X(modulo) X(power) X(power_constant)                                                                     \
  X(less) X(less_slot) X(less_parameter) X(less_constant)                                                  \
  X(less_equal) X(less_equal_slot) X(less_equal_parameter) X(less_equal_constant)                          \
  X(greater) X(greater_slot) X(greater_parameter) X(greater_constant)                                      \
  X(greater_equal) X(greater_equal_slot) X(greater_equal_parameter) X(greater_equal_constant)              \
  X(equal) X(equal_slot) X(equal_parameter) X(equal_constant)                                              \
  X(not_equal) X(not_equal_slot) X(not_equal_parameter) X(not_equal_constant)                              \
  X(jump) X(jump_if_false) X(jump_if_false_pop) X(and_jump) X(and_jump_pop) X(or_jump) X(or_jump_pop)      \
  X(abs) X(sign) X(sqrt) X(exp) X(log) X(floor) X(ceil) X(min2) X(max2) X(clamp) X(builtin)                \
  X(host) X(host_empty_stack)                                                                  \
  X(store_slot) X(store_copy_slot) X(store_parameter) X(store_constant) X(end)
// clang-format on

#define KBC_FUSED_OP_NAME(name) name,
enum class FusedOp : std::uint8_t { KBC_FUSED_OPS(KBC_FUSED_OP_NAME) };
#undef KBC_FUSED_OP_NAME

struct FusedInstruction {
  FusedOp op;
  std::uint8_t count = 0;                    // as in Instruction
  std::uint8_t to_pattern = 0, to_slot = 0;  // store_*: the slot written (of the fact bound to that pattern)
  std::int32_t index = 0;                    // as in Instruction; a jump target indexes `fused`
  double value = 0.0;
};

// A compiled expression. Immutable once built.
struct Expression {
  std::vector<Instruction> code;        // what the engine, explain and certify read
  std::vector<FusedInstruction> fused;  // what evaluate() runs; ends with `end`; empty: evaluate runs `code`
  int max_stack = 0;
  std::string source;
  std::uint32_t patterns_used = 0;   // bit i: reads a slot of the fact bound to pattern i
  std::vector<int> parameters_used;  // sorted, unique
  bool calls_host = false;
  int last_pattern() const;  // highest pattern read, -1 if none
  // The one pattern whose fact it reads, -1 if it reads none or several: a condition with one is an own
  // condition of that pattern (matching keeps it as a pass bit; compiled rule bases compute them so).
  int sole_pattern() const;
};

// Host functions receive their arguments in a contiguous array (`count` of them, the declared arity).
// They are called inside Engine::run(), so inside Controller::step(): keep them short and free of
// allocation, locks and blocking I/O.
using HostFunction = std::function<double(const double* args, int count)>;

// A host function as the engine and compiled rules call it: a plain function of the host's pointer, one
// indirect call and no std::function in between. HostCall::of(f) calls a HostFunction, which must
// outlive it; Engine::bind_function(name, HostCall) binds a plain function directly.
struct HostCall {
  using Function = double (*)(void* context, const double* args, int count);
  Function function = nullptr;
  void* context = nullptr;
  double operator()(const double* args, int count) const { return function(context, args, count); }
  static HostCall of(const HostFunction& f) { return {&call_function, const_cast<HostFunction*>(&f)}; }

 private:
  static double call_function(void* f, const double* args, int count) {
    return (*static_cast<const HostFunction*>(f))(args, count);
  }
};
// HostCall::of each of `count` functions, in order (for an EvalContext's `host`); they must outlive the calls.
inline std::vector<HostCall> host_calls_of(const HostFunction* functions, std::size_t count) {
  std::vector<HostCall> calls;
  calls.reserve(count);
  for (std::size_t i = 0; i < count; ++i) calls.push_back(HostCall::of(functions[i]));
  return calls;
}

struct EvalContext {
  const double* const* facts = nullptr;  // slot array of the fact bound to each pattern
  const double* parameters = nullptr;
  const HostCall* host = nullptr;  // indexed by host function index
  // For store_slot only: the same slot arrays, writable, and per pattern the bits of the slots it changed
  // (a store of an equal value, -0 for 0 or the same NaN, changes nothing).
  double* const* targets = nullptr;
  std::uint32_t* written = nullptr;
};

inline constexpr int max_expression_stack = 64;

double evaluate(const Expression& expression, const EvalContext& context) noexcept;
// The plain stack machine over `code`, the definition evaluate() must match bit for bit
// (tests/engine/test_expression_fused.cpp); also what evaluate() runs for an Expression built by hand.
double evaluate_reference(const Expression& expression, const EvalContext& context) noexcept;

// How names in an expression resolve; supplied by the rule compiler.
class NameResolver {
 public:
  virtual ~NameResolver() = default;
  struct SlotRef {
    int pattern;
    int slot;
  };
  struct HostRef {
    int index;
    int arity;
  };
  // `var.slot`; on failure returns nullopt and sets `error`.
  virtual std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const = 0;
  virtual std::optional<int> parameter(std::string_view name) const = 0;
  virtual std::optional<HostRef> host_function(std::string_view name) const = 0;
  virtual bool host_calls_allowed() const = 0;
  virtual std::vector<std::string> names() const = 0;  // for "did you mean"
};

struct CompileError {
  int offset = 0;  // 0-based character offset inside the expression text
  std::string message;
};

// Compiles `text`; returns the expression or the first error with its column.
std::optional<Expression> compile_expression(std::string_view text, const NameResolver& names, CompileError& error);

}  // namespace kbc
