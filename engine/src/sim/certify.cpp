// Certification of a loaded rule base (see certify.hpp).
#include "kbc/sim/certify.hpp"

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "kbc/rules/engine.hpp"

namespace kbc::sim {

namespace {

std::string at(const SourceLocation& w) {
  return w.file + (w.line > 0 ? ":" + std::to_string(w.line) + ":" + std::to_string(w.column) : std::string());
}

// Section IV's premises, where the rule base names the paper's parameters.
void premises(const RuleBase& rules, std::ostream& out, Certificate& c) {
  const auto values = rules.default_parameters();
  auto value = [&](const char* name) -> std::optional<double> {
    if (auto p = rules.find_parameter(name)) return values[*p].value;
    return std::nullopt;
  };
  auto premise = [&](bool holds, const std::string& what, const std::string& how) {
    if (holds) {
      ++c.certified;
      out << rules.source_file << ": certified: " << what << " (" << how << ")\n";
    } else {
      ++c.warnings;
      out << rules.source_file << ": warning: " << what << " is not guaranteed (" << how << ")\n";
    }
  };
  if (auto K = rules.find_parameter("K")) {
    const auto& p = rules.parameters[*K];
    premise(p.low >= 0 && p.low_open && p.high <= 1 && p.high_open, "K in (0, 1) for every value it may take",
            "its declared range is " + p.range_text());
  }
  if (auto eps = rules.find_parameter("eps")) {
    const auto& p = rules.parameters[*eps];
    premise(p.low >= 0 && (p.low > 0 || p.low_open), "eps > 0 for every value it may take",
            "its declared range is " + p.range_text());
  }
  if (value("a0") && value("b0")) {
    bool required = false;
    for (const auto& r : rules.requirements)
      if (r.check.source.find("a0 < 0") != std::string::npos && r.check.source.find("0 < b0") != std::string::npos)
        required = true;
    premise(required && *value("a0") < 0 && *value("b0") > 0, "a0 < 0 < b0 for every configuration",
            required ? "a requirement checks it wherever a scenario sets them" : "no requirement checks it");
  }
}

// Fires each state's first activation on a random search node and checks the direction of c.
void directions(const RuleBase& base, const std::shared_ptr<const RuleBase>& rules, std::ostream& out, Certificate& c) {
  const Binding* answer = base.find_binding("answer");
  const Binding* augment = base.find_binding("augment");
  const Binding* error = base.find_binding("error");
  if (!answer || !augment || !error) return;
  auto tpl = base.find_template(answer->value);
  if (!tpl) return;
  const Template& node = base.templates[*tpl];
  auto c_slot = node.slot(augment->value), e_slot = node.slot(error->value);
  const Binding* best = base.find_binding("best");
  // Plain indices (-1: none) rather than optionals: GCC 12 at -O3 warns about optionals read in loops.
  const int best_slot = best && node.slot(best->value) ? *node.slot(best->value) : -1;
  const int best_e_slot = node.slot("best_e") ? *node.slot("best_e") : -1;
  const int a_slot = node.slot("a") ? *node.slot("a") : -1, b_slot = node.slot("b") ? *node.slot("b") : -1;
  if (!c_slot || !e_slot) return;
  const auto values = base.default_parameters();
  auto param = [&](const char* name, double fallback) {
    auto p = base.find_parameter(name);
    return p ? values[*p].value : fallback;
  };
  const double a0 = param("a0", -1), b0 = param("b0", 1), eps = param("eps", 1e-3);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::map<int, std::pair<int, int>> moved;  // rule -> (toward, away)
  std::map<int, std::string> example;
  for (int trial = 0; trial < 4000; ++trial) {
    Engine engine(rules);
    for (const auto& f : base.functions) engine.bind_function(f.name, [](const double*, int) { return 0.0; });
    for (std::size_t t = 0; t < base.templates.size(); ++t) (void)engine.assert_fact(static_cast<int>(t));
    const FactId n = engine.memory().facts_of(*tpl).front();
    // A node in the middle of a search: a < c < b inside [a0, b0], an error of either sign beyond eps.
    double a = a0 + (b0 - a0) * unit(rng) * 0.5, b = b0 - (b0 - a0) * unit(rng) * 0.5;
    if (a > b) std::swap(a, b);
    const double cv = a + (b - a) * (0.05 + 0.9 * unit(rng));
    const double ev = (unit(rng) < 0.5 ? -1 : 1) * eps * (1.5 + 100 * unit(rng));
    for (std::size_t s = 0; s < node.slots.size(); ++s) {
      const std::string& name = node.slots[s];
      if (name == "done" || name == "learned" || name == "iter" || name == "turns" || name == "back" || name == "asked")
        engine.set_slot(n, static_cast<int>(s), 0);
    }
    if (a_slot >= 0) engine.set_slot(n, a_slot, a);
    if (b_slot >= 0) engine.set_slot(n, b_slot, b);
    engine.set_slot(n, *c_slot, cv);
    engine.set_slot(n, *e_slot, ev);
    if (best_slot >= 0) engine.set_slot(n, best_slot, cv);
    if (best_e_slot >= 0) engine.set_slot(n, best_e_slot, ev);
    engine.set_max_firings_per_run(1);
    engine.set_tracing(true);
    engine.run();
    if (engine.trace().firings().empty()) continue;
    const Firing& f = engine.trace().firings()[0];
    const double after = engine.slot(n, *c_slot);
    if (after == cv) continue;  // did not move c

    const bool toward = (ev < 0 && after > cv) || (ev > 0 && after < cv);
    auto& m = moved[f.rule];
    if (toward) ++m.first;
    else ++m.second;
    if (!toward && !example.count(f.rule)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "with e = %.4g it moved c from %.4g to %.4g", ev, cv, after);
      example[f.rule] = buf;
    }
  }
  for (const auto& [rule, counts] : moved) {
    const Rule& r = base.rules[rule];
    if (counts.second == 0) {
      ++c.certified;
      out << base.source_file << ": certified: rule '" << r.name << "' moves " << augment->value
          << " toward the side the sign of " << error->value << " demands (" << counts.first
          << " random search nodes)\n";
    } else {
      ++c.failures;
      out << at(r.where) << ": error: rule '" << r.name << "' moves " << augment->value
          << " away from the side the sign of " << error->value << " demands on " << counts.second << " of "
          << counts.first + counts.second << " random search nodes: " << example[rule] << "\n";
    }
  }
}

// A rule that writes slots of a fact it matches, while none of its conditions reads any of them,
// makes its own instantiation new again each time and fires until the firing cap.
void retriggers(const RuleBase& rules, std::ostream& out, Certificate& c) {
  for (const Rule& r : rules.rules) {
    if (r.is_goal_rule()) continue;
    std::set<std::pair<int, int>> written;
    std::set<int> parameters_written;
    for (const Action& a : r.actions) {
      if (a.kind == ActionKind::set_slot) written.insert({a.pattern, a.slot});
      if (a.kind == ActionKind::set_parameter) parameters_written.insert(a.parameter);
    }
    if (written.empty()) continue;
    bool guarded = false;  // a condition reads something the rule changes, so it can stop holding
    for (const Condition& cond : r.conditions)
      for (const Instruction& in : cond.test.code)
        if ((in.op == OpCode::slot && written.count({in.count, in.index})) ||
            (in.op == OpCode::parameter && parameters_written.count(in.index)))
          guarded = true;
    if (guarded) continue;
    ++c.warnings;
    std::string slots;
    for (const auto& [p, s] : written)
      slots += (slots.empty() ? "" : ", ") + r.patterns[p].variable + "." +
               rules.templates[r.patterns[p].template_index].slots[s];
    out << at(r.where) << ": warning: rule '" << r.name << "' can re-trigger itself without bound: it changes " << slots
        << ", which it matches, and none of its conditions reads what it changes\n";
  }
}

}  // namespace

Certificate certify(const RuleBase& rules, std::ostream& out) {
  Certificate c;
  premises(rules, out, c);
  // Direction checks need a shared_ptr for the engine: the caller's object outlives this call.
  directions(rules, std::shared_ptr<const RuleBase>(&rules, [](const RuleBase*) {}), out, c);
  retriggers(rules, out, c);
  return c;
}

}  // namespace kbc::sim
