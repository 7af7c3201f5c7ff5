#pragma once
// Shared by the binding files of the _cohort extension: one bind_* function per area, and the
// conversions between the library's types and Python's.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <vector>

#include "cohort/io/summary.hpp"
#include "cohort/vec3.hpp"

namespace cohort::python {

namespace py = pybind11;

// A float64 array that numpy converts from any array_like, C-contiguous.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);
void bind_simulation(py::module_& m);
void bind_controllers(py::module_& m);
void bind_sweep(py::module_& m);
void bind_controlled(py::module_& m);

// A JSON value as the Python value json.loads would give (objects keep their key order).
py::object to_python(const Json& value);

// A (3,) array_like as a Vec3; throws ValueError naming `what` for any other shape.
Vec3 to_vec3(const DoubleArray& a, const char* what);
// An (M, 3) array_like (or None: M = 0) as M Vec3s; throws ValueError naming `what` otherwise.
std::vector<Vec3> to_vec3s(const py::object& a, const char* what);
// A new (3,) float64 array.
py::array_t<double> from_vec3(const Vec3& v);
// A new (rows, 3) float64 array of `values` (a copy).
py::array_t<double> from_vec3s(std::span<const Vec3> values);

}  // namespace cohort::python
