// kbc.SelfTuningPredictor, kbc.OraclePredictor and kbc.Controller: a control loop written in Python
// around its own plant, stepping the C++ controller once per sample with numpy arrays.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bindings.hpp"
#include "controller_handle.hpp"
#include "kbc/predictors/oracle.hpp"
#include "kbc/predictors/self_tuning.hpp"

namespace kbc::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

IterationRule iteration_of(const std::string& name) {
  if (name == "affine") return IterationRule::affine;
  if (name == "eq6") return IterationRule::eq6;
  throw py::value_error("SelfTuningPredictor: iteration must be 'affine' or 'eq6', not '" + name + "'");
}

ModelForm model_of(const std::string& name) {
  if (name == "positional") return ModelForm::positional;
  if (name == "incremental") return ModelForm::incremental;
  throw py::value_error("SelfTuningPredictor: model must be 'positional' or 'incremental', not '" + name + "'");
}

py::dict options_dict(const SelfTuningOptions& o) {
  py::dict d;
  d["horizon"] = o.horizon;
  d["output_order"] = o.output_order;
  d["input_order"] = o.input_order;
  d["delay"] = o.delay;
  d["forgetting"] = o.rls.forgetting;
  d["initial_covariance"] = o.rls.initial_covariance;
  d["covariance_limit"] = o.rls.covariance_limit;
  d["iteration"] = o.iteration == IterationRule::affine ? "affine" : "eq6";
  d["model"] = o.model == ModelForm::positional ? "positional" : "incremental";
  d["warmup"] = o.warmup;
  d["trust_ratio"] = o.trust_ratio;
  d["trust_window"] = o.trust_window;
  if (o.output_coupling) d["coupling"] = "outputs";
  else d["coupling"] = o.coupling;
  d["offset"] = o.offset;
  d["outlier_gate"] = o.outlier_gate;
  d["outlier_limit"] = o.outlier_limit;
  d["stale_gate"] = o.stale_gate;
  d["trust"] = o.trust == TrustRule::window ? "window" : "naive";
  d["trust_samples"] = o.trust_samples;
  d["trust_variance"] = o.trust_variance;
  d["prior"] = o.prior;
  d["prior_covariance"] = o.prior_covariance;
  return d;
}

// prior=: None (none), a list of numbers (every axis's θ(0)) or a list of such lists, one per axis (an empty
// one: that axis without a prior).
std::vector<std::vector<double>> prior_of(const py::object& prior) {
  if (prior.is_none()) return {};
  if (!py::isinstance<py::sequence>(prior) || py::isinstance<py::str>(prior))
    throw py::value_error("SelfTuningPredictor: prior must be None, a list of numbers or a list of such lists");
  const auto items = prior.cast<py::sequence>();
  const bool nested = std::any_of(items.begin(), items.end(), [](const py::handle& x) {
    return py::isinstance<py::sequence>(x) && !py::isinstance<py::str>(x);
  });
  if (items.size() == 0)  // as the scenario's `prior: []`: no numbers is not "no prior" (that is None)
    throw py::value_error("SelfTuningPredictor: prior=[] gives no numbers; None is no prior");
  try {
    if (nested) return prior.cast<std::vector<std::vector<double>>>();
    return {prior.cast<std::vector<double>>()};
  } catch (const py::cast_error&) {
    throw py::value_error("SelfTuningPredictor: prior must be None, a list of numbers or a list of such lists");
  }
}

// The three inputs of a step, each `axes` values.
const double* axis_values(const Array& values, int axes, const char* what) {
  if (values.size() != axes)
    throw py::value_error(std::string("step: ") + what + " needs " + std::to_string(axes) + " values, got " +
                          std::to_string(values.size()));
  return values.data();
}

}  // namespace

// Calls the Python callable; what it raises is kept (its text) and becomes the controller's
// Fault::host_function for the sample, through the exception the controller catches.
double ControllerHandle::call_host(PyObject* function, const double* args, int count) {
  py::gil_scoped_acquire gil;
  ++host_calls;
  try {
    py::tuple arguments(count);
    for (int i = 0; i < count; ++i) arguments[i] = py::float_(args[i]);
    return py::reinterpret_borrow<py::object>(function)(*arguments).cast<double>();
  } catch (py::error_already_set& e) {
    host_error = e.what();
  } catch (const std::exception& e) {  // py::cast_error: the callable returned something not a number
    host_error = e.what();
  }
  ++host_errors;
  throw std::runtime_error(host_error);
}

std::vector<std::pair<std::string, HostFunction>> ControllerHandle::host_functions() {
  std::vector<std::pair<std::string, HostFunction>> bound;
  for (const auto& [name, callable] : functions) {
    PyObject* function = callable.ptr();
    bound.emplace_back(name,
                       [this, function](const double* args, int count) { return call_host(function, args, count); });
  }
  return bound;
}

