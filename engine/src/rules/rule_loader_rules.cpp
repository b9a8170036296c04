// A rule's heading and left-hand side: name, group, salience, counter, `match` patterns and `if`
// conditions. Its `then` is read by rule_loader_actions.cpp, its goals by rule_loader_goals.cpp.
#include "rules/rule_loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>

namespace kbc::rule_loading {

void Loader::rules(const YAML::Node& node) {
  if (!node.IsSequence()) {
    in_.error(node, "rules must be a list of rules, got " + yaml::describe(node));
    return;
  }
  if (too_many(node, max_rules, "rules")) return;
  if (node.size() == 0) in_.error(node, "the rule base has no rules");
  int number = 0;
  for (auto it = node.begin(); it != node.end(); ++it) rule(*it, ++number);
}

void Loader::rule(const YAML::Node& node, int number) {
  const std::string nth = "rule #" + std::to_string(number);  // for messages until its name is known
  if (!in_.check_map(node, nth, {"name", "match", "then"},
                     {"group", "salience", "if", "doc", "counter", "concludes", "requires"}) &&
      !node.IsMap())
    return;
  Rule r;
  r.where = in_.where(node);
  if (auto n = yaml::Reader::get(node, "name")) {
    if (!n->IsScalar()) {
      in_.error(*n, nth + " name must be a name, got " + yaml::describe(*n));
    } else if (name_ok(*n, "rule name")) {
      r.name = n->Scalar();
      if (out_.find_rule(r.name)) in_.error(*n, "rule '" + r.name + "' is defined twice");
    }
  }
  const std::string what = r.name.empty() ? nth : "rule '" + r.name + "'";
  if (auto g = yaml::Reader::get(node, "group")) {
    if (auto name = in_.text(*g, what + " group")) {
      auto found = std::find(out_.groups.begin(), out_.groups.end(), *name);
      if (found == out_.groups.end())
        in_.error(*g, what + ": unknown group '" + *name + "'" + yaml::did_you_mean(*name, out_.groups));
      else r.group = static_cast<int>(found - out_.groups.begin());
    }
  }
  if (auto s = yaml::Reader::get(node, "salience")) {
    auto v = in_.integer(*s, what + " salience");
    if (v && std::llabs(*v) > 1000000) in_.error(*s, what + " salience must be between -1000000 and 1000000");
    r.salience = static_cast<int>(v.value_or(0));
  }
  if (auto d = yaml::Reader::get(node, "doc")) r.doc = in_.text(*d, what + " doc").value_or("");
  if (auto c = yaml::Reader::get(node, "counter")) {
    r.counter = in_.text(*c, what + " counter").value_or("");
    if (!is_identifier(r.counter)) in_.error(*c, what + " counter must be a name such as 'timeouts'");
  }
  Unresolved unresolved;
  if (auto m = yaml::Reader::get(node, "match")) patterns(*m, what, r, unresolved);
  else unresolved.all = true;
  if (auto c = yaml::Reader::get(node, "concludes")) concludes(*c, what, r);
  if (auto q = yaml::Reader::get(node, "requires")) {
    if (!q->IsSequence()) in_.error(*q, what + " requires must be a list of goals such as \"valid(n)\"");
    else
      for (auto it = q->begin(); it != q->end(); ++it)
        if (auto call = goal_call(*it, what + " requires", r)) r.requires.push_back(std::move(*call));
  }
  if (auto c = yaml::Reader::get(node, "if")) conditions(*c, what, r, unresolved);
  if (auto t = yaml::Reader::get(node, "then")) actions(*t, what, r, unresolved);
  std::set<int> params;
  for (const auto& c : r.conditions) params.insert(c.test.parameters_used.begin(), c.test.parameters_used.end());
  r.parameters_read.assign(params.begin(), params.end());
  out_.rules.push_back(std::move(r));
}

void Loader::patterns(const YAML::Node& node, const std::string& what, Rule& r, Unresolved& unresolved) {
  if (!in_.check_open_map(node, what + " match (variable: template)")) {
    unresolved.all = true;
    return;
  }
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string variable = it->first.Scalar();
    unresolved.variables.insert(variable);  // until its template resolves, below
    if (!name_ok(it->first, "variable")) continue;
    auto tname = in_.text(it->second, what + " match." + variable);
    if (!tname) continue;
    auto t = out_.find_template(*tname);
    if (!t) {
      if (unusable_templates_.count(*tname)) continue;  // its definition is reported
      std::vector<std::string> names;
      for (const auto& tp : out_.templates) names.push_back(tp.name);
      in_.error(it->second, what + ": unknown template '" + *tname + "'" + yaml::did_you_mean(*tname, names));
      continue;
    }
    unresolved.variables.erase(variable);
    r.patterns.push_back({variable, *t});
  }
  if (node.size() == 0) in_.error(node, what + " must match at least one fact");
  if (r.patterns.size() > static_cast<std::size_t>(max_patterns_per_rule))
    in_.error(node, what + " matches more than " + std::to_string(max_patterns_per_rule) + " facts");
}

void Loader::conditions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved) {
  RuleScope scope(out_, &r.patterns, false, &unresolved);
  auto one = [&](const YAML::Node& c) {
    if (auto e = expression(c, scope, what + " condition")) r.conditions.push_back({std::move(*e), in_.where(c)});
  };
  cut_open_ = 0;
  if (node.IsSequence()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      if (!fragment(*it)) one(*it);
  } else {
    one(node);
  }
  r.stage_conditions.assign(std::max<std::size_t>(r.patterns.size(), 1), {});
  for (std::size_t i = 0; i < r.conditions.size(); ++i)
    r.stage_conditions[std::max(0, r.conditions[i].test.last_pattern())].push_back(static_cast<int>(i));
}

}  // namespace kbc::rule_loading
