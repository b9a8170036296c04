// Name resolution for one rule's expressions while its file loads: pattern variables, parameters and
// host functions (internal to the rule-file loader).
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "kbc/rules/rule_base.hpp"

namespace kbc::rule_loading {

// Variables of a rule whose pattern is already reported as broken (its template is unknown or
// unusable, or `match` itself is bad): uses of them are not reported again.
struct Unresolved {
  std::set<std::string> variables;
  bool all = false;  // `match` is missing or not a map: every variable is unresolved
  bool covers(std::string_view variable) const { return all || variables.count(std::string(variable)) > 0; }
};

// Resolves names for one rule: its pattern variables, the parameters and the host functions.
// A failed look-up with an empty error message means "already reported".
class RuleScope final : public NameResolver {
 public:
  RuleScope(const RuleBase& base, const std::vector<Pattern>* patterns, bool actions,
            const Unresolved* unresolved = nullptr)
      : base_(base), patterns_(patterns), actions_(actions), unresolved_(unresolved) {}
  std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const override;
  std::optional<int> parameter(std::string_view name) const override { return base_.find_parameter(name); }
  std::optional<HostRef> host_function(std::string_view name) const override;
  bool host_calls_allowed() const override { return actions_; }
  std::vector<std::string> names() const override;

 private:
  const RuleBase& base_;
  const std::vector<Pattern>* patterns_;
  bool actions_;
  const Unresolved* unresolved_;
};

}  // namespace kbc::rule_loading
