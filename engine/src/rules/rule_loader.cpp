// Loads a rule file: strict YAML reading, then compilation of every expression against the
// declared templates, parameters and functions. All problems are reported; nothing half-loaded.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>

#include "kbc/rules/rule_base.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc {

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}
const char* reserved_words[] = {"and", "or", "not", "true", "false"};
bool is_reserved(const std::string& s) {
  return std::find(std::begin(reserved_words), std::end(reserved_words), s) != std::end(reserved_words);
}
// Largest sections accepted: name look-ups are linear, so a generated file with 10^5 templates
// would take minutes to load; rule bases are written by hand and far smaller.
constexpr std::size_t max_section_entries = 1000;
constexpr std::size_t max_rules = 10000;

int paren_balance(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '(') - std::count(s.begin(), s.end(), ')'));
}

// Variables of a rule whose pattern is already reported as broken (its template is unknown or
// unusable, or `match` itself is bad): uses of them are not reported again.
struct Unresolved {
  std::set<std::string> variables;
  bool all = false;  // `match` is missing or not a map: every variable is unresolved
  bool covers(std::string_view variable) const { return all || variables.count(std::string(variable)) > 0; }
};

// Resolves names for one rule: its pattern variables, the parameters and the host functions.
// A failed look-up with an empty error message means "already reported".
class RuleScope final : public NameResolver {
 public:
  RuleScope(const RuleBase& base, const std::vector<Pattern>* patterns, bool actions,
            const Unresolved* unresolved = nullptr)
      : base_(base), patterns_(patterns), actions_(actions), unresolved_(unresolved) {}
  std::optional<SlotRef> slot(std::string_view variable, std::string_view slot, std::string& error) const override {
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
    if (patterns_) for (const auto& p : *patterns_) vars.push_back(p.variable);
    error = "unknown variable '" + std::string(variable) + "'" +
            (!patterns_ ? std::string(" (this expression may use parameters only)")
                        : yaml::did_you_mean(variable, vars) + " (bind it in 'match')");
    return std::nullopt;
  }
  std::optional<int> parameter(std::string_view name) const override { return base_.find_parameter(name); }
  std::optional<HostRef> host_function(std::string_view name) const override {
    if (auto f = base_.find_function(name)) return HostRef{*f, base_.functions[*f].arity};
    return std::nullopt;
  }
  bool host_calls_allowed() const override { return actions_; }
  std::vector<std::string> names() const override {
    std::vector<std::string> out;
    for (const auto& p : base_.parameters) out.push_back(p.name);
    return out;
  }

 private:
  const RuleBase& base_;
  const std::vector<Pattern>* patterns_;
  bool actions_;
  const Unresolved* unresolved_;
};

class Loader {
 public:
  Loader(yaml::Reader& reader, RuleBase& out) : in_(reader), out_(out) {}

  void load(const YAML::Node& root) {
    if (!in_.check_map(root, "rule file", {"rules"},
                       {"kbc", "name", "description", "templates", "parameters", "functions", "groups", "require",
                        "controller", "goals"}))
      if (!root.IsMap()) return;
    if (auto v = yaml::Reader::get(root, "kbc")) {
      auto version = in_.integer(*v, "kbc (the rule-file format version)");
      if (version && *version != 1) in_.error(*v, "unsupported rule-file format version " + std::to_string(*version) + "; this kbc reads version 1");
    }
    if (auto v = yaml::Reader::get(root, "name")) if (auto s = in_.text(*v, "name")) out_.name = *s;
    if (auto v = yaml::Reader::get(root, "templates")) templates(*v);
    if (auto v = yaml::Reader::get(root, "parameters")) parameters(*v);
    if (auto v = yaml::Reader::get(root, "functions")) functions(*v);
    if (auto v = yaml::Reader::get(root, "goals")) goals(*v);
    groups(yaml::Reader::get(root, "groups"));
    if (auto v = yaml::Reader::get(root, "require")) requirements(*v);
    if (auto v = yaml::Reader::get(root, "controller")) bindings(*v);
    if (auto v = yaml::Reader::get(root, "rules")) rules(*v);
    check_goals(root);
  }

