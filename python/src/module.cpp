// The compiled part of the Python package kbc (python/kbc/__init__.py re-exports it); docs/python.md.
#include "bindings.hpp"

PYBIND11_MODULE(_kbc, m) {
  m.doc() = "kbc: knowledge-based supervisory control (the compiled part of the package kbc)";
  pybind11::register_exception<kbc::python::LoadError>(m, "LoadError", PyExc_ValueError);
  kbc::python::bind_rules(m);
  kbc::python::bind_plants(m);
  kbc::python::bind_control(m);
  kbc::python::bind_scenario(m);
}
