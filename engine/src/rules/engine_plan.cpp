// Compiling a rule base into its Plan: gates, stages, own conditions, joins, pass bits, range indexes.
#include "rules/engine_plan.hpp"

#include "rules/expression_fuse.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace kbc {

using detail::compile_test;
using detail::same_test;
using detail::Term;
using detail::Test;

namespace {

void cheap_first(std::vector<Test>& tests) {
  std::stable_sort(tests.begin(), tests.end(), [](const Test& a, const Test& b) { return a.cost() < b.cost(); });
}

// A band of one slot: lo < x (or <=), x < hi (or <=); a missing side is unbounded.
struct Band {
  bool has_lo = false, has_hi = false, lo_closed = false, hi_closed = false, empty = false;
  double lo = 0, hi = 0;
  void above(double v, bool closed) {
    if (std::isnan(v)) {
      empty = true;
      return;
    }
    if (!has_lo || v > lo || (v == lo && !closed)) {
      lo = v;
      lo_closed = closed;
      has_lo = true;
    }
  }
  void below(double v, bool closed) {
    if (std::isnan(v)) {
      empty = true;
      return;
    }
    if (!has_hi || v < hi || (v == hi && !closed)) {
      hi = v;
      hi_closed = closed;
      has_hi = true;
    }
  }
  bool never() const { return empty || (has_lo && has_hi && (lo > hi || (lo == hi && !(lo_closed && hi_closed)))); }
};

// The band a compare test puts on one slot of its pattern, if it is `slot op constant` (either way
// round) with op one of < <= > >= ==, or abs(slot) < constant (or <=).
bool band_of(const Test& t, int& slot, Band& band) {
  if (t.kind != Test::compare || t.op == OpCode::not_equal || !t.lhs.single() || !t.rhs.single()) return false;
  const Term* s = nullptr;
  const Term* c = nullptr;
  OpCode op = t.op;
  if (t.lhs.a.kind == Term::slot && t.rhs.a.kind == Term::constant) {
    s = &t.lhs.a;
    c = &t.rhs.a;
  } else if (t.rhs.a.kind == Term::slot && t.lhs.a.kind == Term::constant) {
    s = &t.rhs.a;
    c = &t.lhs.a;
    switch (op) {  // c op x  ==  x op' c
      case OpCode::less: op = OpCode::greater; break;
      case OpCode::less_equal: op = OpCode::greater_equal; break;
      case OpCode::greater: op = OpCode::less; break;
      case OpCode::greater_equal: op = OpCode::less_equal; break;
      default: break;
    }
  } else {
    return false;
  }
  if (s->negate) return false;
  const double v = c->value;
  slot = s->index;
  if (s->abs) {
    if (op != OpCode::less && op != OpCode::less_equal) return false;
    const bool closed = op == OpCode::less_equal;
    band.above(-v, closed);
    band.below(v, closed);
    return true;
  }
  switch (op) {
    case OpCode::less: band.below(v, false); break;
    case OpCode::less_equal: band.below(v, true); break;
    case OpCode::greater: band.above(v, false); break;
    case OpCode::greater_equal: band.above(v, true); break;
    case OpCode::equal:
      band.above(v, true);
      band.below(v, true);
      break;
    default: return false;
  }
  return true;
}

constexpr std::size_t max_range_entries = std::size_t{1} << 22;  // memory guard for pathological bands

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
  std::vector<std::vector<Band>> bands(base.rules.size());
  std::vector<std::vector<std::map<int, Band>>> ref_bands(base.rules.size());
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
    ref_bands[ri].resize(n);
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
        int slot = 0;
        Band band;
        if (band_of(t, slot, band)) {
          Band& b = ref_bands[ri][p][slot];
          if (band.has_lo) b.above(band.lo, band.lo_closed);
          if (band.has_hi) b.below(band.hi, band.hi_closed);
          b.empty = b.empty || band.empty;
        }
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

  // Per template: pass bits, and the range indexes over the constant bands.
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

