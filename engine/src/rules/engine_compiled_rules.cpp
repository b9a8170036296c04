// Choosing the compiled form of the rule base (kbc/rules/compiled.hpp) among those the host passed in
// EngineOptions::compiled, and what the engine needs to run it.
#include <algorithm>

#include "kbc/rules/engine.hpp"
#include "rules/engine_plan.hpp"

namespace kbc {

void Engine::use_compiled(const RuleBase& base) {
  compiled_alpha_.assign(base.templates.size(), nullptr);
  if (options_.compiled.empty()) return;
  const std::uint64_t fingerprint = rule_base_fingerprint(base);
  for (const CompiledRuleBase* c : options_.compiled)
    if (c && c->fingerprint == fingerprint && c->rule_count == static_cast<int>(base.rules.size()) &&
        c->template_count == static_cast<int>(base.templates.size())) {
      compiled_ = c;
      compiled_rules_ = c->rules;
      break;
    }
  if (!compiled_) return;
  // A template of one word of pass bits whose patterns with own conditions are the plan's, bit by bit: the
  // compiled code numbers them as the plan does (forward rules in order, a rule's patterns in order).
  for (std::size_t t = 0; t < base.templates.size(); ++t) {
    const Plan::TemplatePlan& tp = plan_->templates[t];
    const CompiledTemplate& ct = compiled_->templates[t];
    if (ct.alpha && tp.words == 1 && ct.patterns == static_cast<int>(tp.bit_ref.size())) compiled_alpha_[t] = ct.alpha;
  }
}

}  // namespace kbc
