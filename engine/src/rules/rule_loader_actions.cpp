// A rule's `then`: set, assert, retract, call, prove and halt, with their checks (no use of a
// pattern after it is retracted, no retraction twice).
#include "rules/rule_loader.hpp"

#include <algorithm>

namespace kbc::rule_loading {

namespace {
// The variables a rule's `match` binds, for a "did you mean" on a retract.
std::vector<std::string> pattern_variables(const Rule& r) {
  std::vector<std::string> names;
  for (const auto& p : r.patterns) names.push_back(p.variable);
  return names;
}
}  // namespace

void Loader::actions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved) {
  if (r.stage_conditions.empty()) r.stage_conditions.assign(std::max<std::size_t>(r.patterns.size(), 1), {});
  if (!node.IsSequence() || node.size() == 0) {
    in_.error(node, what + " then must be a non-empty list of actions, got " +
                        (node.IsSequence() ? std::string("an empty list") : yaml::describe(node)));
    return;
  }
  RuleScope scope(out_, &r.patterns, true, &unresolved);
  std::vector<bool> retracted(r.patterns.size(), false);
  auto uses_retracted = [&](const Expression& e, const YAML::Node& at) {
    for (std::size_t p = 0; p < retracted.size(); ++p)
      if (retracted[p] && (e.patterns_used & (1u << p)))
        in_.error(at, what + ": '" + r.patterns[p].variable + "' is used after it was retracted");
  };
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node& item = *it;
    if (item.IsScalar() && item.Scalar() == "halt") {
      Action a;
      a.kind = ActionKind::halt;
      a.where = in_.where(item);
      r.actions.push_back(std::move(a));
      continue;
    }
    if (!item.IsMap() || item.size() != 1) {
      in_.error(item, what +
                          ": an action is one of {set: ...}, {assert: ...}, {retract: var}, {call: expr}, {prove: "
                          "goal(var)} or halt");
      continue;
    }
    const YAML::Node key = item.begin()->first;
    const YAML::Node body = item.begin()->second;
    const std::string kind = key.IsScalar() ? key.Scalar() : std::string();
    if (kind == "set") {
      if (!in_.check_open_map(body, what + " set")) continue;
      cut_open_ = 0;
      for (auto s = body.begin(); s != body.end(); ++s)
        if (!fragment(s->first)) set(s->first, s->second, what, r, scope, uses_retracted);
    } else if (kind == "assert") {
      assert_action(body, what, r, scope, uses_retracted);
    } else if (kind == "retract") {
      auto var = in_.text(body, what + " retract");
      if (!var) continue;
      auto p = std::find_if(r.patterns.begin(), r.patterns.end(), [&](const Pattern& x) { return x.variable == *var; });
      if (p == r.patterns.end()) {
        if (!unresolved.covers(*var))
          in_.error(body, what + ": retract of unknown variable '" + *var + "'" +
                              yaml::did_you_mean(*var, pattern_variables(r)));
        continue;
      }
      Action a;
      a.kind = ActionKind::retract;
      a.pattern = static_cast<int>(p - r.patterns.begin());
      a.where = in_.where(body);
      if (retracted[a.pattern]) in_.error(body, what + ": '" + *var + "' is retracted twice");
      retracted[a.pattern] = true;
      r.actions.push_back(std::move(a));
    } else if (kind == "call") {
      auto e = expression(body, scope, what + " call");
      if (!e) continue;
      uses_retracted(*e, body);
      Action a;
      a.kind = ActionKind::call;
      a.value = std::move(*e);
      a.where = in_.where(body);
      r.actions.push_back(std::move(a));
    } else if (kind == "prove") {
      if (auto call = goal_call(body, what + " prove", r)) {
        Action a;
        a.kind = ActionKind::prove;
        a.goal = std::move(*call);
        a.where = in_.where(body);
        for (int p : a.goal.argument_patterns)
          if (retracted[p]) in_.error(body, what + ": '" + r.patterns[p].variable + "' is used after it was retracted");
        r.actions.push_back(std::move(a));
      }
    } else if (kind == "halt") {
      Action a;
      a.kind = ActionKind::halt;
      a.where = in_.where(key);
      r.actions.push_back(std::move(a));
    } else {
      in_.error(key, what + ": unknown action '" + kind + "'" +
                         yaml::did_you_mean(kind, {"set", "assert", "retract", "call", "halt", "prove"}));
    }
  }
}

void Loader::set(const YAML::Node& target, const YAML::Node& value, const std::string& what, Rule& r,
                 const RuleScope& scope, const UsesRetracted& uses_retracted) {
  const std::string& name = target.Scalar();
  auto e = expression(value, scope, what + " set " + name);
  Action a;
  a.where = in_.where(target);
  const auto dot = name.find('.');
  if (dot != std::string::npos) {
    std::string why;
    auto ref = scope.slot(name.substr(0, dot), name.substr(dot + 1), why);
    if (!ref) {
      if (!why.empty()) in_.error(target, what + ": cannot set '" + name + "': " + why);
      return;
    }
    a.kind = ActionKind::set_slot;
    a.pattern = ref->pattern;
    a.slot = ref->slot;
    Expression target_expr;
    target_expr.patterns_used = 1u << ref->pattern;
    uses_retracted(target_expr, target);
  } else if (auto p = out_.find_parameter(name)) {
    a.kind = ActionKind::set_parameter;
    a.parameter = *p;
  } else {
    in_.error(target, what + ": cannot set '" + name + "': not a slot (var.slot) or a parameter" +
                          yaml::did_you_mean(name, scope.names()));
    return;
  }
  if (!e) return;
  uses_retracted(*e, value);
  a.value = std::move(*e);
  r.actions.push_back(std::move(a));
}

void Loader::assert_action(const YAML::Node& body, const std::string& what, Rule& r, const RuleScope& scope,
                           const UsesRetracted& uses_retracted) {
  if (!body.IsMap() || body.size() != 1) {
    in_.error(body, what + ": assert takes {template: {slot: value, ...}}");
    return;
  }
  const YAML::Node tkey = body.begin()->first;
  auto t = out_.find_template(tkey.Scalar());
  if (!t) {
    in_.error(tkey, what + ": assert of unknown template '" + tkey.Scalar() + "'" +
                        yaml::did_you_mean(tkey.Scalar(), yaml::names_of(out_.templates)));
    return;
  }
  Action a;
  a.kind = ActionKind::assert_fact;
  a.template_index = *t;
  a.where = in_.where(tkey);
  const YAML::Node slots = body.begin()->second;
  if (!slots.IsNull()) {
    if (!in_.check_open_map(slots, what + " assert " + tkey.Scalar())) return;
    cut_open_ = 0;
    for (auto s = slots.begin(); s != slots.end(); ++s) {
      if (fragment(s->first)) continue;
      auto slot = out_.templates[*t].slot(s->first.Scalar());
      if (!slot) {
        in_.error(s->first, what + ": template '" + tkey.Scalar() + "' has no slot '" + s->first.Scalar() + "'" +
                                yaml::did_you_mean(s->first.Scalar(), out_.templates[*t].slots));
        continue;
      }
      auto e = expression(s->second, scope, what + " assert " + tkey.Scalar() + "." + s->first.Scalar());
      if (!e) continue;
      uses_retracted(*e, s->second);
      a.slot_values.emplace_back(*slot, std::move(*e));
    }
  }
  r.actions.push_back(std::move(a));
}

}  // namespace kbc::rule_loading
