// Look-ups on a compiled rule base, and the check of parameter values against their declared
// ranges and the rule base's requirements (Section IV's premises: K in (0,1), a0 < b0, ...).
#include <cmath>

#include "kbc/rules/rule_base.hpp"
#include "rules/number_text.hpp"

namespace kbc {

namespace {
template <class T>
std::optional<int> index_of(const std::vector<T>& items, std::string_view name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}
}  // namespace

std::optional<int> Template::slot(std::string_view slot_name) const {
  for (std::size_t i = 0; i < slots.size(); ++i)
    if (slots[i] == slot_name) return static_cast<int>(i);
  return std::nullopt;
}

bool SlotRange::admits(double v) const {
  if (!std::isfinite(v)) return false;
  if (low_open ? !(v > low) : !(v >= low)) return false;
  if (high_open ? !(v < high) : !(v <= high)) return false;
  return !integer || std::floor(v) == v;
}

std::string SlotRange::text() const {
  std::string out = (low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) + (high_open ? ")" : "]");
  if (integer) out += ", whole numbers";
  return out;
}

bool Template::admits(int s, double v) const {
  if (s >= 0 && static_cast<std::size_t>(s) < ranges.size()) return ranges[static_cast<std::size_t>(s)].admits(v);
  return std::isfinite(v);
}

bool ParameterSpec::admits(double v) const {
  if (!std::isfinite(v)) return false;
  if (low_open ? !(v > low) : !(v >= low)) return false;
  if (high_open ? !(v < high) : !(v <= high)) return false;
  return !integer || std::floor(v) == v;
}

std::string ParameterSpec::range_text() const {
  std::string out = (low_open ? "(" : "[") + number_text(low) + ", " + number_text(high) + (high_open ? ")" : "]");
  if (integer) out += ", whole numbers";
  return out;
}

std::optional<int> RuleBase::find_template(std::string_view n) const { return index_of(templates, n); }
std::optional<int> RuleBase::find_parameter(std::string_view n) const { return index_of(parameters, n); }
std::optional<int> RuleBase::find_function(std::string_view n) const { return index_of(functions, n); }
std::optional<int> RuleBase::find_rule(std::string_view n) const { return index_of(rules, n); }
std::optional<int> RuleBase::find_goal(std::string_view n) const { return index_of(goals, n); }

const Binding* RuleBase::find_binding(std::string_view key) const {
  for (const auto& b : bindings)
    if (b.key == key) return &b;
  return nullptr;
}

std::vector<ParameterValue> RuleBase::default_parameters() const {
  std::vector<ParameterValue> out;
  for (const auto& p : parameters) out.push_back({p.value, p.where});
  return out;
}

bool RuleBase::check_parameters(const std::vector<ParameterValue>& values, Diagnostics& diagnostics) const {
  bool ok = true;
  std::vector<double> flat;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const ParameterSpec& p = parameters[i];
    flat.push_back(values[i].value);
    if (!p.admits(values[i].value)) {
      diagnostics.error(values[i].where, "parameter " + p.name + " = " + number_text(values[i].value) +
                                             " is outside its range " + p.range_text() +
                                             (p.doc.empty() ? "" : " (" + p.doc + ")"));
      ok = false;
    }
  }
  for (const auto& r : requirements) {
    EvalContext context;
    context.parameters = flat.data();
    if (evaluate(r.check, context) != 0.0) continue;
    // Report where the user set the values: the first overridden parameter the check reads.
    SourceLocation at = r.where;
    std::string values_text;
    for (int p : r.check.parameters_used) {
      values_text += (values_text.empty() ? "" : ", ") + parameters[p].name + " = " + number_text(flat[p]);
      if (at.file == r.where.file && values[p].where.file != r.where.file) at = values[p].where;
    }
    diagnostics.error(at, "requirement '" + r.check.source + "' does not hold (" + values_text + ")" +
                              (r.message.empty() ? "" : ": " + r.message));
    ok = false;
  }
  return ok;
}

}  // namespace kbc
