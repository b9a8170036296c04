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

enum class OpCode : std::uint8_t {
  constant, slot, parameter,
  negate, logical_not, truth,
  add, subtract, multiply, divide, modulo, power,
  less, less_equal, greater, greater_equal, equal, not_equal,
  jump, jump_if_false, and_jump, or_jump,
  builtin, host,
};

enum class Builtin : std::uint8_t { abs, min, max, sign, sqrt, exp, log, clamp, pow, floor, ceil };

struct Instruction {
  OpCode op;
  std::uint8_t count = 0;  // arguments of a call; pattern position of a slot
  std::int32_t index = 0;  // slot, parameter, builtin or host function index; jump target
  double value = 0.0;      // constant
};

// A compiled expression. Immutable once built.
struct Expression {
  std::vector<Instruction> code;
  int max_stack = 0;
  std::string source;
  std::uint32_t patterns_used = 0;   // bit i: reads a slot of the fact bound to pattern i
  std::vector<int> parameters_used;  // sorted, unique
  bool calls_host = false;
  int last_pattern() const;          // highest pattern read, -1 if none
};

// Host functions receive their arguments in a contiguous array (`count` of them, the declared arity).
// They are called inside Engine::run(), so inside Controller::step(): keep them short and free of
// allocation, locks and blocking I/O.
using HostFunction = std::function<double(const double* args, int count)>;

struct EvalContext {
  const double* const* facts = nullptr;  // slot array of the fact bound to each pattern
  const double* parameters = nullptr;
  const HostFunction* host = nullptr;    // indexed by host function index
};

inline constexpr int max_expression_stack = 64;

double evaluate(const Expression& expression, const EvalContext& context) noexcept;

// How names in an expression resolve; supplied by the rule compiler.
class NameResolver {
 public:
  virtual ~NameResolver() = default;
  struct SlotRef { int pattern; int slot; };
  struct HostRef { int index; int arity; };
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
