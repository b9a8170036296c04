// The rule-file loader's one class, shared by the files that implement its sections (internal):
// rule_loader.cpp (the file as a whole, names, expressions), rule_loader_declarations.cpp (templates,
// parameters, functions, groups, require, controller), rule_loader_rules.cpp (rules: match, if),
// rule_loader_actions.cpp (then) and rule_loader_goals.cpp (goals, concludes, requires).
#pragma once

#include <functional>
#include <optional>
#include <set>
#include <string>

#include "kbc/rules/rule_base.hpp"
#include "rules/rule_scope.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::rule_loading {

// Largest sections accepted: name look-ups are linear, so a generated file with 10^5 templates
// would take minutes to load; rule bases are written by hand and far smaller.
constexpr std::size_t max_section_entries = 1000;
constexpr std::size_t max_rules = 10000;

bool is_identifier(const std::string& s);

// Reads one parsed rule file into `out`, reporting every problem through the reader.
class Loader {
 public:
  Loader(yaml::Reader& reader, RuleBase& out) : in_(reader), out_(out) {}

  void load(const YAML::Node& root);

 private:
  // Reports a use of a pattern the rule's actions already retracted.
  using UsesRetracted = std::function<void(const Expression&, const YAML::Node&)>;

  // rule_loader.cpp
  bool too_many(const YAML::Node& node, std::size_t limit, const std::string& what);
  bool name_ok(const YAML::Node& key, const std::string& what);
  std::optional<Expression> expression(const YAML::Node& node, const NameResolver& scope, const std::string& what);
  bool calls_unknown_arity(const std::string& text, int offset) const;
  bool fragment(const YAML::Node& node);

  // rule_loader_declarations.cpp
  void templates(const YAML::Node& node);
  void parameters(const YAML::Node& node);
  bool range(const YAML::Node& node, const std::string& what, ParameterSpec& p);
  void slot(const YAML::Node& spec, const std::string& what, double& value, SlotRange& declared);
  void functions(const YAML::Node& node);
  void groups(const std::optional<YAML::Node>& node);
  void requirements(const YAML::Node& node);
  void bindings(const YAML::Node& node);
  void check_controller_facts();  // after the rules: none retracts a fact the controller binds

  // rule_loader_rules.cpp
  void rules(const YAML::Node& node);
  void rule(const YAML::Node& node, int number);
  void patterns(const YAML::Node& node, const std::string& what, Rule& r, Unresolved& unresolved);
  void conditions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved);

  // rule_loader_actions.cpp
  void actions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved);
  void set(const YAML::Node& target, const YAML::Node& value, const std::string& what, Rule& r, const RuleScope& scope,
           const UsesRetracted& uses_retracted);
  void assert_action(const YAML::Node& body, const std::string& what, Rule& r, const RuleScope& scope,
                     const UsesRetracted& uses_retracted);

  // rule_loader_goals.cpp
  void goals(const YAML::Node& node);
  void concludes(const YAML::Node& node, const std::string& what, Rule& r);
  std::optional<GoalCall> goal_call(const YAML::Node& node, const std::string& what, const Rule& r);
  void check_goals(const YAML::Node& root);

  yaml::Reader& in_;
  RuleBase& out_;
  std::set<std::string> unusable_templates_;  // defined, but too broken to match (already reported)
  std::set<std::string> unknown_arity_;       // functions whose `args` is missing or bad (already reported)
  int cut_open_ = 0;                          // parentheses left open by an expression YAML cut short
};

}  // namespace kbc::rule_loading
