// The _cohort extension: the library's scenarios, simulation and controllers for Python. The
// pure-Python package around it (python/cohort/__init__.py) re-exports these names.
#include "bindings.hpp"

PYBIND11_MODULE(_cohort, m) {
  m.doc() =
      "cohort's C++ library for Python: scenarios, the simulator and the controllers on their own.";
  cohort::python::bind_errors(m);
  cohort::python::bind_scenario(m);
  cohort::python::bind_simulation(m);
  cohort::python::bind_controllers(m);
  cohort::python::bind_sweep(m);
  cohort::python::bind_controlled(m);
}
