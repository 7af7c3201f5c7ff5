// cohort sweep: one scenario over a grid of values times many seeds, in parallel; a row per run
// (sweep.csv) and the statistics per grid point (totals.json), docs/sweeps.md.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cohort/io/output_dir.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/io/sweep.hpp"
#include "commands.hpp"
#include "format.hpp"
#include "interrupt.hpp"
#include "load.hpp"

namespace cohort::cli {
namespace {

// One run: a grid point (the scenario with --set and the point's values) and the seed.
struct Task {
  std::size_t point = 0;
  std::vector<std::string> grid_values;
  std::uint64_t seed = 0;
};

// The scenario with the --set overrides and a grid point's values, read once per point: each
// seed then only compiles it (`--set seed=K` would read the YAML again for every run).
ScenarioSpec load_point(const std::string& scenario, const std::vector<std::string>& sets) {
  std::vector<Override> overrides;
  overrides.reserve(sets.size());
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  return load_scenario(scenario, overrides);
}

SweepRun run_task(const ScenarioSpec& point, const Task& task) {
  SweepRun out;
  out.grid_values = task.grid_values;
  out.seed = task.seed;
  try {
    ScenarioSpec spec = point;
    spec.seed = task.seed;
    const Model model = compile(std::move(spec));
    const auto start = std::chrono::steady_clock::now();
    Simulation sim(model, {1});
    while (!sim.finished() && interrupt_signal() == 0) sim.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.summary = summarize(sim, wall, interrupt_name());
    check_expectations(model.spec, out.summary);
  } catch (const std::exception& e) {
    out.summary = nullptr;
    out.error = e.what();
  }
  return out;
}

}  // namespace

int sweep(const SweepOptions& o) {
  try {
    std::vector<GridAxis> axes;
    for (const std::string& g : o.grid) {
      axes.push_back(parse_grid_axis(g));
      for (std::size_t a = 0; a + 1 < axes.size(); ++a) {
        if (axes[a].key == axes.back().key) {
          throw ScenarioError({"--grid " + g, 0, 0, axes.back().key},
                              "this key is already a grid axis; give all its values in one --grid");
        }
      }
    }
    const std::vector<std::vector<Override>> points = grid_points(axes);
    if (static_cast<double>(points.size()) * o.seeds > static_cast<double>(kMaxSweepRuns)) {
      throw ScenarioError({"--grid", 0, 0, ""},
                          std::to_string(points.size()) + " grid points times " +
                              std::to_string(o.seeds) + " seeds is more than " +
                              std::to_string(kMaxSweepRuns) + " runs");
    }
    // Fail early, with the usual message, if the scenario or a grid value is bad: every grid
    // point is loaded once (cheap next to running it).
    const ScenarioSpec base = load_point(o.scenario, o.overrides);
    const Model probe = compile(base);
    std::vector<Task> tasks;
    tasks.reserve(points.size() * static_cast<std::size_t>(o.seeds));
    std::vector<ScenarioSpec> point_specs;
    point_specs.reserve(points.size());
    for (const std::vector<Override>& point : points) {
      Task task;
      task.point = point_specs.size();
      std::vector<std::string> sets = o.overrides;
      for (const Override& v : point) {
        sets.push_back(v.path + "=" + v.value);
        task.grid_values.push_back(v.value);
      }
      if (point.empty()) {
        point_specs.push_back(base);
      } else {
        try {
          point_specs.push_back(load_point(o.scenario, sets));
          (void)compile(point_specs.back());
        } catch (const ScenarioError& e) {
          rethrow_as_grid_error(e, axes);
        }
      }
      for (int k = 0; k < o.seeds; ++k) {
        task.seed = o.first_seed + static_cast<std::uint64_t>(k);
        tasks.push_back(task);
      }
    }
    const std::filesystem::path dir =
        o.out_dir.empty() ? std::filesystem::path("out") / (probe.spec.name + "-sweep")
                          : std::filesystem::path(o.out_dir);
    OutputStaging output(dir);  // refuses an --out it may not write (output_dir.hpp)
    install_interrupt_handlers();

    // Each run writes only its own slot: the rows come out in task order for any --jobs.
    std::vector<SweepRun> runs(tasks.size());
    std::atomic<std::size_t> next{0};
    const int jobs =
        std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(jobs));
    for (int w = 0; w < jobs; ++w) {
      pool.emplace_back([&] {
        for (std::size_t k = next++; k < tasks.size() && interrupt_signal() == 0; k = next++) {
          runs[k] = run_task(point_specs[tasks[k].point], tasks[k]);
        }
      });
    }
    for (std::thread& t : pool) t.join();

    // After an interrupt, the runs it kept from starting are left out (their slots are empty).
    const bool interrupted = interrupt_signal() != 0;
    std::erase_if(runs, [](const SweepRun& r) { return r.summary.is_null() && r.error.empty(); });
    std::ofstream(output.dir() / "sweep.csv") << sweep_csv(sweep_table(axes, runs));
    Json totals = sweep_totals(probe.spec.name, axes, o.first_seed, o.seeds, runs);
    if (interrupted) {
      totals["status"] = "interrupted";
      totals["reason"] = std::string("interrupted by ") + interrupt_name();
    }
    std::ofstream(output.dir() / "totals.json") << totals.dump(2) << '\n';
    OutputManifest manifest;
    manifest.command = "sweep";
    manifest.scenario = probe.spec.name;
    manifest.seed = o.first_seed;
    manifest.status = interrupted ? "interrupted" : "completed";
    output.publish(manifest);
    if (interrupted) {
      std::cerr << "interrupted (" << interrupt_name() << "): " << runs.size() << " of "
                << tasks.size() << " runs in " << (dir / "sweep.csv").string() << '\n';
      return kInterruptedExit;
    }

    const long n = totals["runs"].get<long>();
    const long failed = totals["expectation_failures"].get<long>();
    const long errors = totals["errors"].get<long>();
    std::cout << probe.spec.name << ": " << n << " runs";
    if (!axes.empty())
      std::cout << " (" << points.size() << " grid points x " << o.seeds << " seeds)";
    std::cout << ", " << n - failed - errors << " met every expectation, " << failed << " did not, "
              << errors << " errors; " << totals["runs_with_violations"]
              << " runs with violations, " << totals["runs_with_collisions"]
              << " with collisions -> " << (dir / "sweep.csv").string() << '\n';
    // Per grid point: the success count and its interval, so the table reads at a glance.
    if (!axes.empty()) {
      for (const Json& p : totals["points"]) {
        std::string label;
        for (const auto& [key, value] : p["grid"].items()) {
          if (!label.empty()) label += ' ';
          label.append(key).append("=").append(value.is_string() ? value.get<std::string>()
                                                                 : value.dump());
        }
        std::cout << "  " << label << ": " << p["successes"] << "/" << p["runs"]
                  << " succeeded (95 % interval " << sig(p["success_interval"][0].get<double>())
                  << " to " << sig(p["success_interval"][1].get<double>()) << ")\n";
      }
    }
    return 0;
  } catch (...) {
    return report_current_exception();  // the shared exit-code policy (load.hpp)
  }
}

}  // namespace cohort::cli
