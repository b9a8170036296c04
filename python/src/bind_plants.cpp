// kbc.ArxServo: the paper's linear plant under its proportional servo, for a Python loop that wants a
// plant kbc knows (the oracle predicts by stepping a copy of its state). A host with its own plant
// needs none of this: the controller only sees X, Xd and a predictor.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "kbc/plants/arx_servo.hpp"

namespace kbc::python {

namespace {

py::array_t<double> outputs_of(const PlantStateHandle& s, bool measured) {
  py::array_t<double> out(s.subsystem->axes());
  if (measured) s.subsystem->measure(*s.state, out.mutable_data());
  else s.subsystem->output(*s.state, out.mutable_data());
  return out;
}

}  // namespace

void bind_plants(py::module_& m) {
  py::class_<PlantHandle>(m, "Plant", "A subsystem (servo and plant), an immutable description")
      .def_property_readonly("axes", [](const PlantHandle& p) { return p.subsystem->axes(); })
      .def(
          "make_state",
          [](const PlantHandle& p) {
            return PlantStateHandle{p.subsystem, p.subsystem->make_state()};
          },
          "The plant at rest, X(0)");

  py::class_<PlantStateHandle>(m, "PlantState", "What changes as a plant runs")
      .def(
          "output", [](const PlantStateHandle& s) { return outputs_of(s, false); }, "X(k), the true output")
      .def(
          "measure", [](const PlantStateHandle& s) { return outputs_of(s, true); },
          "X(k) as the servo's sensor reads it (with measurement noise, if any)")
      .def(
          "step",
          [](PlantStateHandle& s, py::array_t<double, py::array::c_style | py::array::forcecast> references) {
            if (references.size() != s.subsystem->axes())
              throw py::value_error("step: " + std::to_string(s.subsystem->axes()) + " references expected, got " +
                                    std::to_string(references.size()));
            s.subsystem->step(*s.state, references.data());
          },
          py::arg("references"), "Advances one sample with the references Xr(k) held: X(k) -> X(k+1)")
      .def(
          "copy",
          [](const PlantStateHandle& s) {
            return PlantStateHandle{s.subsystem, s.state->clone()};
          },
          "A second state of the same plant, equal to this one (its noise generators too), stepping on its own")
      .def("__copy__",
           [](const PlantStateHandle& s) {
             return PlantStateHandle{s.subsystem, s.state->clone()};
           })
      .def(
          "__deepcopy__",
          [](const PlantStateHandle& s, py::object) {
            return PlantStateHandle{s.subsystem, s.state->clone()};
          },
          py::arg("memo"));

  m.def(
      "ArxServo",
      [](std::vector<double> a, std::vector<double> b, double kp, double noise_std, std::uint64_t noise_seed,
         double initial_output, double sensor_std, std::uint64_t sensor_seed) {
        ArxServoModel model;
        model.a = std::move(a);
        model.b = std::move(b);
        model.kp = kp;
        model.noise_std = noise_std;
        model.noise_seed = noise_seed;
        model.initial_output = initial_output;
        model.sensor.std = sensor_std;
        model.sensor.seed = sensor_seed;
        if (model.a.empty() || model.b.empty())
          throw py::value_error("ArxServo: a and b need at least one coefficient");
        return PlantHandle{std::make_shared<ArxServo>(std::move(model))};
      },
      py::arg("a"), py::arg("b"), py::arg("kp") = 1.0, py::arg("noise_std") = 0.0, py::arg("noise_seed") = 1,
      py::arg("initial_output") = 0.0, py::arg("sensor_std") = 0.0, py::arg("sensor_seed") = 1,
      "y(k) = sum a_i y(k-i) + sum b_j u(k-j) + noise, u(k) = kp (r(k) - y(k)) "
      "(plants/include/kbc/plants/arx_servo.hpp)");
}

}  // namespace kbc::python