    // The key slot of a reference: of the slots its bands bound, the one whose bands (over all the
    // template's references) have the most distinct endpoints, i.e. the one that tells most apart.
    std::map<int, std::vector<double>> endpoints;
    for (const Ref& ref : tp.refs)
      for (const auto& [slot, band] : ref_bands[ref.rule][ref.position]) {
        if (band.has_lo) endpoints[slot].push_back(band.lo);
        if (band.has_hi) endpoints[slot].push_back(band.hi);
      }
    for (auto& [slot, ends] : endpoints) {
      std::sort(ends.begin(), ends.end());
      ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    }
    std::map<int, std::vector<int>> keyed;  // slot -> references keyed on it
    for (std::size_t i = 0; i < tp.refs.size(); ++i) {
      const Ref& ref = tp.refs[i];
      if (ref.bit < 0) continue;
      const auto& mine = ref_bands[ref.rule][ref.position];
      int key = -1;
      bool never = false;
      for (const auto& [slot, band] : mine) {
        if (band.never()) never = true;
        if (key < 0 || endpoints[slot].size() > endpoints[key].size()) key = slot;
      }
      if (never) continue;  // its own conditions cannot all hold: in no candidate list at all
      if (key < 0) tp.unindexed.push_back(static_cast<int>(i));
      else keyed[key].push_back(static_cast<int>(i));
    }
    for (auto& [slot, list] : keyed) {
      Range range;
      range.slot = slot;
      for (int i : list) {
        const Band& b = ref_bands[tp.refs[i].rule][tp.refs[i].position].at(slot);
        if (b.has_lo) range.ends.push_back(b.lo);
        if (b.has_hi) range.ends.push_back(b.hi);
      }
      std::sort(range.ends.begin(), range.ends.end());
      range.ends.erase(std::unique(range.ends.begin(), range.ends.end()), range.ends.end());
      const int m = static_cast<int>(range.ends.size());
      const int cells = 2 * m + 1;
      auto point = [&](double v) {
        return static_cast<int>(std::lower_bound(range.ends.begin(), range.ends.end(), v) - range.ends.begin());
      };
      std::vector<std::pair<int, int>> spans;  // cells [first, last] per reference
      std::size_t entries = 0;
      for (int i : list) {
        const Band& b = ref_bands[tp.refs[i].rule][tp.refs[i].position].at(slot);
        const int first = !b.has_lo ? 0 : 2 * point(b.lo) + (b.lo_closed ? 1 : 2);
        const int last = !b.has_hi ? cells - 1 : 2 * point(b.hi) + (b.hi_closed ? 1 : 0);
        spans.emplace_back(first, last);
        if (last >= first) entries += static_cast<std::size_t>(last - first + 1);
      }
      if (entries > max_range_entries) {  // too many overlapping bands: test them all instead
        tp.unindexed.insert(tp.unindexed.end(), list.begin(), list.end());
        continue;
      }
      std::vector<int> count(cells + 1, 0);
      for (const auto& [first, last] : spans)
        for (int c = first; c <= last; ++c) ++count[c + 1];
      range.offsets.assign(cells + 1, 0);
      for (int c = 0; c < cells; ++c) range.offsets[c + 1] = range.offsets[c] + count[c + 1];
      range.refs.assign(range.offsets[cells], 0);
      std::vector<int> fill(range.offsets.begin(), range.offsets.end() - 1);
      for (std::size_t k = 0; k < list.size(); ++k)
        for (int c = spans[k].first; c <= spans[k].second; ++c) range.refs[fill[c]++] = list[k];
      tp.ranges.push_back(std::move(range));
    }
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
  for (std::size_t r = 0; r < base.rules.size(); ++r)  // each rule's patterns without own conditions
    for (std::size_t p = 0; p < base.rules[r].patterns.size(); ++p) {
      const int t = base.rules[r].patterns[p].template_index;
      const int ref = rules[r].ref[p];
      if (ref >= 0 && templates[t].refs[ref].bit < 0) rules[r].open.push_back({t, ref});
    }
  plan_direct_groups(base);
}

}  // namespace kbc
