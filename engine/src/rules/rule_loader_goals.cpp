// Backward chaining in the rule file: `goals`, a rule's `concludes` and the "goal(var, ...)" calls
// of `requires` and `prove`, then the checks on the whole: every goal concluded, none circular.
#include "rules/rule_loader.hpp"

#include <algorithm>
#include <cctype>
#include <functional>

namespace kbc::rule_loading {

void Loader::goals(const YAML::Node& node) {
  if (!in_.check_open_map(node, "goals") || too_many(node, max_section_entries, "goals")) return;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!name_ok(it->first, "goal")) continue;
    Goal g;
    g.name = it->first.Scalar();
    g.where = in_.where(it->first);
    const std::string what = "goal '" + g.name + "'";
    if (!in_.check_map(it->second, what, {}, {"args", "doc"})) continue;
    if (auto args = yaml::Reader::get(it->second, "args")) {
      if (!args->IsSequence()) in_.error(*args, what + " args must be a list of template names");
      else
        for (auto a = args->begin(); a != args->end(); ++a) {
          auto t = a->IsScalar() ? out_.find_template(a->Scalar()) : std::nullopt;
          if (!t)
            in_.error(*a, what + ": unknown template '" + (a->IsScalar() ? a->Scalar() : std::string()) + "'" +
                              (a->IsScalar() ? yaml::did_you_mean(a->Scalar(), yaml::names_of(out_.templates)) : ""));
          else g.argument_templates.push_back(*t);
        }
      if (g.argument_templates.size() > static_cast<std::size_t>(max_patterns_per_rule))
        in_.error(*args, what + " takes at most " + std::to_string(max_patterns_per_rule) + " arguments");
    }
    if (auto d = yaml::Reader::get(it->second, "doc")) g.doc = in_.text(*d, what + " doc").value_or("");
    if (!out_.find_goal(g.name)) out_.goals.push_back(std::move(g));
  }
}

// A rule that concludes a goal binds its first patterns to the goal's arguments.
void Loader::concludes(const YAML::Node& node, const std::string& what, Rule& r) {
  auto name = in_.text(node, what + " concludes");
  if (!name) return;
  auto g = out_.find_goal(*name);
  if (!g) {
    std::vector<std::string> names;
    for (const auto& goal : out_.goals) names.push_back(goal.name);
    in_.error(node, what + " concludes unknown goal '" + *name + "'" + yaml::did_you_mean(*name, names) +
                        " (declare it under 'goals')");
    return;
  }
  const Goal& goal = out_.goals[*g];
  if (r.patterns.size() < goal.argument_templates.size()) {
    in_.error(node, what + ": goal '" + goal.name + "' takes " + std::to_string(goal.argument_templates.size()) +
                        " argument(s); the rule's first match entries must bind them");
    return;
  }
  for (std::size_t i = 0; i < goal.argument_templates.size(); ++i)
    if (r.patterns[i].template_index != goal.argument_templates[i])
      in_.error(node, what + ": match entry " + std::to_string(i + 1) + " ('" + r.patterns[i].variable +
                          "') must be a '" + out_.templates[goal.argument_templates[i]].name +
                          "', the goal's argument");
  r.concludes = *g;
}

// "goal(var, ...)" with the variables bound by the rule's `match`.
std::optional<GoalCall> Loader::goal_call(const YAML::Node& node, const std::string& what, const Rule& r) {
  auto text = in_.text(node, what);
  if (!text) return std::nullopt;
  std::string compact;
  for (char c : *text)
    if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
  const auto open = compact.find('(');
  const std::string name = compact.substr(0, open);
  auto g = out_.find_goal(name);
  if (!g) {
    std::vector<std::string> names;
    for (const auto& goal : out_.goals) names.push_back(goal.name);
    in_.error(node, what + ": unknown goal '" + name + "'" + yaml::did_you_mean(name, names));
    return std::nullopt;
  }
  GoalCall call;
  call.goal = *g;
  call.where = in_.where(node);
  if (open != std::string::npos) {
    if (compact.back() != ')') {
      in_.error(node, what + ": expected 'goal(var, ...)', got '" + *text + "'");
      return std::nullopt;
    }
    std::string args = compact.substr(open + 1, compact.size() - open - 2);
    std::size_t start = 0;
    while (!args.empty() && start <= args.size()) {
      const auto comma = args.find(',', start);
      const std::string var = args.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      auto p = std::find_if(r.patterns.begin(), r.patterns.end(), [&](const Pattern& x) { return x.variable == var; });
      if (p == r.patterns.end()) {
        in_.error(node, what + ": '" + var + "' is not a variable of the rule's match");
        return std::nullopt;
      }
      call.argument_patterns.push_back(static_cast<int>(p - r.patterns.begin()));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  const Goal& goal = out_.goals[*g];
  if (call.argument_patterns.size() != goal.argument_templates.size()) {
    in_.error(node, what + ": goal '" + goal.name + "' takes " + std::to_string(goal.argument_templates.size()) +
                        " argument(s), got " + std::to_string(call.argument_patterns.size()));
    return std::nullopt;
  }
  for (std::size_t i = 0; i < goal.argument_templates.size(); ++i)
    if (r.patterns[call.argument_patterns[i]].template_index != goal.argument_templates[i])
      in_.error(node, what + ": argument " + std::to_string(i + 1) + " of '" + goal.name + "' must be a '" +
                          out_.templates[goal.argument_templates[i]].name + "'");
  return call;
}

// Every goal has a rule, and no goal requires itself (directly or through others).
void Loader::check_goals(const YAML::Node& root) {
  const std::size_t n = out_.goals.size();
  std::vector<std::vector<int>> needs(n);
  std::vector<bool> concluded(n, false);
  for (const Rule& r : out_.rules) {
    if (!r.is_goal_rule()) continue;
    concluded[r.concludes] = true;
    for (const GoalCall& c : r.requires) needs[r.concludes].push_back(c.goal);
    for (const Action& a : r.actions)
      if (a.kind == ActionKind::prove) needs[r.concludes].push_back(a.goal.goal);
  }
  for (std::size_t g = 0; g < n; ++g)
    if (!concluded[g])
      in_.diagnostics().error(out_.goals[g].where, "goal '" + out_.goals[g].name + "' has no rule that concludes it");
  std::vector<int> state(n, 0);  // 0 new, 1 on the path, 2 done
  std::vector<int> path;
  std::function<bool(int)> visit = [&](int g) {
    state[g] = 1;
    path.push_back(g);
    for (int next : needs[g]) {
      if (state[next] == 1) {
        std::string cycle;
        for (auto it = std::find(path.begin(), path.end(), next); it != path.end(); ++it)
          cycle += out_.goals[*it].name + " -> ";
        in_.diagnostics().error(out_.goals[next].where, "goal '" + out_.goals[next].name +
                                                            "' depends on itself: " + cycle + out_.goals[next].name);
        return false;
      }
      if (state[next] == 0 && !visit(next)) return false;
    }
    path.pop_back();
    state[g] = 2;
    return true;
  };
  for (std::size_t g = 0; g < n; ++g)
    if (state[g] == 0 && !visit(static_cast<int>(g))) break;
  (void)root;
}

}  // namespace kbc::rule_loading
