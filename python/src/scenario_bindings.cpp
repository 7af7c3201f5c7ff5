// cohort.Scenario and cohort.builtin_scenarios(): loading goes through the library's own loader
// and compile(), exactly as `cohort run` does, so a scenario fails here as it fails there.
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "scenario.hpp"

namespace cohort::python {
namespace {

// The text an override value stands for, as `--set KEY=VALUE` would spell it: a str as it is
// (parsed as YAML, like the command line), anything else as JSON (a subset of YAML), numpy
// values through tolist().
std::string override_text(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  py::object plain = py::reinterpret_borrow<py::object>(value);
  if (py::hasattr(plain, "tolist")) plain = plain.attr("tolist")();
  return py::module_::import("json").attr("dumps")(plain).cast<std::string>();
}

// A dict {dotted path: value}, or a list of "KEY=VALUE" strings as on the command line.
std::vector<Override> to_overrides(const py::object& overrides) {
  std::vector<Override> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    const auto d = overrides.cast<py::dict>();
    out.reserve(d.size());
    for (const auto& [key, value] : d) {
      if (!py::isinstance<py::str>(key)) throw py::type_error("override keys must be str");
      out.push_back({key.cast<std::string>(), override_text(value)});
    }
    return out;
  }
  if (py::isinstance<py::str>(overrides)) {
    throw py::type_error("overrides must be a dict or a list of \"KEY=VALUE\" strings");
  }
  for (const py::handle item : overrides) {
    if (!py::isinstance<py::str>(item)) {
      throw py::type_error("overrides must be a dict or a list of \"KEY=VALUE\" strings");
    }
    out.push_back(parse_override(item.cast<std::string>()));
  }
  return out;
}

PyScenario compiled(ScenarioSpec spec) {
  // Outside the GIL: a generated lattice of a million agents compiles in seconds. The Model is
  // built in place (new from the prvalue, no move): its formation groups point into its own
  // spec, which a move would leave behind.
  py::gil_scoped_release release;
  return {std::shared_ptr<const Model>(new Model(compile(std::move(spec))))};
}

PyScenario load(const std::string& path_or_name, const py::object& overrides) {
  const std::vector<Override> sets = to_overrides(overrides);
  return compiled(load_scenario(path_or_name, sets));
}

PyScenario from_yaml(const std::string& text, const std::string& source,
                     const py::object& overrides) {
  const std::vector<Override> sets = to_overrides(overrides);
  return compiled(load_scenario_text(text, source, sets));
}

PyScenario from_dict(const py::dict& d, const py::object& overrides) {
  // JSON is YAML: the dict goes through the same loader, one key per line so that a message's
  // line number points at the offending key in this text (Scenario.dict_text shows it).
  const py::object json = py::module_::import("json");
  py::object plain_default = py::cpp_function([](const py::handle& v) -> py::object {
    if (py::hasattr(v, "tolist")) return v.attr("tolist")();
    throw py::type_error("cannot put a " + py::str(py::type::of(v)).cast<std::string>() +
                         " into a scenario");
  });
  const auto text = json.attr("dumps")(d, py::arg("indent") = 2, py::arg("default") = plain_default)
                        .cast<std::string>();
  return from_yaml(text, "<dict>", overrides);
}

std::vector<std::string> role_names(const Model& m) {
  std::vector<std::string> out;
  out.reserve(m.agents.size());
  for (const AgentParams& a : m.agents) out.emplace_back(to_string(a.role));
  return out;
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<PyScenario>(m, "Scenario", R"doc(
A scenario, loaded and compiled: immutable, and shared by every Simulation made from it.

Make one with Scenario.load (a YAML file or a built-in name), Scenario.from_dict or
Scenario.from_yaml; each validates the whole scenario as `cohort validate` does and raises
ScenarioError naming the file, line, column and key of the first problem.
)doc")
      .def_static("load", &load, py::arg("path_or_builtin_name"), py::arg("overrides") = py::none(),
                  R"doc(
Loads a scenario file (.yaml/.yml) or a built-in scenario by name (see builtin_scenarios()).

overrides: a dict {dotted path: value}, the same as the command line's `--set KEY=VALUE`
(e.g. {"controller.k_f": 2, "seed": 7, "agents.L1.start": [1, 2]}); a str value is parsed as YAML
like the command line's, any other value is written as JSON. A list of "KEY=VALUE" strings is
accepted too. Raises ScenarioError.
)doc")
      .def_static("from_yaml", &from_yaml, py::arg("text"), py::arg("source") = "<string>",
                  py::arg("overrides") = py::none(), R"doc(
Loads a scenario from YAML text; `source` names it in error messages. Raises ScenarioError.
)doc")
      .def_static("from_dict", &from_dict, py::arg("d"), py::arg("overrides") = py::none(), R"doc(
Loads a scenario from a dict with the structure of the YAML format (docs/scenarios.md), e.g.
{"name": "two", "duration": 5, "agents": [{"id": "L", "role": "leader", ...}, ...]}.
The dict is written as indented JSON (a subset of YAML) and read by the same loader, so error
messages name "<dict>" and a line of that text. Raises ScenarioError.
)doc")
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.model->spec.name; }, "The scenario's name.")
      .def_property_readonly(
          "description", [](const PyScenario& s) { return s.model->spec.description; },
          "Its one-line description.")
      .def_property_readonly(
          "source", [](const PyScenario& s) { return s.model->spec.source; },
          "The file (or built-in path) it was read from.")
      .def_property_readonly(
          "seed", [](const PyScenario& s) { return s.model->spec.seed; }, "The random seed.")
      .def_property_readonly(
          "dt", [](const PyScenario& s) { return s.model->spec.dt; }, "The time step, s.")
      .def_property_readonly(
          "duration", [](const PyScenario& s) { return s.model->spec.duration; },
          "The simulated duration, s.")
      .def_property_readonly(
          "steps", [](const PyScenario& s) { return s.model->steps; },
          "Steps of a full run (duration / dt).")
      .def_property_readonly(
          "agent_count", [](const PyScenario& s) { return s.model->agent_count; },
          "Agents, generated ones and virtual targets included.")
      .def_property_readonly(
          "ids", [](const PyScenario& s) { return s.model->ids.to_vector(); },
          "Agent ids, in agent order.")
      .def_property_readonly(
          "roles", [](const PyScenario& s) { return role_names(*s.model); },
          "Agent roles (\"leader\", \"follower\", \"target\"), in agent order.")
      .def(
          "resolved_yaml", [](const PyScenario& s) { return to_resolved_yaml(s.model->spec); },
          "The scenario with every value written out, defaults included "
          "(what a run writes as scenario.resolved.yaml).")
      .def("__repr__", [](const PyScenario& s) {
        return "<cohort.Scenario " + s.model->spec.name + ": " +
               std::to_string(s.model->agent_count) + " agents, " + std::to_string(s.model->steps) +
               " steps>";
      });

  m.def(
      "builtin_scenarios",
      [] {
        py::dict out;
        for (const BuiltinScenario& b : builtin_scenarios()) {
          std::string description;
          try {
            description = load_scenario_text(b.text, b.path).description;
          } catch (const ScenarioError& e) {
            description = std::string("(does not load: ") + e.what() + ")";
          }
          out[py::str(b.name)] = description;
        }
        return out;
      },
      R"doc(
The scenarios compiled into the library, as a dict {name: one-line description} sorted by name
(what `cohort list` prints). Any name loads with Scenario.load(name).
)doc");
}

}  // namespace cohort::python