void ControllerHandle::PythonListener::rule_fired(const Controller& controller, long k, const Firing& firing) {
  const Rule& rule = controller.engine().rules().rules[firing.rule];
  py::dict event;
  event["kind"] = "firing";
  event["k"] = k;
  event["rule"] = rule.name;
  event["group"] = controller.engine().rules().groups[rule.group];
  event["facts"] = firing.fact_count;
  callable(event);
}

void ControllerHandle::PythonListener::fault(const Controller&, long k, int axis, Fault kind) {
  py::dict event;
  event["kind"] = "fault";
  event["k"] = k;
  event["axis"] = axis;
  event["fault"] = to_string(kind);
  callable(event);
}

void ControllerHandle::PythonListener::step_done(const Controller&, long k, StepStatus status) {
  if (!step_events) return;
  py::dict event;
  event["kind"] = "step";
  event["k"] = k;
  event["status"] = to_string(status);
  callable(event);
}

py::dict report_dict(const AxisReport& r) {
  py::dict d;
  d["reference"] = r.reference;
  d["augment"] = r.augment;
  d["predicted_error"] = r.predicted_error;
  d["predicted_output"] = r.predicted_output;
  d["iterations"] = r.iterations;
  d["passed_through"] = r.passed_through;
  d["fault"] = to_string(r.fault);
  d["supervision"] = r.supervision;
  d["supervised"] = r.supervised;
  d["servo_alone"] = r.servo_alone;
  d["gain"] = r.gain;
  return d;
}

std::unique_ptr<ControllerHandle> make_controller(const RuleBaseHandle& rules, std::shared_ptr<Predictor> predictor,
                                                  int axes, const py::dict& parameters, const py::dict& functions,
                                                  bool trace, int max_firings) {
  if (axes < 1) throw py::value_error("Controller: axes must be at least 1, got " + std::to_string(axes));
  if (!predictor) throw py::value_error("Controller: a predictor is needed");
  auto handle = std::make_unique<ControllerHandle>();
  handle->rules = rules.rules;
  handle->predictor = predictor;
  handle->initial = parameters_from(*rules.rules, parameters, "Controller(parameters=...)");
  ControllerOptions options;
  if (max_firings > 0) options.engine.max_firings_per_run = max_firings;
  for (const auto& [key, value] : functions) {
    if (!PyCallable_Check(value.ptr()))
      throw py::type_error("Controller: functions['" + std::string(py::str(key)) + "'] is not callable");
    handle->functions.emplace_back(py::str(key), py::reinterpret_borrow<py::object>(value));
  }
  options.functions = handle->host_functions();
  Diagnostics diagnostics;
  handle->controller = Controller::create(rules.rules, predictor, axes, handle->initial, options, diagnostics);
  if (!handle->controller) raise_load_error(diagnostics, "Controller: error: the controller could not be built");
  handle->warnings = diagnostics.format();
  if (trace) handle->controller->engine().set_tracing(true);
  handle->references.assign(static_cast<std::size_t>(axes), 0.0);
  return handle;
}

