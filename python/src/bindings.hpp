// The parts of the Python module _kbc (module.cpp), one file per area. bind_scenario.cpp is the only
// one that touches the scenario layer (runner, sweep, learned, explain); the others bind the public API.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "kbc/control/controller.hpp"
#include "kbc/control/subsystem.hpp"
#include "kbc/rules/diagnostics.hpp"
#include "kbc/rules/rule_base.hpp"

namespace kbc::python {

namespace py = pybind11;

// Thrown by the bindings for input kbc refused: a rule file, a scenario, a learned file, a controller's
// configuration. Python sees kbc.LoadError (a ValueError) with every FILE:LINE:COL: error: line.
class LoadError : public std::runtime_error {
 public:
  explicit LoadError(const std::string& message) : std::runtime_error(message) {}
};
[[noreturn]] void raise_load_error(const Diagnostics& diagnostics, const std::string& fallback);

// A loaded rule base as Python holds it (immutable, shared).
struct RuleBaseHandle {
  std::shared_ptr<const RuleBase> rules;
  std::string warnings;  // the loader's warnings, FILE:LINE:COL lines
};

// A subsystem (plant) as Python holds it, and one state of it.
struct PlantHandle {
  std::shared_ptr<const Subsystem> subsystem;
};
struct PlantStateHandle {
  std::shared_ptr<const Subsystem> subsystem;
  std::unique_ptr<SubsystemState> state;
};

// The controller as Python holds it: the C++ controller with what it needs kept alive (the rule base,
// the predictor, the host functions' callables, the plant state the oracle tracks).
struct ControllerHandle;

// Parameter values by name over the rule base's defaults; KeyError for a name it does not declare.
std::vector<ParameterValue> parameters_from(const RuleBase& rules, const py::dict& values, const std::string& where);

void bind_rules(py::module_& m);
void bind_plants(py::module_& m);
void bind_control(py::module_& m);
void bind_scenario(py::module_& m);  // the scenario layer: run, sweep, learned knowledge, explain

}  // namespace kbc::python
