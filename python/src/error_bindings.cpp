// ScenarioError: the C++ exception arrives in Python as cohort.ScenarioError with the same message
// ("file:line:col: key: message") and its location as attributes; OutputError as
// cohort.OutputError.
#include "bindings.hpp"
#include "cohort/error.hpp"
#include "cohort/io/output_dir.hpp"

namespace cohort::python {

void bind_errors(py::module_& m) {
  // A heap-allocated exception type that lives as long as the module (pybind11's idiom).
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  scenario_error.attr("__doc__") =
      "A scenario that cannot be used as written (raised by Scenario.load, Scenario.from_dict,\n"
      "Scenario.from_yaml). str(e) is the library's message, \"file:line:col: key: message\";\n"
      "the attributes file, line, column (1-based, 0 when the value has no file position), key\n"
      "(the dotted key path) and message (the text after the key) give its parts.\n"
      "A subclass of ValueError.";
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_FileExistsError);
  output_error.attr("__doc__") =
      "A folder that may not take an output (raised by Simulation.write and cohort.plot before\n"
      "anything is written): a file, a device, a symbolic link, a folder with other content and "
      "no\n"
      "cohort manifest, the current folder. str(e) names the path and what would do instead.\n"
      "A subclass of FileExistsError.";
  // pybind11 takes a plain function pointer of exactly this signature.
  // NOLINTNEXTLINE(performance-unnecessary-value-param)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      py::object error = py::handle(scenario_error.ptr())(e.what());
      error.attr("file") = e.where().file;
      error.attr("line") = e.where().line;
      error.attr("column") = e.where().column;
      error.attr("key") = e.where().key;
      error.attr("message") = e.message();
      PyErr_SetObject(scenario_error.ptr(), error.ptr());
    } catch (const OutputError& e) {
      PyErr_SetString(output_error.ptr(), e.what());
    }
  });
}

}  // namespace cohort::python
