// A compiled, immutable rule base: templates, parameters, host functions, groups and rules, with
// every name already resolved to an index. Loaded from YAML (see rules/README.md); a file with any
// problem yields no rule base at all, only diagnostics.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/diagnostics.hpp"
#include "kbc/rules/expression.hpp"

namespace kbc {

inline constexpr int max_patterns_per_rule = 4;
inline constexpr int max_slots_per_template = 32;

// The values a slot may hold, declared as `count: {default: 0, range: "[0, inf)", integer: true}`. Checked
// where values come from outside the rules (a learned file, its default); the rules' own writes are not.
struct SlotRange {
  double low = -1e300, high = 1e300;
  bool low_open = false, high_open = false;
  bool integer = false;
  bool admits(double v) const;
  std::string text() const;  // e.g. "[0, inf), whole numbers"
};

struct Template {
  std::string name;
  std::vector<std::string> slots;
  std::vector<double> defaults;
  std::vector<SlotRange> ranges;  // one per slot (any finite value where none was declared)
  SourceLocation where;
  std::optional<int> slot(std::string_view slot_name) const;
  // Whether slot `slot` may hold `v` (finite, and inside its declared range).
  bool admits(int slot, double v) const;
};

struct ParameterSpec {
  std::string name;
  double value = 0.0;  // the default
  double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
  bool low_open = false, high_open = false;
  bool integer = false;
  std::string doc;
  SourceLocation where;
  bool admits(double v) const;
  std::string range_text() const;  // e.g. "(0, 1)"
};

// A premise over parameters that every configuration must satisfy, e.g. `a0 < b0`.
struct Requirement {
  Expression check;
  std::string message;
  SourceLocation where;
};

struct FunctionSpec {
  std::string name;
  int arity = 0;
  std::string doc;
  SourceLocation where;
};

struct Pattern {
  std::string variable;
  int template_index = 0;
};

struct Condition {
  Expression test;
  SourceLocation where;
};

// A goal for backward chaining: proved by any of the rules that conclude it. Its arguments are
// facts (of the listed templates) that the caller passes, e.g. `prove: start_node(n)`.
struct Goal {
  std::string name;
  std::vector<int> argument_templates;
  std::string doc;
  SourceLocation where;
};

// A use of a goal with arguments taken from the calling rule's pattern variables.
struct GoalCall {
  int goal = -1;
  std::vector<int> argument_patterns;
  SourceLocation where;
};

enum class ActionKind { set_slot, set_parameter, assert_fact, retract, call, halt, prove };

struct Action {
  ActionKind kind = ActionKind::halt;
  int pattern = -1;                                     // set_slot, retract
  int slot = -1;                                        // set_slot
  int parameter = -1;                                   // set_parameter
  int template_index = -1;                              // assert_fact
  Expression value;                                     // set_slot, set_parameter, call
  std::vector<std::pair<int, Expression>> slot_values;  // assert_fact: slot index -> value
  GoalCall goal;                                        // prove
  SourceLocation where;
};

struct Rule {
  std::string name;
  std::string doc;
  int group = 0;
  int salience = 0;
  std::vector<Pattern> patterns;
  std::vector<Condition> conditions;
  // stage_conditions[p]: conditions to test as soon as patterns 0..p are bound.
  std::vector<std::vector<int>> stage_conditions;
  std::vector<Action> actions;
  std::vector<int> parameters_read;  // by its conditions: a change re-evaluates the rule
  std::string counter;               // summary counter this rule's firings add to ("timeouts", ...)
  // Backward chaining: a rule that concludes a goal is never on the agenda; it is tried when the
  // goal is to be proved, its first patterns bound to the goal's arguments, and succeeds when its
  // conditions hold and every goal it `requires` is proved; then its actions run.
  int concludes = -1;
  std::vector<GoalCall>
  requires;
  SourceLocation where;
  bool is_goal_rule() const { return concludes >= 0; }
};

// A `controller:` entry of the rule file: how a client (the knowledge-based controller) maps its
// inputs and outputs onto templates and slots. The rule engine only keeps them.
struct Binding {
  std::string key;
  std::string value;
  SourceLocation where;
};

struct ParameterValue {
  double value = 0.0;
  SourceLocation where;  // where the value was set (the rule file's default, or a scenario)
};

// Immutable once loaded: one rule base can be shared by any number of engines and controllers, in any
// threads. Every member below is read-only data for the engine.
class RuleBase {
 public:
  // Parses and compiles a rule file (rules/README.md) completely. Returns nullptr when there is any problem;
  // `diagnostics` then holds all of them (FILE:LINE:COL, failure() missing or invalid). Bad input never
  // throws; only std::bad_alloc can escape. `name` is the file name used in load_string's diagnostics.
  static std::shared_ptr<const RuleBase> load_file(const std::string& path, Diagnostics& diagnostics);
  static std::shared_ptr<const RuleBase> load_string(const std::string& text, const std::string& name,
                                                     Diagnostics& diagnostics);

  std::string name;
  std::string source_file;
  std::vector<Template> templates;
  std::vector<ParameterSpec> parameters;
  std::vector<Requirement> requirements;
  std::vector<FunctionSpec> functions;
  std::vector<Goal> goals;
  std::vector<std::string> groups;
  std::vector<Rule> rules;
  std::vector<Binding> bindings;

  std::optional<int> find_template(std::string_view n) const;
  std::optional<int> find_parameter(std::string_view n) const;
  std::optional<int> find_function(std::string_view n) const;
  std::optional<int> find_rule(std::string_view n) const;
  std::optional<int> find_goal(std::string_view n) const;
  const Binding* find_binding(std::string_view key) const;

  // One value per entry of `parameters`, in that order, at the file's defaults: the starting point for
  // Controller::create (set by index from find_parameter("eps"), ...).
  std::vector<ParameterValue> default_parameters() const;
  // Checks ranges and requirements of a full set of values; reports at each value's location.
  bool check_parameters(const std::vector<ParameterValue>& values, Diagnostics& diagnostics) const;
};

}  // namespace kbc