void bind_control(py::module_& m) {
  py::class_<Predictor, std::shared_ptr<Predictor>>(m, "Predictor", "An output predictor X^(k+d | k)")
      .def_property_readonly("name", &Predictor::name)
      .def_property_readonly("horizon", &Predictor::horizon);

  py::class_<SelfTuningPredictor, Predictor, std::shared_ptr<SelfTuningPredictor>>(
      m, "SelfTuningPredictor",
      "The self-tuning d-step-ahead predictor (ARX by RLS); every option by keyword, checked: ValueError names each "
      "one out of range")
      .def(py::init([](int axes, int horizon, int output_order, int input_order, int delay, double forgetting,
                       double initial_covariance, double covariance_limit, const std::string& iteration,
                       const std::string& model, int warmup, double trust_ratio, double trust_window,
                       const py::object& coupling, bool offset, double outlier_gate, int outlier_limit, bool stale_gate,
                       const std::string& trust, int trust_samples, double trust_variance, const py::object& prior,
                       double prior_covariance) {
             SelfTuningOptions o;
             o.horizon = horizon;
             o.output_order = output_order;
             o.input_order = input_order;
             o.delay = delay;
             o.rls.forgetting = forgetting;
             o.rls.initial_covariance = initial_covariance;
             o.rls.covariance_limit = covariance_limit;
             o.iteration = iteration_of(iteration);
             o.model = model_of(model);
             o.warmup = warmup;
             o.trust_ratio = trust_ratio;
             o.trust_window = trust_window;
             if (py::isinstance<py::bool_>(coupling)) o.coupling = coupling.cast<bool>();
             else if (py::isinstance<py::str>(coupling) && coupling.cast<std::string>() == "references")
               o.coupling = true;
             else if (py::isinstance<py::str>(coupling) && coupling.cast<std::string>() == "outputs")
               o.output_coupling = true;
             else
               throw py::value_error(
                   "SelfTuningPredictor: coupling must be False, True or 'references' (the other axes' "
                   "references), or 'outputs' (their measured output increments), not " +
                   py::repr(coupling).cast<std::string>());
             o.offset = offset;
             o.outlier_gate = outlier_gate;
             o.outlier_limit = outlier_limit;
             o.stale_gate = stale_gate;
             if (trust == "window") o.trust = TrustRule::window;
             else if (trust == "naive") o.trust = TrustRule::naive;
             else throw py::value_error("SelfTuningPredictor: trust must be 'window' or 'naive', not '" + trust + "'");
             o.trust_samples = trust_samples;
             o.trust_variance = trust_variance;
             o.prior = prior_of(prior);
             o.prior_covariance = prior_covariance;
             if (axes < 1) throw py::value_error("SelfTuningPredictor: axes must be at least 1");
             return std::make_shared<SelfTuningPredictor>(axes, o);  // std::invalid_argument: ValueError
           }),
           py::kw_only(), py::arg("axes") = 1, py::arg("horizon") = 1, py::arg("output_order") = 2,
           py::arg("input_order") = 2, py::arg("delay") = 1, py::arg("forgetting") = 1.0,
           py::arg("initial_covariance") = 1e4, py::arg("covariance_limit") = 0.0, py::arg("iteration") = "affine",
           py::arg("model") = "positional", py::arg("warmup") = 0, py::arg("trust_ratio") = 1.0,
           py::arg("trust_window") = 0.95, py::arg("coupling") = false, py::arg("offset") = false,
           py::arg("outlier_gate") = 50.0, py::arg("outlier_limit") = 3, py::arg("stale_gate") = true,
           py::arg("trust") = "window", py::arg("trust_samples") = 0, py::arg("trust_variance") = 0.01,
           py::arg("prior") = py::none(), py::arg("prior_covariance") = 1.0)
      .def_property_readonly("options", [](const SelfTuningPredictor& p) { return options_dict(p.options()); });

  py::class_<OraclePredictor, Predictor, std::shared_ptr<OraclePredictor>>(
      m, "OraclePredictor",
      "Predicts by stepping a copy of the true plant state (a kbc.Plant); the controller must track() that state")
      .def(py::init([](const PlantHandle& plant, int horizon) {
             return std::make_shared<OraclePredictor>(plant.subsystem, horizon);
           }),
           py::arg("plant"), py::kw_only(), py::arg("horizon") = 1);

  py::class_<ControllerHandle>(m, "Controller",
                               "The knowledge-based controller: once per sample, Xr(k) = Xd(k) + c from the rules")
      .def(py::init(&make_controller), py::arg("rules"), py::arg("predictor"), py::kw_only(), py::arg("axes") = 1,
           py::arg("parameters") = py::dict(), py::arg("functions") = py::dict(), py::arg("trace") = false,
           py::arg("max_firings") = 0)
      .def(
          "step",
          [](ControllerHandle& h, long k, const Array& outputs, const Array& desired, const Array& target) {
            const int axes = h.controller->axes();
            const SampleInput input{k, axis_values(outputs, axes, "outputs"), axis_values(desired, axes, "desired"),
                                    axis_values(target, axes, "target")};
            const auto start = std::chrono::steady_clock::now();
            h.status = h.controller->step(input, h.references.data());  // noexcept; host functions take the GIL
            h.step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            ++h.steps;
            h.last_k = k;
            h.last_desired.assign(input.desired, input.desired + axes);
            h.last_target.assign(input.target, input.target + axes);
            if (h.events) h.events->deliver(k, h.status);  // listeners, after the step
            return Array(axes, h.references.data());
          },
          py::arg("k"), py::arg("outputs"), py::arg("desired"), py::arg("target"),
          "One sample: X(k), Xd(k), Xd(k+d) per axis -> the references Xr(k) (a numpy array)")
      .def_property_readonly("axes", [](const ControllerHandle& h) { return h.controller->axes(); })
      .def_property_readonly("status", [](const ControllerHandle& h) { return std::string(to_string(h.status)); })
      .def_property_readonly("warnings", [](const ControllerHandle& h) { return h.warnings; })
      .def_property_readonly(
          "host_error", [](const ControllerHandle& h) { return h.host_error; },
          "The text of the last exception a host function raised ('' when none)")
      .def_property_readonly("host_errors", [](const ControllerHandle& h) { return h.host_errors; })
      .def_property_readonly(
          "host_calls", [](const ControllerHandle& h) { return h.host_calls; },
          "Calls of the host functions by this controller's steps so far")
      .def_property_readonly(
          "steps", [](const ControllerHandle& h) { return h.steps; }, "step() calls so far")
      .def_property_readonly(
          "step_seconds", [](const ControllerHandle& h) { return h.step_seconds; },
          "Time spent in the C++ Controller::step over all step() calls (steady clock)")
      .def_property_readonly("last_firings", [](const ControllerHandle& h) { return h.controller->last_firings(); })
      .def_property_readonly(
          "firings",
          [](const ControllerHandle& h) {
            std::vector<std::string> names;
            const Engine& engine = h.controller->engine();
            for (const Firing& f : engine.trace().firings()) names.push_back(engine.rules().rules[f.rule].name);
            return names;
          },
          "The rules fired in the last step, in order (with trace=True or a listener)")
      .def(
          "report",
          [](const ControllerHandle& h, int axis) {
            if (axis < 0 || axis >= h.controller->axes())
              throw py::index_error("report: no axis " + std::to_string(axis));
            return report_dict(h.controller->report(axis));
          },
          py::arg("axis") = 0, "What the last step did on one axis: reference, augment, iterations, fault, ...")
      .def_property_readonly(
          "parameters",
          [](const ControllerHandle& h) {
            py::dict d;
            const Engine& engine = h.controller->engine();
            for (std::size_t i = 0; i < engine.rules().parameters.size(); ++i)
              d[py::str(engine.rules().parameters[i].name)] = engine.parameter(static_cast<int>(i));
            return d;
          },
          "The parameters' current values (the rules may change some)")
      .def(
          "reload",
          [](ControllerHandle& h, const RuleBaseHandle& rules) {
            Diagnostics diagnostics;
            if (!h.controller->reload(rules.rules, diagnostics))
              raise_load_error(diagnostics, "reload: error: the rule base was refused");
            h.rules = rules.rules;
          },
          py::arg("rules"), "Live reload between two steps; kbc.LoadError (and the old rules keep running) if refused")
      .def(
          "track",
          [](ControllerHandle& h, py::object state) {
            auto* oracle = dynamic_cast<OracleState*>(&h.controller->predictor_state());
            if (!oracle) throw py::value_error("track: the controller's predictor is not an OraclePredictor");
            oracle->track(state.cast<PlantStateHandle&>().state.get());
            h.tracked = std::move(state);
          },
          py::arg("state"), "The plant state an OraclePredictor predicts from (kept alive by the controller)")
      .def(
          "add_listener",
          [](ControllerHandle& h, py::object callable, bool steps) {
            if (!h.events) h.events = std::make_unique<ControllerEvents>(*h.controller);
            h.listeners.push_back(std::make_unique<ControllerHandle::PythonListener>(std::move(callable), steps));
            h.events->add(*h.listeners.back());
          },
          py::arg("listener"), py::kw_only(), py::arg("steps") = false,
          "listener(event) after each step: {'kind': 'firing', 'k', 'rule', 'group', 'facts'} per firing, "
          "{'kind': 'fault', 'k', 'axis', 'fault'} per faulted axis, and with steps=True {'kind': 'step', 'k', "
          "'status'}")
      .def("clone", &clone_controller,
           "A second controller in this one's state, stepping on its own: the same rule base, predictor and host "
           "functions (called by the copy's steps, counted in its host_calls), its own engine and predictor state. "
           "Listeners are not copied, the counters start at 0; an oracle's copy reads the same plant state until "
           "track() gives it its own")
      .def("__copy__", &clone_controller)
      .def(
          "__deepcopy__", [](const ControllerHandle& h, py::object) { return clone_controller(h); }, py::arg("memo"))
      .def("save_state", &save_controller_state,
           "All that the controller's steps change, as bytes (engine, predictor, reports, the last step's outcome); "
           "not the plant state an oracle tracks, the host functions or the listeners")
      .def("load_state", &load_controller_state, py::arg("state"),
           "Reads save_state()'s bytes of a controller made the same way (rule base, predictor, axes); kbc.LoadError "
           "naming what does not fit, and the controller unchanged, otherwise")
      .def(
          "remove_listener",
          [](ControllerHandle& h, py::object callable) {
            for (auto it = h.listeners.begin(); it != h.listeners.end(); ++it)
              if ((*it)->callable.is(callable) || (*it)->callable.equal(callable)) {
                h.events->remove(**it);
                h.listeners.erase(it);
                return;
              }
            throw py::value_error("remove_listener: not a listener of this controller");
          },
          py::arg("listener"));
}

}  // namespace kbc::python