 private:
  bool too_many(const YAML::Node& node, std::size_t limit, const std::string& what) {
    if (node.size() <= limit) return false;
    in_.error(node, what + " has " + std::to_string(node.size()) + " entries; at most " + std::to_string(limit) +
                        " are supported");
    return true;
  }

  bool name_ok(const YAML::Node& key, const std::string& what) {
    const std::string& s = key.Scalar();
    if (!is_identifier(s)) {
      in_.error(key, what + " '" + s + "' is not a valid name (letters, digits and '_', not starting with a digit)");
      return false;
    }
    if (is_reserved(s)) {
      in_.error(key, what + " '" + s + "' is a reserved word");
      return false;
    }
    return true;
  }

  void templates(const YAML::Node& node) {
    if (!in_.check_open_map(node, "templates") || too_many(node, max_section_entries, "templates")) return;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!name_ok(it->first, "template")) {
        unusable_templates_.insert(it->first.Scalar());
        continue;
      }
      Template t;
      t.name = it->first.Scalar();
      t.where = in_.where(it->first);
      const std::string what = "template '" + t.name + "'";
      if (!in_.check_open_map(it->second, what + " (a map of slot: default value)")) {
        unusable_templates_.insert(t.name);
        continue;
      }
      for (auto s = it->second.begin(); s != it->second.end(); ++s) {
        if (!name_ok(s->first, "slot")) continue;
        auto value = in_.number(s->second, what + " slot '" + s->first.Scalar() + "' default");
        t.slots.push_back(s->first.Scalar());
        t.defaults.push_back(value.value_or(0.0));
      }
      if (t.slots.size() > static_cast<std::size_t>(max_slots_per_template))
        in_.error(it->first, what + " has more than " + std::to_string(max_slots_per_template) + " slots");
      if (t.slots.empty()) in_.error(it->first, what + " needs at least one slot");
      if (out_.find_template(t.name)) continue;  // duplicate key already reported
      out_.templates.push_back(std::move(t));
    }
  }

  void parameters(const YAML::Node& node) {
    if (!in_.check_open_map(node, "parameters") || too_many(node, max_section_entries, "parameters")) return;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!name_ok(it->first, "parameter")) continue;
      ParameterSpec p;
      p.name = it->first.Scalar();
      p.where = in_.where(it->second);
      const std::string what = "parameter '" + p.name + "'";
      const YAML::Node spec = it->second;  // yaml-cpp iterators yield temporaries: copy the handle
      bool ok = true;
      if (spec.IsMap()) {
        if (!in_.check_map(spec, what, {"default"}, {"range", "integer", "doc"})) ok = false;
        if (auto d = yaml::Reader::get(spec, "default")) {
          auto v = in_.number(*d, what + " default");
          ok = ok && v;
          p.value = v.value_or(0.0);
          p.where = in_.where(*d);
        }
        if (auto r = yaml::Reader::get(spec, "range")) ok = range(*r, what, p) && ok;
        if (auto i = yaml::Reader::get(spec, "integer")) p.integer = in_.boolean(*i, what + " integer").value_or(false);
        if (auto d = yaml::Reader::get(spec, "doc")) p.doc = in_.text(*d, what + " doc").value_or("");
      } else {  // `K: 0.6`, the default alone
        auto v = in_.number(spec, what + " default");
        ok = v.has_value();
        p.value = v.value_or(0.0);
      }
      if (ok && !p.admits(p.value))
        in_.error(yaml::Reader::get(spec, "default").value_or(spec),
                  what + " default " + format_number(p.value) + " is outside its range " + p.range_text());
      if (!out_.find_parameter(p.name)) out_.parameters.push_back(std::move(p));
    }
  }

  // "(0, 1)", "[1, inf)", "(-inf, 0]"
  bool range(const YAML::Node& node, const std::string& what, ParameterSpec& p) {
    auto text = in_.text(node, what + " range");
    if (!text) return false;
    std::string s;
    for (char c : *text) if (!std::isspace(static_cast<unsigned char>(c))) s += c;
    const auto comma = s.find(',');
    if (s.size() < 5 || (s.front() != '(' && s.front() != '[') || (s.back() != ')' && s.back() != ']') ||
        comma == std::string::npos) {
      in_.error(node, what + " range must read like \"(0, 1)\", \"[1, inf)\" or \"(-inf, 0]\"");
      return false;
    }
    auto bound = [&](const std::string& b, double infinite) -> std::optional<double> {
      if (b == "inf" || b == "+inf") return infinite > 0 ? std::optional<double>(1e300) : std::nullopt;
      if (b == "-inf") return infinite < 0 ? std::optional<double>(-1e300) : std::nullopt;
      return yaml::parse_finite_number(b);
    };
    auto low = bound(s.substr(1, comma - 1), -1), high = bound(s.substr(comma + 1, s.size() - comma - 2), 1);
    if (!low || !high || *low > *high) {
      in_.error(node, what + " range '" + *text + "' is not a valid interval");
      return false;
    }
    p.low = *low;
    p.high = *high;
    p.low_open = s.front() == '(';
    p.high_open = s.back() == ')';
    return true;
  }

  void functions(const YAML::Node& node) {
    if (!in_.check_open_map(node, "functions") || too_many(node, max_section_entries, "functions")) return;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!name_ok(it->first, "function")) continue;
      FunctionSpec f;
      f.name = it->first.Scalar();
      f.where = in_.where(it->first);
      const std::string what = "function '" + f.name + "'";
      // Declared even when its spec has other problems, so that calls to it are checked normally.
      in_.check_map(it->second, what, {"args"}, {"doc"});
      const auto args_node = yaml::Reader::get(it->second, "args");
      auto args = args_node ? in_.integer(*args_node, what + " args") : std::nullopt;
      if (args && (*args < 0 || *args > 8)) {
        in_.error(it->second, what + " args must be between 0 and 8");
        args.reset();
      }
      if (!args) unknown_arity_.insert(f.name);  // calls cannot be checked: do not report them
      f.arity = static_cast<int>(args.value_or(0));
      if (auto d = yaml::Reader::get(it->second, "doc")) f.doc = in_.text(*d, what + " doc").value_or("");
      if (!out_.find_function(f.name)) out_.functions.push_back(std::move(f));
    }
  }

  void groups(const std::optional<YAML::Node>& node) {
    if (!node) { out_.groups = {"main"}; return; }
    if (!node->IsSequence() || node->size() == 0) {
      in_.error(*node, "groups must be a non-empty list of group names, in the order they run");
      out_.groups = {"main"};
      return;
    }
    if (too_many(*node, max_section_entries, "groups")) return;
    for (auto it = node->begin(); it != node->end(); ++it) {
      if (!it->IsScalar()) {
        in_.error(*it, "groups: a group is a name, got " + yaml::describe(*it));
        continue;
      }
      if (!name_ok(*it, "group")) continue;
      if (std::find(out_.groups.begin(), out_.groups.end(), it->Scalar()) != out_.groups.end())
        in_.error(*it, "group '" + it->Scalar() + "' is listed twice");
      else
        out_.groups.push_back(it->Scalar());
    }
  }

  std::optional<Expression> expression(const YAML::Node& node, const NameResolver& scope, const std::string& what) {
    if (!node.IsScalar()) {
      in_.error(node, what + " must be an expression (text)");
      return std::nullopt;
    }
    CompileError error;
    const std::string& text = node.Scalar();
    auto compiled = compile_expression(text, scope, error);
    if (compiled || error.message.empty()) return compiled;  // an empty message: already reported
    if (calls_unknown_arity(text, error.offset)) return compiled;
    // "Ends too early" errors are at the end of the text; point at its last character instead.
    const auto last = text.find_last_not_of(" \t\r\n");
    const bool at_end = last == std::string::npos || error.offset > static_cast<int>(last);
    const int offset = at_end && last != std::string::npos ? static_cast<int>(last) : error.offset;
    std::string message = what + ": " + error.message;
    // Commas belong to an expression only between parentheses: one left open means YAML took it.
    if (at_end && paren_balance(text) > 0 && in_.cut_at_flow_comma(node)) {
      message += " (inside [...] or {...} a ',' ends an unquoted YAML value, which cut this expression short:"
                 " quote the expression)";
      cut_open_ = paren_balance(text);
    }
    in_.diagnostics().error(in_.where_in_scalar(node, offset), message);
    return compiled;
  }

  // True when the error is at a call of a function whose declaration is broken (already reported).
  bool calls_unknown_arity(const std::string& text, int offset) const {
    if (offset < 0 || static_cast<std::size_t>(offset) >= text.size()) return false;
    std::size_t end = static_cast<std::size_t>(offset);
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
    const std::size_t paren = text.find_first_not_of(" \t", end);
    return paren != std::string::npos && text[paren] == '(' &&
           unknown_arity_.count(text.substr(static_cast<std::size_t>(offset), end - static_cast<std::size_t>(offset))) > 0;
  }

  // The rest of an expression cut at a flow comma follows as sibling items or keys ("0", "1)"):
  // they are skipped, not reported again, until its parentheses balance.
  bool fragment(const YAML::Node& node) {
    if (cut_open_ <= 0 || !node.IsScalar()) {
      cut_open_ = 0;
      return false;
    }
    cut_open_ += paren_balance(node.Scalar());
    return true;
  }

  void requirements(const YAML::Node& node) {
    if (!node.IsSequence()) {
      in_.error(node, "require must be a list of {check, message}, got " + yaml::describe(node));
      return;
    }
    RuleScope scope(out_, nullptr, false);
    for (auto it = node.begin(); it != node.end(); ++it) {
      in_.check_map(*it, "requirement", {"check"}, {"message"});
      const auto check_node = yaml::Reader::get(*it, "check");
      if (!check_node) continue;
      auto check = expression(*check_node, scope, "requirement");
      std::string message;
      if (auto m = yaml::Reader::get(*it, "message")) message = in_.text(*m, "requirement message").value_or("");
      if (check) out_.requirements.push_back({std::move(*check), message, in_.where(*it)});
    }
  }

  void bindings(const YAML::Node& node) {
    if (!in_.check_open_map(node, "controller")) return;
    for (auto it = node.begin(); it != node.end(); ++it)
      if (auto v = in_.text(it->second, "controller." + it->first.Scalar()))
        out_.bindings.push_back({it->first.Scalar(), *v, in_.where(it->second)});
  }

  void rules(const YAML::Node& node) {
    if (!node.IsSequence()) { in_.error(node, "rules must be a list of rules, got " + yaml::describe(node)); return; }
    if (too_many(node, max_rules, "rules")) return;
    if (node.size() == 0) in_.error(node, "the rule base has no rules");
    int number = 0;
    for (auto it = node.begin(); it != node.end(); ++it) rule(*it, ++number);
  }

  void rule(const YAML::Node& node, int number) {
    const std::string nth = "rule #" + std::to_string(number);  // for messages until its name is known
    if (!in_.check_map(node, nth, {"name", "match", "then"}, {"group", "salience", "if", "doc", "counter", "concludes", "requires"}) &&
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
        else
          r.group = static_cast<int>(found - out_.groups.begin());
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

  void patterns(const YAML::Node& node, const std::string& what, Rule& r, Unresolved& unresolved) {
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

  void conditions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved) {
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

  void actions(const YAML::Node& node, const std::string& what, Rule& r, const Unresolved& unresolved) {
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
        in_.error(item, what + ": an action is one of {set: ...}, {assert: ...}, {retract: var}, {call: expr}, {prove: goal(var)} or halt");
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
          if (!unresolved.covers(*var)) in_.error(body, what + ": retract of unknown variable '" + *var + "'");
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

  template <class UsesRetracted>
  void set(const YAML::Node& target, const YAML::Node& value, const std::string& what, Rule& r,
           const RuleScope& scope, UsesRetracted& uses_retracted) {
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

  template <class UsesRetracted>
  void assert_action(const YAML::Node& body, const std::string& what, Rule& r, const RuleScope& scope,
                     UsesRetracted& uses_retracted) {
    if (!body.IsMap() || body.size() != 1) {
      in_.error(body, what + ": assert takes {template: {slot: value, ...}}");
      return;
    }
    const YAML::Node tkey = body.begin()->first;
    auto t = out_.find_template(tkey.Scalar());
    if (!t) { in_.error(tkey, what + ": assert of unknown template '" + tkey.Scalar() + "'"); return; }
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

  void goals(const YAML::Node& node) {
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
            if (!t) in_.error(*a, what + ": unknown template '" + (a->IsScalar() ? a->Scalar() : std::string()) + "'");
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
  void concludes(const YAML::Node& node, const std::string& what, Rule& r) {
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
                            "') must be a '" + out_.templates[goal.argument_templates[i]].name + "', the goal's argument");
    r.concludes = *g;
  }

  // "goal(var, ...)" with the variables bound by the rule's `match`.
  std::optional<GoalCall> goal_call(const YAML::Node& node, const std::string& what, const Rule& r) {
    auto text = in_.text(node, what);
    if (!text) return std::nullopt;
    std::string compact;
    for (char c : *text) if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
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
  void check_goals(const YAML::Node& root) {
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
      if (!concluded[g]) in_.diagnostics().error(out_.goals[g].where, "goal '" + out_.goals[g].name + "' has no rule that concludes it");
    std::vector<int> state(n, 0);  // 0 new, 1 on the path, 2 done
    std::vector<int> path;
    std::function<bool(int)> visit = [&](int g) {
      state[g] = 1;
      path.push_back(g);
      for (int next : needs[g]) {
        if (state[next] == 1) {
          std::string cycle;
          for (auto it = std::find(path.begin(), path.end(), next); it != path.end(); ++it) cycle += out_.goals[*it].name + " -> ";
          in_.diagnostics().error(out_.goals[next].where, "goal '" + out_.goals[next].name + "' depends on itself: " + cycle +
                                                              out_.goals[next].name);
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

  static std::string format_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }

  yaml::Reader& in_;
  RuleBase& out_;
  std::set<std::string> unusable_templates_;  // defined, but too broken to match (already reported)
  std::set<std::string> unknown_arity_;       // functions whose `args` is missing or bad (already reported)
  int cut_open_ = 0;                          // parentheses left open by an expression YAML cut short
};

std::shared_ptr<const RuleBase> finish(yaml::Reader& reader, std::optional<YAML::Node> root, const std::string& name) {
  Diagnostics& diagnostics = reader.diagnostics();
  if (!root) return nullptr;
  auto base = std::make_shared<RuleBase>();
  base->source_file = name;
  Loader(reader, *base).load(*root);
  if (diagnostics.has_errors()) return nullptr;
  if (!base->check_parameters(base->default_parameters(), diagnostics)) return nullptr;
  return base;
}

}  // namespace

std::shared_ptr<const RuleBase> RuleBase::load_file(const std::string& path, Diagnostics& diagnostics) {
  Diagnostics local;
  yaml::Reader reader(path, local);
  auto root = reader.parse_file();
  auto base = finish(reader, std::move(root), path);
  diagnostics.append(local);
  return local.has_errors() ? nullptr : base;
}

std::shared_ptr<const RuleBase> RuleBase::load_string(const std::string& text, const std::string& name,
                                                      Diagnostics& diagnostics) {
  Diagnostics local;
  yaml::Reader reader(name, local);
  auto root = reader.parse(text);
  auto base = finish(reader, std::move(root), name);
  diagnostics.append(local);
  return local.has_errors() ? nullptr : base;
}

}  // namespace kbc
