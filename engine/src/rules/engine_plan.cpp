// Compiling a rule base into its Plan: gates, stages, own conditions, pass bits.
#include "rules/engine_plan.hpp"

#include "rules/expression_fuse.hpp"

#include <algorithm>

namespace kbc {

using detail::compile_test;
using detail::same_test;
using detail::Test;

namespace {

void cheap_first(std::vector<Test>& tests) {
  std::stable_sort(tests.begin(), tests.end(), [](const Test& a, const Test& b) { return a.cost() < b.cost(); });
}

}  // namespace

// Each run of set_slot actions, as one program (Step::program); the values of a run are consecutive in rp.values,
// as each of its actions has one.
void Engine::Plan::plan_programs(const Rule& r, RulePlan& rp) {
  const auto plain = [&](std::size_t i) { return rp.steps[i].kind == ActionKind::set_slot; };
  std::size_t value = 0;
  for (std::size_t i = 0; i < rp.steps.size();) {
    if (!plain(i)) {
      value += rp.steps[i].kind == ActionKind::assert_fact ? r.actions[i].slot_values.size() : 1;
      ++i;
      continue;
    }
    std::size_t end = i;
    std::vector<std::pair<int, int>> targets;
    while (end < rp.steps.size() && plain(end)) {
      targets.emplace_back(rp.steps[end].pattern, rp.steps[end].slot);
      ++end;
    }
    const std::vector<const Expression*> values(rp.values.begin() + value, rp.values.begin() + value + (end - i));
    Expression program;
    program.fused = detail::chain_stores(values, targets);
    if (!program.fused.empty()) {
      rp.steps[i].program = static_cast<int>(rp.programs.size());
      rp.steps[i].length = static_cast<int>(end - i);
      rp.programs.push_back(std::move(program));
    }
    value += end - i;
    i = end;
  }
}

Engine::Plan::Plan(const RuleBase& base) {
  rules.resize(base.rules.size());
  templates.resize(base.templates.size());
  alpha_by_parameter.resize(base.parameters.size());
  conditions_by_parameter.resize(base.parameters.size());
  gates_by_parameter.resize(base.parameters.size());
  rules_by_parameter.resize(base.parameters.size());
  for (std::size_t r = 0; r < base.rules.size(); ++r)
    if (!base.rules[r].is_goal_rule())
      for (int param : base.rules[r].parameters_read) rules_by_parameter[param].push_back(static_cast<int>(r));

  // Conditions, sorted into gates, stages, own conditions and joins.
  for (std::size_t ri = 0; ri < base.rules.size(); ++ri) {
    const Rule& r = base.rules[ri];
    RulePlan& rp = rules[ri];
    const int n = static_cast<int>(r.patterns.size());
    const bool forward = !r.is_goal_rule();
    rp.stage.resize(std::max(n, 1));
    rp.beta.resize(std::max(n, 1));
    rp.ref.assign(n, -1);
    rp.patterns = n;
    rp.salience = r.salience;
    rp.group = r.group;
    for (const Action& action : r.actions) {
      Step step;
      step.kind = action.kind;
      if (action.kind == ActionKind::set_slot) {
        step.pattern = static_cast<std::uint8_t>(action.pattern);
        step.slot = action.slot;
      }
      rp.steps.push_back(step);
      if (action.kind == ActionKind::assert_fact)
        for (const auto& sv : action.slot_values) rp.values.push_back(&sv.second);
      else rp.values.push_back(&action.value);
    }
    if (forward)
      for (int p = 0; p < n; ++p) {
        TemplatePlan& tp = templates[r.patterns[p].template_index];
        rp.ref[p] = static_cast<int>(tp.refs.size());
        tp.refs.push_back({static_cast<int>(ri), p, -1, {}});
      }
    for (const Condition& c : r.conditions) {
      const Test t = compile_test(c.test);
      const std::uint32_t used = c.test.patterns_used;
      rp.stage[std::max(0, c.test.last_pattern())].push_back(t);
      if (used == 0) {
        rp.gate.push_back(t);
        for (int q : c.test.parameters_used) rp.gate_parameters.push_back(q);
        continue;
      }
      if (!forward) continue;
      if (const int p = c.test.sole_pattern(); p >= 0) {
        TemplatePlan& tp = templates[r.patterns[p].template_index];
        int id = 0;
        while (id < static_cast<int>(tp.alpha.size()) && !same_test(tp.alpha[id], t)) ++id;
        std::uint32_t reads = 0;
        for (const Instruction& in : c.test.code)
          if (in.op == OpCode::slot) reads |= 1u << in.index;
        if (id == static_cast<int>(tp.alpha.size())) {
          tp.alpha.push_back(t);
          for (int q : c.test.parameters_used)
            conditions_by_parameter[q].emplace_back(r.patterns[p].template_index, id);
        }
        Ref& ref = tp.refs[rp.ref[p]];
        ref.reads |= reads;
        if (std::find(ref.alpha.begin(), ref.alpha.end(), id) == ref.alpha.end()) ref.alpha.push_back(id);
        for (int q : c.test.parameters_used) {
          auto& list = alpha_by_parameter[q];
          const std::pair<int, int> key{r.patterns[p].template_index, rp.ref[p]};
          if (std::find(list.begin(), list.end(), key) == list.end()) list.push_back(key);
        }
        continue;
      }
      rp.beta[c.test.last_pattern()].push_back(t);
    }
    for (auto& s : rp.stage) cheap_first(s);
    for (auto& s : rp.beta) cheap_first(s);
    std::sort(rp.gate_parameters.begin(), rp.gate_parameters.end());
    rp.gate_parameters.erase(std::unique(rp.gate_parameters.begin(), rp.gate_parameters.end()),
                             rp.gate_parameters.end());
    for (int q : rp.gate_parameters) gates_by_parameter[q].push_back(static_cast<int>(ri));
  }

  // Per template: its own conditions numbered, and pass bits.
  std::vector<std::vector<int>> renumbered(templates.size());
  for (std::size_t ti = 0; ti < templates.size(); ++ti) {
    TemplatePlan& tp = templates[ti];
    // Number the own conditions cheapest first, so that a reference's ascending ids are cheapest first.
    std::vector<int> order(tp.alpha.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return tp.alpha[a].cost() < tp.alpha[b].cost(); });
    std::vector<int>& id_of = renumbered[ti];
    id_of.assign(order.size(), 0);
    std::vector<Test> sorted;
    for (std::size_t i = 0; i < order.size(); ++i) {
      id_of[order[i]] = static_cast<int>(i);
      sorted.push_back(std::move(tp.alpha[order[i]]));
    }
    tp.alpha = std::move(sorted);
    for (Ref& ref : tp.refs) {
      for (int& id : ref.alpha) id = id_of[id];
      std::sort(ref.alpha.begin(), ref.alpha.end());
    }
    tp.slot_readers.assign(base.templates[ti].slots.size(), 0);
    for (std::size_t id = 0; id < tp.alpha.size() && id < 64; ++id)
      for (const Instruction& in : tp.alpha[id].code->code)
        if (in.op == OpCode::slot) tp.slot_readers[in.index] |= std::uint64_t{1} << id;
    tp.ref_conds_begin.push_back(0);
    for (std::size_t i = 0; i < tp.refs.size(); ++i) {
      Ref& ref = tp.refs[i];
      if (!ref.alpha.empty()) {
        ref.bit = static_cast<int>(tp.bit_ref.size());
        tp.bit_ref.push_back(static_cast<int>(i));
      } else {
        tp.open.push_back(static_cast<int>(i));
      }
      tp.ref_rule.push_back(ref.rule);
      tp.ref_bit.push_back(ref.bit);
      tp.ref_reads.push_back(ref.reads);
      tp.ref_conds.insert(tp.ref_conds.end(), ref.alpha.begin(), ref.alpha.end());
      tp.ref_conds_begin.push_back(static_cast<int>(tp.ref_conds.size()));
    }
    tp.words = static_cast<int>((tp.bit_ref.size() + 63) / 64);
  }
  for (auto& list : conditions_by_parameter)
    for (auto& [t, id] : list) id = renumbered[t][id];
  for (std::size_t ri = 0; ri < base.rules.size(); ++ri) {
    RulePlan& rp = rules[ri];
    const Rule& r = base.rules[ri];
    const int n = static_cast<int>(r.patterns.size());
    for (int p = 0; p < n; ++p) {
      rp.templates.push_back(r.patterns[p].template_index);
      rp.bits.push_back(rp.ref[p] >= 0 ? templates[r.patterns[p].template_index].refs[rp.ref[p]].bit : -1);
    }
    plan_programs(r, rp);
  }
  plan_direct_groups(base);
}

}  // namespace kbc
