// Explanations of one sample from the engine's firing trace (see explain.hpp).
#include "kbc/sim/explain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

namespace kbc::sim {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fact_name(const RuleBase& rules, const WorkingMemory& memory, FactId f) {
  return rules.templates[memory.template_of(f)].name + "#" + std::to_string(f);
}

// The values a firing's facts had before it, by fact.
struct Snapshot {
  std::map<FactId, std::vector<double>> before, after;
};
Snapshot snapshot(const Trace& trace, const Firing& f, const WorkingMemory& memory) {
  Snapshot s;
  std::size_t at = f.values;
  for (int i = 0; i < f.fact_count; ++i) {
    const int n = memory.slot_count(f.facts[i]);
    const double* v = trace.values().data() + at;
    s.before[f.facts[i]].assign(v, v + n);
    s.after[f.facts[i]].assign(v + n, v + 2 * n);
    at += 2 * static_cast<std::size_t>(n);
  }
  return s;
}

// Names and values an expression reads, in the order it reads them.
std::string values_read(const Expression& e, const Rule& rule, const RuleBase& rules,
                        const std::vector<const double*>& facts, const std::vector<double>& parameters) {
  std::string out;
  std::vector<std::string> seen;
  for (const Instruction& in : e.code) {
    std::string name;
    double value = 0;
    if (in.op == OpCode::slot) {
      const Pattern& p = rule.patterns[in.count];
      name = p.variable + "." + rules.templates[p.template_index].slots[in.index];
      value = facts[in.count][in.index];
    } else if (in.op == OpCode::parameter) {
      name = rules.parameters[in.index].name;
      value = parameters[in.index];
    } else {
      continue;
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
    seen.push_back(name);
    out += (out.empty() ? "" : ", ") + name + " = " + num(value);
  }
  return out;
}

bool on_axis(const RuleBase& rules, const WorkingMemory& memory, FactId f, int axis) {
  const Template& t = rules.templates[memory.template_of(f)];
  auto slot = t.slot("axis");
  return !slot || memory.slots(f)[*slot] == axis;
}

void print_firings(std::ostream& out, const Controller& controller, int axis) {
  const Engine& engine = controller.engine();
  const RuleBase& rules = engine.rules();
  const Trace& trace = engine.trace();
  const WorkingMemory& memory = engine.memory();
  int shown = 0;
  for (std::size_t i = 0; i < trace.firings().size(); ++i) {
    const Firing& f = trace.firings()[i];
    bool relevant = false;
    for (int j = 0; j < f.fact_count; ++j) relevant = relevant || on_axis(rules, memory, f.facts[j], axis);
    if (!relevant) continue;
    const Rule& rule = rules.rules[f.rule];
    const Snapshot s = snapshot(trace, f, memory);
    out << "  " << ++shown << ". " << rule.name << "  [group " << rules.groups[rule.group] << ", salience "
        << rule.salience << "]  ";
    for (int j = 0; j < f.fact_count; ++j)
      out << (j ? ", " : "") << rule.patterns[j].variable << " = " << fact_name(rules, memory, f.facts[j]);
    out << "\n";
    std::vector<const double*> before;
    for (int j = 0; j < f.fact_count; ++j) before.push_back(s.before.at(f.facts[j]).data());
    for (const Condition& c : rule.conditions)
      out << "       because " << c.test.source << "  ("
          << values_read(c.test, rule, rules, before, engine.parameters()) << ")\n";
    for (const ProofStep& p : trace.proofs()) {
      if (p.firing != static_cast<int>(i)) continue;
      out << "       " << std::string(2 * static_cast<std::size_t>(p.depth), ' ') << "goal " << rules.goals[p.goal].name
          << "(";
      for (int a = 0; a < p.argument_count; ++a) out << (a ? ", " : "") << fact_name(rules, memory, p.arguments[a]);
      out << ") " << to_string(p.outcome);
      if (p.rule >= 0) out << " by " << rules.rules[p.rule].name;
      out << "\n";
    }
    std::string changed;
    for (int j = 0; j < f.fact_count; ++j) {
      const auto& b = s.before.at(f.facts[j]);
      const auto& a = s.after.at(f.facts[j]);
      const Template& t = rules.templates[memory.template_of(f.facts[j])];
      for (std::size_t k = 0; k < b.size(); ++k)
        if (!(b[k] == a[k]) && !(std::isnan(b[k]) && std::isnan(a[k])))
          changed += (changed.empty() ? "" : ", ") + rule.patterns[j].variable + "." + t.slots[k] + " " + num(b[k]) +
                     " -> " + num(a[k]);
    }
    out << "       changed: " << (changed.empty() ? "nothing" : changed) << "\n";
  }
  if (shown == 0) out << "  (none: no rule fired for this axis)\n";
}

// Why `rule` did not fire: its conditions at each point of the sample (before each firing, and at
// the end), for each tuple of facts on the axis; a fact's value at a point is the one the trace
// recorded before the next firing that matched it, else its final value.
void print_why_not(std::ostream& out, const Controller& controller, int rule_index, int axis) {
  const Engine& engine = controller.engine();
  const RuleBase& rules = engine.rules();
  const Trace& trace = engine.trace();
  const WorkingMemory& memory = engine.memory();
  const Rule& rule = rules.rules[rule_index];
  const std::size_t points = trace.firings().size() + 1;
  std::vector<Snapshot> snaps;
  for (const auto& f : trace.firings()) snaps.push_back(snapshot(trace, f, memory));
  auto value_at = [&](FactId fact, std::size_t point) -> const double* {
    for (std::size_t j = point; j < snaps.size(); ++j) {
      auto it = snaps[j].before.find(fact);
      if (it != snaps[j].before.end()) return it->second.data();
    }
    return memory.slots(fact);
  };
  const int n = static_cast<int>(rule.patterns.size());
  std::vector<FactId> tuple(n);
  int tuples = 0;
  std::function<void(int)> each = [&](int position) {
    if (position == n) {
      ++tuples;
      out << "  with ";
      for (int j = 0; j < n; ++j)
        out << (j ? ", " : "") << rule.patterns[j].variable << " = " << fact_name(rules, memory, tuple[j]);
      out << ":\n";
      std::string last;
      std::size_t from = 0;
      // Point p < points - 1 is "before firing p + 1"; the last point is the end of the sample.
      auto flush = [&](std::size_t to) {
        if (last.empty()) return;
        const bool ends = to + 1 == points;
        const std::size_t last_firing_point = ends ? to - (to > from ? 1 : 0) : to;
        std::string when;
        if (!(ends && from == to))
          when = from == last_firing_point
                     ? "before firing " + std::to_string(from + 1)
                     : "before firings " + std::to_string(from + 1) + "-" + std::to_string(last_firing_point + 1);
        if (ends) when += when.empty() ? "at the end" : " and at the end";
        out << "    " << when << ": " << last << "\n";
      };
      for (std::size_t point = 0; point < points; ++point) {
        std::vector<const double*> facts;
        for (FactId f : tuple) facts.push_back(value_at(f, point));
        EvalContext context;
        context.facts = facts.data();
        context.parameters = engine.parameters().data();
        std::string reason;
        for (std::size_t c = 0; c < rule.conditions.size() && reason.empty(); ++c) {
          const double v = evaluate(rule.conditions[c].test, context);
          if (!(v != 0.0) || std::isnan(v))
            reason = "condition " + std::to_string(c + 1) + " '" + rule.conditions[c].test.source + "' fails (" +
                     values_read(rule.conditions[c].test, rule, rules, facts, engine.parameters()) + ")";
        }
        if (reason.empty()) {
          if (point + 1 < points && trace.firings()[point].rule != rule_index)
            reason = "all conditions hold; '" + rules.rules[trace.firings()[point].rule].name +
                     "' fired first (higher salience, more recent facts, or earlier in the file)";
          else if (point + 1 < points) reason = "all conditions hold, and it fired";
          else reason = "all conditions hold; it had already fired on these facts (refraction) or its group had run";
        }
        if (reason != last) {
          flush(point == 0 ? 0 : point - 1);
          last = reason;
          from = point;
        }
      }
      flush(points - 1);
      return;
    }
    for (FactId f : memory.facts_of(rule.patterns[position].template_index)) {
      if (std::find(tuple.begin(), tuple.begin() + position, f) != tuple.begin() + position) continue;
      if (!on_axis(rules, memory, f, axis)) continue;
      tuple[position] = f;
      each(position + 1);
    }
  };
  out << "why not '" << rule.name << "'";
  if (rule.is_goal_rule()) {
    // A goal rule is tried only while its goal is being proved: say how each proof went.
    const std::string goal = rules.goals[rule.concludes].name;
    out << " (it concludes goal '" << goal << "', and is tried only when that goal is proved):\n";
    int proofs = 0;
    for (const ProofStep& p : trace.proofs()) {
      if (p.goal != rule.concludes) continue;
      ++proofs;
      const std::string where = p.firing >= 0 ? "during firing " + std::to_string(p.firing + 1) : "from the host";
      if (p.rule == rule_index) out << "  " << goal << " " << where << ": proved by this rule\n";
      else if (p.rule >= 0)
        out << "  " << goal << " " << where << ": proved first by '" << rules.rules[p.rule].name << "' (salience "
            << rules.rules[p.rule].salience << " against this rule's " << rule.salience
            << "; rules for a goal are tried by salience, then file order), so this rule was not needed\n";
      else out << "  " << goal << " " << where << ": " << to_string(p.outcome) << "; this rule's conditions, below\n";
    }
    if (proofs == 0) out << "  nothing asked for goal '" << goal << "' in this sample\n";
    if (proofs > 0 && std::none_of(trace.proofs().begin(), trace.proofs().end(),
                                   [&](const ProofStep& p) { return p.goal == rule.concludes && p.rule < 0; }))
      return;
  } else {
    out << ":\n";
  }
  each(0);
  if (tuples == 0) out << "  no facts of the templates it matches on this axis\n";
}

}  // namespace

void explain_sample(std::ostream& out, const Controller& controller, const ExplainRequest& request,
                    const std::string& axis_name, double desired, double target, double output) {
  const AxisReport& report = controller.report(request.axis);
  out << "sample k = " << request.step << ", axis " << axis_name << ": X(k) = " << num(output)
      << ", Xd(k) = " << num(desired) << ", Xd(k+d) = " << num(target) << "\n";
  if (report.reading_offset != 0.0 && std::isfinite(report.reading_offset))
    out << "reading offset: the predictor's bias gate takes " << num(report.reading_offset)
        << " out of the reading: it predicts and judges X(k) - offset = " << num(output - report.reading_offset)
        << "\n";
  if (request.why_not) {
    const auto rule = controller.engine().rules().find_rule(*request.why_not);
    print_why_not(out, controller, *rule, request.axis);
    return;
  }
  out << "firings, in order:\n";
  print_firings(out, controller, request.axis);
  if (report.passed_through) {
    const std::string why = report.fault != Fault::none ? std::string("fault ") + to_string(report.fault)
                                                        : "the predictor is not trusted yet, or a fault";
    out << "reference: Xr(k) = Xd(k) = " << num(report.reference) << " (passed through: " << why << ")\n";
    return;
  }
  out << "reference: Xr(k) = Xd(k) + c = " << num(desired) << " + " << num(report.augment) << " = "
      << num(report.reference) << "  (" << report.iterations
      << " iterations, predicted error e = " << num(report.predicted_error) << ")\n";
}

}  // namespace kbc::sim
