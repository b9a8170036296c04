// kbc.RuleBase: loading a rule file (every problem in one kbc.LoadError), its parameters by name.
#include <pybind11/stl.h>

#include "bindings.hpp"

namespace kbc::python {

void raise_load_error(const Diagnostics& diagnostics, const std::string& fallback) {
  std::string text = diagnostics.format();
  while (!text.empty() && text.back() == '\n') text.pop_back();
  throw LoadError(text.empty() ? fallback : text);
}

std::vector<ParameterValue> parameters_from(const RuleBase& rules, const py::dict& values, const std::string& where) {
  std::vector<ParameterValue> parameters = rules.default_parameters();
  for (const auto& [key, value] : values) {
    const std::string name = py::str(key);
    const auto index = rules.find_parameter(name);
    if (!index) throw py::key_error(where + ": the rule base '" + rules.name + "' has no parameter '" + name + "'");
    parameters[*index].value = value.cast<double>();
    parameters[*index].where = {where, 0, 0};
  }
  return parameters;
}

namespace {

RuleBaseHandle loaded(std::shared_ptr<const RuleBase> rules, const Diagnostics& diagnostics, const std::string& what) {
  if (!rules) raise_load_error(diagnostics, what + ": error: the rule base could not be loaded");
  return {std::move(rules), diagnostics.format()};
}

py::dict parameter_info(const ParameterSpec& p) {
  py::dict d;
  d["name"] = p.name;
  d["default"] = p.value;
  d["low"] = p.low;
  d["high"] = p.high;
  d["low_open"] = p.low_open;
  d["high_open"] = p.high_open;
  d["integer"] = p.integer;
  d["range"] = p.range_text();
  d["doc"] = p.doc;
  return d;
}

}  // namespace

void bind_rules(py::module_& m) {
  py::class_<RuleBaseHandle>(m, "RuleBase", "A loaded rule base (rules/README.md): immutable, shareable")
      .def_static(
          "load",
          [](const std::string& path) {
            Diagnostics diagnostics;
            std::shared_ptr<const RuleBase> rules;
            {
              py::gil_scoped_release unlocked;
              rules = RuleBase::load_file(path, diagnostics);
            }
            return loaded(std::move(rules), diagnostics, path);
          },
          py::arg("path"), "Loads a rule file; raises kbc.LoadError with every FILE:LINE:COL: error: line")
      .def_static(
          "loads",
          [](const std::string& text, const std::string& name) {
            Diagnostics diagnostics;
            auto rules = RuleBase::load_string(text, name, diagnostics);
            return loaded(std::move(rules), diagnostics, name);
          },
          py::arg("text"), py::arg("name") = "<string>", "Loads a rule base from YAML text")
      .def_property_readonly("name", [](const RuleBaseHandle& h) { return h.rules->name; })
      .def_property_readonly("source_file", [](const RuleBaseHandle& h) { return h.rules->source_file; })
      .def_property_readonly("warnings", [](const RuleBaseHandle& h) { return h.warnings; })
      .def_property_readonly("rules",
                             [](const RuleBaseHandle& h) {
                               std::vector<std::string> names;
                               for (const auto& r : h.rules->rules) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("functions",
                             [](const RuleBaseHandle& h) {
                               std::vector<std::string> names;
                               for (const auto& f : h.rules->functions) names.push_back(f.name);
                               return names;
                             })
      .def_property_readonly(
          "parameters",
          [](const RuleBaseHandle& h) {
            py::dict d;
            for (const auto& p : h.rules->parameters) d[py::str(p.name)] = parameter_info(p);
            return d;
          },
          "Each parameter by name: default, range, doc")
      .def(
          "parameter",
          [](const RuleBaseHandle& h, const std::string& name) {
            const auto index = h.rules->find_parameter(name);
            if (!index) throw py::key_error("the rule base '" + h.rules->name + "' has no parameter '" + name + "'");
            return parameter_info(h.rules->parameters[*index]);
          },
          py::arg("name"))
      .def(
          "default_parameters",
          [](const RuleBaseHandle& h) {
            py::dict d;
            for (const auto& p : h.rules->parameters) d[py::str(p.name)] = p.value;
            return d;
          },
          "The parameters' defaults, by name")
      .def(
          "check_parameters",
          [](const RuleBaseHandle& h, const py::dict& values) {
            const auto parameters = parameters_from(*h.rules, values, "parameters");
            Diagnostics diagnostics;
            if (!h.rules->check_parameters(parameters, diagnostics))
              raise_load_error(diagnostics, "parameters: error: out of their ranges");
          },
          py::arg("parameters"), "Raises kbc.LoadError when values break a range or a require: check")
      .def("__repr__", [](const RuleBaseHandle& h) {
        return "<kbc.RuleBase '" + h.rules->name + "' from " + h.rules->source_file + ", " +
               std::to_string(h.rules->rules.size()) + " rules>";
      });
}

}  // namespace kbc::python
