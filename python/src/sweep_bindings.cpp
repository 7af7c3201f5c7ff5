// The library's side of cohort.sweep (python/cohort/_sweep.py): one run of a study exactly as
// `cohort sweep` makes it, the grid from its text, and the rows and totals (io/sweep.hpp), so a
// study from Python gives the CLI's numbers. Where the runs happen (threads, a Dask cluster) is
// the Python side's.
#include <pybind11/stl.h>

#include <chrono>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "cohort/io/scenario_loader.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/io/sweep.hpp"
#include "cohort/simulation.hpp"

namespace cohort::python {
namespace {

// One run: the scenario by name or path (`text` empty) or as YAML text named `source`, with
// `sets` ("KEY=VALUE", the seed among them). Returns (summary as JSON text, "") or ("", error):
// a run that cannot be made is a row with its error, as in the CLI.
std::tuple<std::string, std::string> run_one(const std::string& scenario, const std::string& text,
                                             const std::vector<std::string>& sets) {
  py::gil_scoped_release release;
  try {
    std::vector<Override> overrides;
    overrides.reserve(sets.size());
    for (const std::string& s : sets) overrides.push_back(parse_override(s));
    const Model model = compile(text.empty() ? load_scenario(scenario, overrides)
                                             : load_scenario_text(text, scenario, overrides));
    const auto start = std::chrono::steady_clock::now();
    Simulation sim(model, {1});
    sim.run();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Json summary = summarize(sim, wall);
    check_expectations(model.spec, summary);
    return {summary.dump(), ""};
  } catch (const std::exception& e) {
    return {"", e.what()};
  }
}

// Checks that the scenario loads with these overrides; raises ScenarioError naming `--grid` for
// a grid value (the first bad one), as the CLI refuses a study before it runs.
void check_point(const std::string& scenario, const std::string& text,
                 const std::vector<std::string>& sets,
                 const std::vector<std::pair<std::string, std::vector<std::string>>>& axes) {
  std::vector<GridAxis> grid;
  grid.reserve(axes.size());
  for (const auto& [key, values] : axes) grid.push_back({key, values});
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  try {
    (void)compile(text.empty() ? load_scenario(scenario, overrides)
                               : load_scenario_text(text, scenario, overrides));
  } catch (const ScenarioError& e) {
    rethrow_as_grid_error(e, grid);
  }
}

// Rows and totals of finished runs: runs are (grid values, seed, summary JSON text or "", error).
py::dict tables(const std::string& name,
                const std::vector<std::pair<std::string, std::vector<std::string>>>& axes,
                std::uint64_t first_seed, long seeds,
                const std::vector<std::tuple<std::vector<std::string>, std::uint64_t, std::string,
                                             std::string>>& runs) {
  std::vector<GridAxis> grid;
  grid.reserve(axes.size());
  for (const auto& [key, values] : axes) grid.push_back({key, values});
  std::vector<SweepRun> rows;
  rows.reserve(runs.size());
  for (const auto& [values, seed, summary, error] : runs) {
    rows.push_back({values, seed, summary.empty() ? Json(nullptr) : Json::parse(summary), error});
  }
  const SweepTable table = sweep_table(grid, rows);
  py::list out_rows;
  for (const std::vector<Json>& row : table.rows) {
    py::list cells;
    for (const Json& cell : row) cells.append(to_python(cell));
    out_rows.append(cells);
  }
  py::dict out;
  out["columns"] = table.columns;
  out["rows"] = out_rows;
  out["csv"] = sweep_csv(table);
  const Json totals = sweep_totals(name, grid, first_seed, seeds, rows);
  out["totals"] = to_python(totals);
  out["totals_json"] = totals.dump(2) + "\n";
  return out;
}

}  // namespace

void bind_sweep(py::module_& m) {
  m.def("_sweep_run", &run_one, py::arg("scenario"), py::arg("text"), py::arg("sets"));
  m.def("_sweep_check", &check_point, py::arg("scenario"), py::arg("text"), py::arg("sets"),
        py::arg("axes"));
  m.def("_sweep_tables", &tables, py::arg("name"), py::arg("axes"), py::arg("first_seed"),
        py::arg("seeds"), py::arg("runs"));
  m.def(
      "_parse_grid_axis",
      [](const std::string& text) {
        const GridAxis a = parse_grid_axis(text);
        return std::make_pair(a.key, a.values);
      },
      py::arg("text"));
}

}  // namespace cohort::python
