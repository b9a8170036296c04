// Saving and loading learned knowledge (see learned.hpp).
#include "kbc/sim/learned.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "yaml/yaml_reader.hpp"

namespace kbc::sim {

namespace {
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

WriteStatus save_learned(const std::string& path, const Controller& controller,
                         const std::vector<ParameterValue>& initial) {
  const Engine& engine = controller.engine();
  const RuleBase& rules = engine.rules();
  std::ostringstream out;
  out << "# What the rules of " << rules.source_file << " learned; load it with kbc run --load-learned.\n";
  out << "kbc_learned: 1\n";
  out << "rule_base: " << rules.name << "\n";
  out << "parameters:";
  bool any = false;
  for (std::size_t p = 0; p < rules.parameters.size(); ++p) {
    if (engine.parameter(static_cast<int>(p)) == initial[p].value) continue;
    out << (any ? "" : "\n") << "  " << rules.parameters[p].name << ": " << exact(engine.parameter(static_cast<int>(p)))
        << "\n";
    any = true;
  }
  if (!any) out << " {}\n";
  if (controller.learned_template() < 0) {
    out << "facts: []\n";
    return write_file_atomically(path, out.str());
  }
  const Template& t = rules.templates[controller.learned_template()];
  out << "template: " << t.name << "\n";
  out << "slots: [";
  for (std::size_t s = 0; s < t.slots.size(); ++s) out << (s ? ", " : "") << t.slots[s];
  out << "]\nfacts:\n";
  for (FactId f : controller.learned_facts()) {
    out << "  - [";
    for (std::size_t s = 0; s < t.slots.size(); ++s)
      out << (s ? ", " : "") << exact(engine.slot(f, static_cast<int>(s)));
    out << "]\n";
  }
  return write_file_atomically(path, out.str());
}

std::optional<LearnedKnowledge> load_learned(const std::string& path, const RuleBase& rules,
                                             const std::vector<ParameterValue>& starting, int axes,
                                             Diagnostics& diagnostics) {
  Diagnostics local;
  yaml::Reader in(path, local);
  LearnedKnowledge knowledge;
  auto root = in.parse_file();
  if (root &&
      in.check_map(*root, "learned file", {"kbc_learned", "facts"}, {"rule_base", "parameters", "template", "slots"})) {
    auto version = in.integer(*yaml::Reader::get(*root, "kbc_learned"), "kbc_learned");
    if (version && *version != 1)
      in.error(*yaml::Reader::get(*root, "kbc_learned"), "unsupported learned-file version");
    if (auto name = yaml::Reader::get(*root, "rule_base")) {
      auto n = in.text(*name, "rule_base");
      if (n && *n != rules.name)
        in.error(*name, "learned with rule base '" + *n + "', but the scenario's rule base is '" + rules.name + "'");
    }
    if (auto params = yaml::Reader::get(*root, "parameters");
        params && !params->IsNull() && in.check_open_map(*params, "parameters")) {
      // The values the run would start from: the scenario's, with the learned ones in their place. Ranges
      // and `require:` are checked on them as for a scenario; the others are placed at the rule file, so
      // that a requirement that fails is reported at the learned value it reads.
      std::vector<ParameterValue> resulting = starting;
      for (std::size_t p = 0; p < resulting.size() && p < rules.parameters.size(); ++p)
        resulting[p].where = rules.parameters[p].where;
      for (auto it = params->begin(); it != params->end(); ++it) {
        auto p = rules.find_parameter(it->first.Scalar());
        if (!p) {
          in.error(it->first, "the rule base has no parameter '" + it->first.Scalar() + "'" +
                                  yaml::did_you_mean(it->first.Scalar(), yaml::names_of(rules.parameters)));
          continue;
        }
        auto v = in.number(it->second, "parameter " + it->first.Scalar());
        if (!v) continue;
        knowledge.parameters.emplace_back(*p, *v);
        if (static_cast<std::size_t>(*p) < resulting.size()) resulting[*p] = {*v, in.where(it->second)};
      }
      if (resulting.size() == rules.parameters.size()) rules.check_parameters(resulting, local);
    }
    const YAML::Node facts = *yaml::Reader::get(*root, "facts");
    const auto binding = rules.find_binding("learned");
    std::optional<int> tpl = binding ? rules.find_template(binding->value) : std::nullopt;
    if (facts.IsSequence() && facts.size() > 0) {
      auto tnode = yaml::Reader::get(*root, "template");
      auto snode = yaml::Reader::get(*root, "slots");
      if (!tpl) in.error(facts, "the rule base names no controller.learned template, so it cannot take learned facts");
      else if (!tnode || !snode) in.error(*root, "a learned file with facts needs 'template' and 'slots'");
      else {
        const Template& t = rules.templates[*tpl];
        auto tname = in.text(*tnode, "template");
        if (tname && *tname != t.name)
          in.error(*tnode, "facts of template '" + *tname + "', but the rule base learns into '" + t.name + "'");
        std::vector<std::string> slots;
        if (snode->IsSequence())
          for (auto s = snode->begin(); s != snode->end(); ++s) slots.push_back(s->IsScalar() ? s->Scalar() : "");
        if (slots != t.slots) {
          std::string want;
          for (const auto& s : t.slots) want += (want.empty() ? "" : ", ") + s;
          in.error(*snode, "slots do not fit template '" + t.name + "' of this rule base (it has: " + want + ")");
        }
        const auto axis_slot = t.slot("axis");
        std::vector<SourceLocation> fact_of_axis(static_cast<std::size_t>(std::max(axes, 0)));
        long position = -1;  // without an axis slot, the n-th fact is axis n's
        for (auto row = facts.begin(); row != facts.end(); ++row) {
          ++position;
          auto values = in.numbers(*row, "learned fact");
          if (!values) continue;
          if (values->size() != t.slots.size()) {
            in.error(*row, "a learned fact needs " + std::to_string(t.slots.size()) + " values");
            continue;
          }
          const double axis = axis_slot ? (*values)[*axis_slot] : static_cast<double>(position);
          if (!(axis >= 0 && axis < axes) || std::floor(axis) != axis) {
            in.error(*row, "learned fact for axis " + exact(axis) + ", but the scenario has " + std::to_string(axes) +
                               " axes");
            continue;
          }
          SourceLocation& first = fact_of_axis[static_cast<std::size_t>(axis)];
          if (!first.file.empty()) {
            in.error(*row, "a second learned fact for axis " + exact(axis) + " (the first is at line " +
                               std::to_string(first.line) + "); one fact per axis");
            continue;
          }
          first = in.where(*row);
          bool admitted = true;
          for (std::size_t s = 0; s < values->size(); ++s)
            if (!t.admits(static_cast<int>(s), (*values)[s])) {
              in.error((*row)[s], "learned fact: slot '" + t.slots[s] + "' = " + exact((*values)[s]) +
                                      " is outside its range " +
                                      (s < t.ranges.size() ? t.ranges[s].text() : std::string("(finite)")) +
                                      " (template '" + t.name + "')");
              admitted = false;
            }
          if (admitted) knowledge.facts.push_back(*values);
        }
      }
    } else if (!facts.IsSequence()) {
      in.error(facts, "facts must be a list of value lists");
    }
  }
  diagnostics.append(local);
  if (local.has_errors()) return std::nullopt;
  return knowledge;
}

void apply_learned(const LearnedKnowledge& knowledge, Controller& controller) {
  Engine& engine = controller.engine();
  for (const auto& [p, v] : knowledge.parameters) engine.set_parameter(p, v);
  if (controller.learned_template() < 0) return;
  const auto axis_slot = engine.rules().templates[controller.learned_template()].slot("axis");
  for (std::size_t i = 0; i < knowledge.facts.size(); ++i) {
    const auto& values = knowledge.facts[i];
    const int axis = axis_slot ? static_cast<int>(values[*axis_slot]) : static_cast<int>(i);
    const FactId f = controller.learned_facts()[axis];
    for (std::size_t s = 0; s < values.size(); ++s) engine.set_slot(f, static_cast<int>(s), values[s]);
  }
}

}  // namespace kbc::sim
