// The rule file's declarations, read before its rules: templates, parameters (with their ranges),
// host functions, groups, `require` checks and the `controller` mapping.
#include "rules/rule_loader.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include "rules/number_text.hpp"

namespace kbc::rule_loading {

void Loader::templates(const YAML::Node& node) {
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
      const std::string slot_what = what + " slot '" + s->first.Scalar() + "'";
      t.slots.push_back(s->first.Scalar());
      t.defaults.push_back(0.0);
      t.ranges.emplace_back();
      slot(s->second, slot_what, t.defaults.back(), t.ranges.back());
    }
    if (t.slots.size() > static_cast<std::size_t>(max_slots_per_template))
      in_.error(it->first, what + " has more than " + std::to_string(max_slots_per_template) + " slots");
    if (t.slots.empty()) in_.error(it->first, what + " needs at least one slot");
    if (out_.find_template(t.name)) continue;  // duplicate key already reported
    out_.templates.push_back(std::move(t));
  }
}

// `count: 0`, the default alone, or `count: {default: 0, range: "[0, inf)", integer: true}`.
void Loader::slot(const YAML::Node& spec, const std::string& what, double& value, SlotRange& declared) {
  if (!spec.IsMap()) {
    value = in_.number(spec, what + " default").value_or(0.0);
    return;
  }
  bool ok = in_.check_map(spec, what, {"default"}, {"range", "integer"});
  if (auto d = yaml::Reader::get(spec, "default")) {
    auto v = in_.number(*d, what + " default");
    ok = ok && v;
    value = v.value_or(0.0);
  }
  ParameterSpec interval;  // a slot's range reads like a parameter's
  if (auto r = yaml::Reader::get(spec, "range")) {
    ok = range(*r, what, interval) && ok;
    declared.low = interval.low;
    declared.high = interval.high;
    declared.low_open = interval.low_open;
    declared.high_open = interval.high_open;
  }
  if (auto i = yaml::Reader::get(spec, "integer"))
    declared.integer = in_.boolean(*i, what + " integer").value_or(false);
  if (ok && !declared.admits(value))
    in_.error(yaml::Reader::get(spec, "default").value_or(spec),
              what + " default " + number_text(value) + " is outside its range " + declared.text());
}

void Loader::parameters(const YAML::Node& node) {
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
                what + " default " + number_text(p.value) + " is outside its range " + p.range_text());
    if (!out_.find_parameter(p.name)) out_.parameters.push_back(std::move(p));
  }
}

// "(0, 1)", "[1, inf)", "(-inf, 0]"
bool Loader::range(const YAML::Node& node, const std::string& what, ParameterSpec& p) {
  auto text = in_.text(node, what + " range");
  if (!text) return false;
  std::string s;
  for (char c : *text)
    if (!std::isspace(static_cast<unsigned char>(c))) s += c;
  const auto comma = s.find(',');
  if (s.size() < 5 || (s.front() != '(' && s.front() != '[') || (s.back() != ')' && s.back() != ']') ||
      comma == std::string::npos) {
    in_.error(node, what + " range must read like \"(0, 1)\", \"[1, inf)\" or \"(-inf, 0]\"");
    return false;
  }
  auto bound = [&](const std::string& b, double infinite) -> std::optional<double> {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (b == "inf" || b == "+inf") return infinite > 0 ? std::optional<double>(inf) : std::nullopt;
    if (b == "-inf") return infinite < 0 ? std::optional<double>(-inf) : std::nullopt;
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

void Loader::functions(const YAML::Node& node) {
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

void Loader::groups(const std::optional<YAML::Node>& node) {
  if (!node) {
    out_.groups = {"main"};
    return;
  }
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
    else out_.groups.push_back(it->Scalar());
  }
}

void Loader::requirements(const YAML::Node& node) {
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

void Loader::bindings(const YAML::Node& node) {
  if (!in_.check_open_map(node, "controller")) return;
  for (auto it = node.begin(); it != node.end(); ++it)
    if (auto v = in_.text(it->second, "controller." + it->first.Scalar()))
      out_.bindings.push_back({it->first.Scalar(), *v, in_.where(it->second)});
}

// The `controller:` entries naming a template of which the controller asserts one fact per axis and
// which it reads or writes every sample. A rule that retracted one would leave the controller reading a
// fact that is gone (its last augment, for the rest of the run): refused here, at the retract.
void Loader::check_controller_facts() {
  for (const char* key : {"sample", "answer", "learned", "monitor"}) {
    const Binding* b = out_.find_binding(key);
    const auto t = b ? out_.find_template(b->value) : std::nullopt;
    if (!t) continue;  // an unknown template is the controller's to report when it binds
    for (const Rule& r : out_.rules)
      for (const Action& a : r.actions)
        if (a.kind == ActionKind::retract && r.patterns[a.pattern].template_index == *t)
          in_.diagnostics().error(a.where, "rule '" + r.name + "': retract of '" + r.patterns[a.pattern].variable +
                                               "', a '" + b->value +
                                               "' fact, which the controller keeps one of per axis (controller." + key +
                                               "): a rule may not retract it");
  }
}

}  // namespace kbc::rule_loading
