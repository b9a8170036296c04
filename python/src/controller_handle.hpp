// The state behind a kbc.Controller (bind_control.cpp), shared with bind_scenario.cpp (learned
// knowledge and explanations of a Python-stepped controller).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "kbc/control/events.hpp"

namespace kbc::python {

struct ControllerHandle {
  // A listener that hands each event to a Python callable, as a dict.
  struct PythonListener final : ControllerListener {
    PythonListener(py::object c, bool steps) : callable(std::move(c)), step_events(steps) {}
    void rule_fired(const Controller& controller, long k, const Firing& firing) override;
    void fault(const Controller& controller, long k, int axis, Fault kind) override;
    void step_done(const Controller& controller, long k, StepStatus status) override;
    py::object callable;
    bool step_events;
  };

  double call_host(PyObject* function, const double* args, int count);
  // The host functions as the C++ controller calls them, each calling back into this handle (its host_calls,
  // host_error): a clone gets its own (Controller::clone(functions)).
  std::vector<std::pair<std::string, HostFunction>> host_functions();

  std::shared_ptr<const RuleBase> rules;
  std::shared_ptr<const Predictor> predictor;
  std::vector<std::pair<std::string, py::object>>
      functions;                        // the host functions by name, alive as long as the controller
  std::vector<ParameterValue> initial;  // the parameters it started with (what save_learned compares to)
  std::unique_ptr<Controller> controller;
  std::vector<std::unique_ptr<PythonListener>> listeners;
  std::unique_ptr<ControllerEvents> events;
  py::object tracked;  // the PlantState an oracle reads
  std::vector<double> references, last_desired, last_target;
  long last_k = -1;
  StepStatus status = StepStatus::ok;
  std::string warnings, host_error;
  long host_errors = 0;
  long host_calls = 0;  // calls of the host functions (every one), by this controller's steps
  long steps = 0;
  double step_seconds = 0;  // in Controller::step, measured around the call
};

py::dict report_dict(const AxisReport& report);

// controller_state.cpp: kbc.Controller's clone(), save_state() and load_state().
std::unique_ptr<ControllerHandle> clone_controller(const ControllerHandle& original);
py::bytes save_controller_state(const ControllerHandle& handle);
void load_controller_state(ControllerHandle& handle, const std::string& bytes);

}  // namespace kbc::python
