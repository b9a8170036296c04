// Fuzz target: the expression compiler (compile_expression) and the evaluator. The input is one
// expression. The names it may use are those of rules/paper.yaml: pattern variables s, n, x, e
// (patterns 0-3) with the paper's slots, its parameters, and its host functions. Each input is
// compiled twice, as a condition (host calls refused) and as an action (allowed); what compiles is
// evaluated, with the stack bound the compiler promises checked.
#include <algorithm>
#include <array>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_common.hpp"
#include "kbc/rules/expression.hpp"

namespace {

constexpr std::array<std::string_view, 4> variables{"s", "n", "x", "e"};
constexpr std::array<std::string_view, 20> slots{"axis",  "k",       "desired", "target", "a",     "b",     "c",
                                                 "e",     "iter",    "best_c",  "best_e", "done",  "asked", "dir",
                                                 "turns", "learned", "ea",      "eb",     "count", "last_c"};
constexpr std::array<std::string_view, 12> parameters{
    "K", "eps", "a0", "b0", "N", "delta", "bound_action", "widen", "a_limit", "b_limit", "K_low", "K_high"};
struct Host {
  std::string_view name;
  int arity;
};
constexpr std::array<Host, 3> hosts{{{"predict", 2}, {"ask_operator", 3}, {"now", 0}}};

class Names : public kbc::NameResolver {
 public:
  explicit Names(bool host_calls) : host_calls_(host_calls) {}
  std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const override {
    const auto v = std::find(variables.begin(), variables.end(), variable);
    if (v == variables.end()) {
      error = "unknown variable '" + std::string(variable) + "'";
      return std::nullopt;
    }
    const auto s = std::find(slots.begin(), slots.end(), slot);
    if (s == slots.end()) {
      error = "no slot '" + std::string(slot) + "'";
      return std::nullopt;
    }
    return SlotRef{static_cast<int>(v - variables.begin()), static_cast<int>(s - slots.begin())};
  }
  std::optional<int> parameter(std::string_view name) const override {
    const auto p = std::find(parameters.begin(), parameters.end(), name);
    if (p == parameters.end()) return std::nullopt;
    return static_cast<int>(p - parameters.begin());
  }
  std::optional<HostRef> host_function(std::string_view name) const override {
    for (std::size_t i = 0; i < hosts.size(); ++i)
      if (hosts[i].name == name) return HostRef{static_cast<int>(i), hosts[i].arity};
    return std::nullopt;
  }
  bool host_calls_allowed() const override { return host_calls_; }
  std::vector<std::string> names() const override {
    std::vector<std::string> out(parameters.begin(), parameters.end());
    for (auto v : variables)
      for (auto s : slots) out.push_back(std::string(v) + "." + std::string(s));
    return out;
  }

 private:
  bool host_calls_;
};

void check(bool ok, const char* what) {
  if (!ok) kbc::fuzz::exception_finding("fuzz_expression", what);
}

void compile_and_run(std::string_view text, bool host_calls) {
  const Names names(host_calls);
  kbc::CompileError error;
  auto expression = kbc::compile_expression(text, names, error);
  if (!expression) {
    check(!error.message.empty(), "failed without a message");
    check(error.offset >= 0 && static_cast<std::size_t>(error.offset) <= text.size(), "error offset outside the text");
    return;
  }
  check(expression->max_stack >= 1 && expression->max_stack <= kbc::max_expression_stack, "stack bound out of range");
  check(host_calls || !expression->calls_host, "a condition calls the host");
  for (const auto& in : expression->code) {
    if (in.op == kbc::OpCode::jump || in.op == kbc::OpCode::jump_if_false || in.op == kbc::OpCode::and_jump ||
        in.op == kbc::OpCode::or_jump)
      check(in.index >= 0 && in.index <= static_cast<int>(expression->code.size()), "jump outside the program");
    if (in.op == kbc::OpCode::slot) check(in.count < variables.size() && in.index < int(slots.size()), "bad slot");
    if (in.op == kbc::OpCode::parameter) check(in.index >= 0 && in.index < int(parameters.size()), "bad parameter");
    if (in.op == kbc::OpCode::host) check(in.index >= 0 && in.index < int(hosts.size()), "bad host function");
  }
  // Values that make comparisons, NaN handling and division interesting.
  std::array<std::array<double, kbc::max_slots_per_template>, variables.size()> facts{};
  for (std::size_t v = 0; v < facts.size(); ++v)
    for (std::size_t s = 0; s < facts[v].size(); ++s)
      facts[v][s] = static_cast<double>(v) - static_cast<double>(s) * 0.5;
  facts[3][7] = std::numeric_limits<double>::quiet_NaN();
  std::array<const double*, variables.size()> fact_ptrs{};
  for (std::size_t v = 0; v < facts.size(); ++v) fact_ptrs[v] = facts[v].data();
  const std::array<double, parameters.size()> values{0.6, 0.01, -30, 30, 60, 0.05, 3, 2, -1000, 1000, 0.1, 0.9};
  const std::array<kbc::HostFunction, hosts.size()> host{
      [](const double* a, int n) { return n == 2 ? a[0] + a[1] : 0.0; },
      [](const double* a, int n) { return n == 3 ? a[2] * 2 : 0.0; },
      [](const double*, int n) { return n == 0 ? 1.0 : 0.0; }};
  const auto calls = kbc::host_calls_of(host.data(), host.size());
  kbc::EvalContext context;
  context.facts = fact_ptrs.data();
  context.parameters = values.data();
  context.host = calls.data();
  (void)kbc::evaluate(*expression, context);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kbc::fuzz::max_input_bytes) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    compile_and_run(text, false);
    compile_and_run(text, true);
  } catch (const std::exception& e) {
    kbc::fuzz::exception_finding("fuzz_expression", e.what());
  } catch (...) {
    kbc::fuzz::exception_finding("fuzz_expression", "not a std::exception");
  }
  return 0;
}
