// Loading and running YAML rule tests (see rule_test.hpp).
#include "kbc/sim/rule_test.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "kbc/rules/engine.hpp"
#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

namespace {

using yaml::Reader;

// Host functions given as expressions over their arguments x0, x1, ...
class ArgumentScope final : public NameResolver {
 public:
  std::optional<SlotRef> slot(std::string_view, std::string_view, std::string& error) const override {
    error = "a test function may read only its arguments x0, x1, ...";
    return std::nullopt;
  }
  std::optional<int> parameter(std::string_view name) const override {
    if (name.size() == 2 && name[0] == 'x' && name[1] >= '0' && name[1] <= '7') return name[1] - '0';
    return std::nullopt;
  }
  std::optional<HostRef> host_function(std::string_view) const override { return std::nullopt; }
  bool host_calls_allowed() const override { return false; }
  std::vector<std::string> names() const override { return {"x0", "x1", "x2", "x3"}; }
};

struct SlotExpectation {
  int fact = 0;
  std::string slot;
  double value = 0, tolerance = 1e-9;
};

struct RuleTest {
  std::string name;
  SourceLocation where;
  std::vector<std::pair<int, double>> parameters;
  std::vector<std::pair<int, std::vector<std::pair<int, double>>>> facts;  // template, (slot, value)
  int runs = 1;
  std::optional<std::vector<std::string>> fired, includes;
  std::vector<std::string> not_fired;
  std::vector<SlotExpectation> slots;
  std::vector<std::pair<int, double>> expected_parameters;
};

class TestLoader {
 public:
  TestLoader(Reader& in, const RuleBase& rules) : in_(in), rules_(rules) {}

  std::optional<RuleTest> test(const YAML::Node& node) {
    if (!in_.check_map(node, "test", {"name", "expect"}, {"facts", "parameters", "runs"})) return std::nullopt;
    RuleTest t;
    t.where = in_.where(node);
    t.name = in_.text(*Reader::get(node, "name"), "test name").value_or("");
    if (auto p = Reader::get(node, "parameters")) t.parameters = parameters(*p, "parameters");
    if (auto r = Reader::get(node, "runs")) {
      auto v = in_.integer(*r, "runs");
      if (v && (*v < 1 || *v > 10000)) in_.error(*r, "runs must be between 1 and 10000");
      else if (v) t.runs = static_cast<int>(*v);
    }
    if (auto f = Reader::get(node, "facts")) {
      if (!f->IsSequence()) in_.error(*f, "facts must be a list of {template: {slot: value}}");
      else
        for (auto it = f->begin(); it != f->end(); ++it) fact(*it, t);
    }
    expect(*Reader::get(node, "expect"), t);
    return t;
  }

 private:
  std::vector<std::pair<int, double>> parameters(const YAML::Node& node, const std::string& what) {
    std::vector<std::pair<int, double>> out;
    if (!in_.check_open_map(node, what)) return out;
    for (auto it = node.begin(); it != node.end(); ++it) {
      auto p = rules_.find_parameter(it->first.Scalar());
      if (!p) {
        in_.error(it->first, what + ": the rule base has no parameter '" + it->first.Scalar() + "'" +
                                 yaml::did_you_mean(it->first.Scalar(), yaml::names_of(rules_.parameters)));
        continue;
      }
      if (auto v = in_.number(it->second, "parameter " + it->first.Scalar())) out.emplace_back(*p, *v);
    }
    return out;
  }

  void fact(const YAML::Node& node, RuleTest& t) {
    if (!node.IsMap() || node.size() != 1) {
      in_.error(node, "a fact is {template: {slot: value, ...}}");
      return;
    }
    const YAML::Node key = node.begin()->first;
    auto tpl = rules_.find_template(key.Scalar());
    if (!tpl) {
      in_.error(key, "unknown template '" + key.Scalar() + "'" +
                         yaml::did_you_mean(key.Scalar(), yaml::names_of(rules_.templates)));
      return;
    }
    std::vector<std::pair<int, double>> values;
    const YAML::Node slots = node.begin()->second;
    if (!slots.IsNull() && in_.check_open_map(slots, "fact " + key.Scalar()))
      for (auto it = slots.begin(); it != slots.end(); ++it) {
        auto s = rules_.templates[*tpl].slot(it->first.Scalar());
        if (!s) {
          in_.error(it->first, "template '" + key.Scalar() + "' has no slot '" + it->first.Scalar() + "'" +
                                   yaml::did_you_mean(it->first.Scalar(), rules_.templates[*tpl].slots));
          continue;
        }
        if (auto v = in_.number(it->second, "slot " + it->first.Scalar())) values.emplace_back(*s, *v);
      }
    t.facts.emplace_back(*tpl, std::move(values));
  }

