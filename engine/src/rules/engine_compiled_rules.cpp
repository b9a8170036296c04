// Choosing the compiled form of the rule base (kbc/rules/compiled.hpp) among those the host passed in
// EngineOptions::compiled, and what the engine needs to run it.
#include <algorithm>

#include "kbc/rules/engine.hpp"
#include "rules/engine_plan.hpp"

namespace kbc {

std::vector<std::uint32_t> Engine::indexed_slots_of(const Plan& plan) {
  std::vector<std::uint32_t> indexed(plan.templates.size(), 0);
  for (std::size_t t = 0; t < plan.templates.size(); ++t)
    for (std::size_t slot = 0; slot < plan.templates[t].slot_index.size(); ++slot)
      if (plan.templates[t].slot_index[slot] >= 0) indexed[t] |= 1u << slot;
  return indexed;
}

std::vector<std::uint32_t> Engine::indexed_slots(const RuleBase& rules) { return indexed_slots_of(Plan(rules)); }

void Engine::use_compiled(const RuleBase& base) {
  indexed_slots_ = indexed_slots_of(*plan_);
  compiled_alpha_.assign(base.templates.size(), nullptr);
  if (options_.compiled.empty()) return;
  const std::uint64_t fingerprint = rule_base_fingerprint(base);
  // Its actions write in place the slots this engine keeps in no equality index, through it the others
  // (and it has the rule base's templates, which the pass bits below rely on too).
  auto writes_as_indexed = [&](const CompiledRuleBase& c) {
    return c.indexed_slots && c.template_count == static_cast<int>(base.templates.size()) &&
           std::equal(indexed_slots_.begin(), indexed_slots_.end(), c.indexed_slots);
  };
  for (const CompiledRuleBase* c : options_.compiled)
    if (c && c->fingerprint == fingerprint && c->rule_count == static_cast<int>(base.rules.size()) &&
        writes_as_indexed(*c)) {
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
    if (ct.alpha && tp.small && tp.words == 1 && ct.patterns == static_cast<int>(tp.bit_ref.size()))
      compiled_alpha_[t] = ct.alpha;
  }
}

}  // namespace kbc
