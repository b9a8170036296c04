// Name resolution for one rule's expressions; see rule_scope.hpp.
#include "rules/rule_scope.hpp"

#include "yaml/yaml_reader.hpp"

namespace kbc::rule_loading {

std::optional<RuleScope::SlotRef> RuleScope::slot(std::string_view variable, std::string_view slot,
                                                  std::string& error) const {
  if (patterns_) {
    for (std::size_t p = 0; p < patterns_->size(); ++p) {
      const Pattern& pattern = (*patterns_)[p];
      if (pattern.variable != variable) continue;
      const Template& t = base_.templates[pattern.template_index];
      if (auto s = t.slot(slot)) return SlotRef{static_cast<int>(p), *s};
      error = "template '" + t.name + "' has no slot '" + std::string(slot) + "'" + yaml::did_you_mean(slot, t.slots);
      return std::nullopt;
    }
  }
  if (unresolved_ && unresolved_->covers(variable)) {
    error.clear();
    return std::nullopt;
  }
  std::vector<std::string> vars;
  if (patterns_)
    for (const auto& p : *patterns_) vars.push_back(p.variable);
  error = "unknown variable '" + std::string(variable) + "'" +
          (!patterns_ ? std::string(" (this expression may use parameters only)")
                      : yaml::did_you_mean(variable, vars) + " (bind it in 'match')");
  return std::nullopt;
}

std::optional<RuleScope::HostRef> RuleScope::host_function(std::string_view name) const {
  if (auto f = base_.find_function(name)) return HostRef{*f, base_.functions[*f].arity};
  return std::nullopt;
}

std::vector<std::string> RuleScope::names() const {
  std::vector<std::string> out;
  for (const auto& p : base_.parameters) out.push_back(p.name);
  return out;
}

}  // namespace kbc::rule_loading