  std::optional<std::vector<std::string>> rule_list(const YAML::Node& node, const std::string& what) {
    if (!node.IsSequence()) {
      in_.error(node, what + " must be a list of rule names");
      return std::nullopt;
    }
    std::vector<std::string> out;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->IsScalar() || !rules_.find_rule(it->Scalar())) {
        in_.error(*it, what + ": the rule base has no rule '" + (it->IsScalar() ? it->Scalar() : std::string()) + "'" +
                           (it->IsScalar() ? yaml::did_you_mean(it->Scalar(), yaml::names_of(rules_.rules)) : ""));
        continue;
      }
      out.push_back(it->Scalar());
    }
    return out;
  }

  void expect(const YAML::Node& node, RuleTest& t) {
    if (!in_.check_map(node, "expect", {}, {"fired", "includes", "not_fired", "slots", "parameters"})) return;
    if (auto f = Reader::get(node, "fired")) t.fired = rule_list(*f, "expect.fired");
    if (auto f = Reader::get(node, "includes")) t.includes = rule_list(*f, "expect.includes");
    if (auto f = Reader::get(node, "not_fired"))
      t.not_fired = rule_list(*f, "expect.not_fired").value_or(std::vector<std::string>{});
    if (auto p = Reader::get(node, "parameters")) t.expected_parameters = parameters(*p, "expect.parameters");
    if (auto s = Reader::get(node, "slots")) {
      if (!s->IsSequence()) {
        in_.error(*s, "expect.slots must be a list of {fact: index, slot: value, ...}");
        return;
      }
      for (auto it = s->begin(); it != s->end(); ++it) slot_expectations(*it, t);
    }
  }

  void slot_expectations(const YAML::Node& node, RuleTest& t) {
    if (!in_.check_open_map(node, "expect.slots entry")) return;
    auto index_node = Reader::get(node, "fact");
    if (!index_node) {
      in_.error(node, "expect.slots entry: missing 'fact' (the index of a fact in 'facts', from 0)");
      return;
    }
    auto index = in_.integer(*index_node, "fact");
    if (!index) return;
    if (*index < 0 || *index >= static_cast<long long>(t.facts.size())) {
      in_.error(*index_node, "fact " + std::to_string(*index) + " is not in this test's facts (0 to " +
                                 std::to_string(static_cast<long long>(t.facts.size()) - 1) + ")");
      return;
    }
    const Template& tpl = rules_.templates[t.facts[*index].first];
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.Scalar() == "fact") continue;
      SlotExpectation e;
      e.fact = static_cast<int>(*index);
      e.slot = it->first.Scalar();
      if (!tpl.slot(e.slot)) {
        in_.error(it->first,
                  "template '" + tpl.name + "' has no slot '" + e.slot + "'" + yaml::did_you_mean(e.slot, tpl.slots));
        continue;
      }
      if (it->second.IsMap()) {
        if (!in_.check_map(it->second, "slot " + e.slot, {"value"}, {"tolerance"})) continue;
        e.value = in_.number(*Reader::get(it->second, "value"), "value").value_or(0);
        if (auto tol = Reader::get(it->second, "tolerance")) e.tolerance = in_.number(*tol, "tolerance").value_or(1e-9);
      } else {
        auto v = in_.number(it->second, "slot " + e.slot);
        if (!v) continue;
        e.value = *v;
      }
      t.slots.push_back(e);
    }
  }

  Reader& in_;
  const RuleBase& rules_;
};

std::string join(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
  return out + "]";
}

bool is_subsequence(const std::vector<std::string>& needle, const std::vector<std::string>& haystack) {
  std::size_t at = 0;
  for (const auto& h : haystack)
    if (at < needle.size() && h == needle[at]) ++at;
  return at == needle.size();
}

// Runs one test; returns the failures (empty when it passed).
std::vector<std::string> run(const RuleTest& t, const std::shared_ptr<const RuleBase>& rules,
                             const std::vector<std::pair<std::string, Expression>>& functions) {
  Engine engine(rules);
  engine.set_tracing(true);
  for (const auto& [name, expression] : functions) {
    const Expression* e = &expression;
    engine.bind_function(name, [e](const double* args, int count) {
      double x[8] = {0};
      for (int i = 0; i < count && i < 8; ++i) x[i] = args[i];
      EvalContext context;
      context.parameters = x;
      return evaluate(*e, context);
    });
  }
  std::vector<std::string> failures;
  for (const auto& missing : engine.unbound_functions())
    failures.push_back("the rule base calls '" + missing + "': give it under 'functions:' in the test file");
  for (const auto& [p, v] : t.parameters) engine.set_parameter(p, v);
  std::vector<FactId> facts;
  for (const auto& [tpl, values] : t.facts) {
    const FactId f = engine.assert_fact(tpl);
    for (const auto& [slot, value] : values) engine.set_slot(f, slot, value);
    facts.push_back(f);
  }
  std::vector<std::string> fired;
  for (int r = 0; r < t.runs; ++r) {
    const RunResult result = engine.run();
    // Each forward firing, followed by the goal rules that proved goals it asked for.
    const auto& trace = engine.trace();
    for (std::size_t i = 0; i < trace.firings().size(); ++i) {
      fired.push_back(rules->rules[trace.firings()[i].rule].name);
      for (const auto& p : trace.proofs())
        if (p.firing == static_cast<int>(i) && p.rule >= 0) fired.push_back(rules->rules[p.rule].name);
    }
    if (result.status == RunStatus::firing_cap)
      failures.push_back("run " + std::to_string(r + 1) + " hit the firing cap");
  }
  if (t.fired && *t.fired != fired) failures.push_back("expected firings " + join(*t.fired) + ", got " + join(fired));
  if (t.includes && !is_subsequence(*t.includes, fired))
    failures.push_back("expected " + join(*t.includes) + " to fire in this order, got " + join(fired));
  for (const auto& name : t.not_fired)
    if (std::find(fired.begin(), fired.end(), name) != fired.end())
      failures.push_back("expected '" + name + "' not to fire, got " + join(fired));
  for (const auto& e : t.slots) {
    const FactId f = facts[e.fact];
    const Template& tpl = rules->templates[engine.memory().template_of(f)];
    const double got = engine.slot(f, *tpl.slot(e.slot));
    if (!(std::fabs(got - e.value) <= e.tolerance)) {
      std::ostringstream m;
      m.precision(12);
      m << "fact " << e.fact << " (" << tpl.name << ") slot " << e.slot << ": expected " << e.value << " ± "
        << e.tolerance << ", got " << got;
      failures.push_back(m.str());
    }
  }
  for (const auto& [p, v] : t.expected_parameters) {
    const double got = engine.parameter(p);
    if (!(std::fabs(got - v) <= 1e-9 * std::max(1.0, std::fabs(v)))) {
      std::ostringstream m;
      m.precision(12);
      m << "parameter " << rules->parameters[p].name << ": expected " << v << ", got " << got;
      failures.push_back(m.str());
    }
  }
  return failures;
}

}  // namespace

RuleTestSummary run_rule_tests(const std::string& file, std::ostream& out, Diagnostics& diagnostics) {
  RuleTestSummary summary;
  Diagnostics local;
  Reader in(file, local);
  auto root = in.parse_file();
  std::shared_ptr<const RuleBase> rules;
  std::vector<std::pair<std::string, Expression>> functions;
  std::vector<RuleTest> tests;
  if (root && in.check_map(*root, "rule test file", {"rules", "tests"}, {"functions", "description"})) {
    if (auto path = in.text(*Reader::get(*root, "rules"), "rules")) {
      const std::filesystem::path p(*path);
      const std::string resolved =
          p.is_absolute() ? *path : (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
      rules = RuleBase::load_file(resolved, local);
    }
    if (rules) {
      if (auto f = Reader::get(*root, "functions"); f && in.check_open_map(*f, "functions")) {
        ArgumentScope scope;
        for (auto it = f->begin(); it != f->end(); ++it) {
          if (!rules->find_function(it->first.Scalar())) {
            in.error(it->first, "the rule base declares no function '" + it->first.Scalar() + "'" +
                                    yaml::did_you_mean(it->first.Scalar(), yaml::names_of(rules->functions)));
            continue;
          }
          if (!it->second.IsScalar()) {
            in.error(it->second, "a test function is an expression over x0, x1, ...");
            continue;
          }
          CompileError error;
          if (auto e = compile_expression(it->second.Scalar(), scope, error))
            functions.emplace_back(it->first.Scalar(), std::move(*e));
          else
            local.error(in.where_in_scalar(it->second, error.offset),
                        "function " + it->first.Scalar() + ": " + error.message);
        }
      }
      const YAML::Node list = *Reader::get(*root, "tests");
      if (!list.IsSequence() || list.size() == 0) in.error(list, "tests must be a non-empty list of tests");
      else {
        TestLoader loader(in, *rules);
        for (auto it = list.begin(); it != list.end(); ++it)
          if (auto t = loader.test(*it)) tests.push_back(std::move(*t));
      }
    }
  }
  diagnostics.append(local);
  if (local.has_errors()) return summary;
  for (const auto& t : tests) {
    const auto failures = run(t, rules, functions);
    if (failures.empty()) {
      ++summary.passed;
      out << file << ":" << t.where.line << ": ok: " << t.name << "\n";
      continue;
    }
    ++summary.failed;
    out << file << ":" << t.where.line << ": FAIL: " << t.name << "\n";
    for (const auto& f : failures) out << "    " << f << "\n";
  }
  return summary;
}

}  // namespace kbc::sim
