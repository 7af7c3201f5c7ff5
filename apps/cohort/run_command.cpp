#include <chrono>
#include <filesystem>
#include <iostream>

#include "cohort/io/run_writer.hpp"
#include "cohort/io/summary.hpp"
#include "commands.hpp"
#include "format.hpp"
#include "interrupt.hpp"
#include "load.hpp"
#include "progress.hpp"

namespace cohort::cli {
namespace {

// What a person reads after a run: 3 significant digits with units, times on the step grid, each
// "none" said with its meaning, lines only for what the scenario has (summary.json keeps it all).
void print_summary(const Json& j, const ScenarioSpec& spec) {
  const double dt = j["dt"].get<double>();
  const auto metres = [](const Json& v) { return sig(v.get<double>()) + " m"; };
  const auto time = [dt](const Json& v) { return step_time(v.get<double>(), dt); };
  std::cout << j["scenario"].get<std::string>() << ": " << j["steps"] << " steps, "
            << time(j["sim_time"]) << " s simulated in " << sig(j["wall_time_s"].get<double>())
            << " s\n";
  const Json& f = j["formation"];
  if (f["slots"].get<long>() > 0) {
    const std::string tolerance = sig(spec.metrics.settling_tolerance) + " m";
    std::cout << "  formation   error final " << metres(f["final_error"]) << ", max "
              << metres(f["max_error"]) << ", "
              << (f["settling_time"].is_null()
                      ? "never settled within " + tolerance
                      : "settled within " + tolerance + " at " + time(f["settling_time"]) + " s")
              << '\n';
  }
  const Json& c = j["containment"];
  if (c["followers"].get<long>() > 0) {
    std::cout << "  containment " << c["followers_inside"] << "/" << c["followers"]
              << " followers inside their leaders' hull, distance to it at the end "
              << (c["final_error"].is_null() ? std::string("unknown (no leader heard)")
                                             : metres(c["final_error"]))
              << '\n';
  }
  const Json& s = j["safety"];
  std::cout << "  safety      min margin to obstacles "
            << (s["min_obstacle_margin"].is_null() ? std::string("- (no obstacles)")
                                                   : metres(s["min_obstacle_margin"]))
            << ", between agents "
            << (s["min_agent_margin"].is_null() ? std::string("- (one agent)")
                                                : metres(s["min_agent_margin"]))
            << "\n              inside the margin d_safe: " << s["obstacle_violations"]
            << " agent-obstacle pairs, " << s["agent_violations"] << " agent pairs; collisions "
            << s["collisions"] << '\n';
  if (s["filter_relaxed"].get<long>() > 0) {
    std::cout
        << "              the filter found no command that keeps (5)-(6) for "
        << s["filter_relaxed"]
        << " agent-steps and took the one that falls short by the least (safety.infeasible)\n";
  }
  if (!j["mission"].is_null()) {
    std::cout << "  mission     " << (j["mission"]["success"].get<bool>() ? "success" : "failed")
              << ": " << j["mission"]["rescued"] << "/" << j["mission"]["lost"]
              << " lost robots home; phases";
    for (const auto& phase : j["mission"]["phases"]) {
      std::cout << ' ' << phase["name"].get<std::string>() << " at " << time(phase["t"]) << " s"
                << (&phase == &j["mission"]["phases"].back() ? "" : ",");
    }
    std::cout << '\n';
  }
  if (!j["faults"].is_null()) {
    std::cout << "  faults      " << j["faults"]["injected"] << " injected, "
              << j["faults"]["detected"] << " detected, " << j["faults"]["reconfigurations"]
              << " reconfigurations\n";
  }
  if (j["navigation"]["agents_with_goal"].get<int>() > 0) {
    std::cout << "  navigation  " << j["navigation"]["reached"] << "/"
              << j["navigation"]["agents_with_goal"] << " reached their goal\n";
  }
}

}  // namespace

int run_scenario(const RunOptions& options) {
  try {
    const OutputFormat format = parse_output_format(options.format).value_or(OutputFormat::kCsv);
    if (format != OutputFormat::kCsv && !hdf5_available()) {
      print_error("--format " + options.format +
                  ": this cohort was built without HDF5 (install libhdf5-dev and configure with "
                  "-DCOHORT_WITH_HDF5=ON); use --format csv");
      return kExitBadInput;
    }
    const Model model = load_model(options.scenario, options.overrides);
    const std::filesystem::path out = options.out_dir.empty()
                                          ? std::filesystem::path("out") / model.spec.name
                                          : std::filesystem::path(options.out_dir);
    // Refuses an --out it may not write before anything runs (output_dir.hpp).
    RunWriter writer(out, model, "run", format, options.compression);
    install_interrupt_handlers();
    const auto start = std::chrono::steady_clock::now();
    Simulation sim(model);
    writer.record(sim);
    Progress progress(model.steps, model.spec.duration, options.quiet);
    // A signal is looked at between steps: the step in progress finishes and is written.
    while (!sim.finished() && interrupt_signal() == 0) {
      sim.step();
      if (sim.failed()) break;
      writer.record(sim);
      progress.update(sim.state().step, sim.state().t);
    }
    progress.finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Whatever the end, the folder is written; its summary's status says which end it was.
    Json summary = summarize(sim, wall, interrupt_name());
    const std::vector<std::string> failures = check_expectations(model.spec, summary);
    writer.commit(summary, to_resolved_yaml(model.spec));
    const std::string status = summary["status"].get<std::string>();
    if (status == "failed") {
      std::cerr << "error: " << model.spec.source << ": the simulation stopped: " << sim.error()
                << " (what it did is in " << out.string() << ")\n";
      return 1;
    }
    if (status == "interrupted") {
      std::cerr << "interrupted (" << interrupt_name() << ") at t = " << sim.state().t
                << " s: what was simulated is in " << out.string() << '\n';
      return kInterruptedExit;
    }
    if (!options.quiet) {
      print_summary(summary, model.spec);
      std::cout << "  results in " << out.string() << '\n';
    }
    if (options.plots) {
      PlotOptions plot;
      plot.run_dir = out.string();
      plot.quiet = options.quiet;
      if (const int code = plot_run(plot); code != 0) return code;
    }
    if (options.check) {
      for (const std::string& f : failures) std::cerr << "expectation failed: " << f << '\n';
      if (!failures.empty()) return 1;
      if (!options.quiet) std::cout << "  every expectation held\n";
    }
    return 0;
  } catch (...) {
    return report_current_exception();  // the shared exit-code policy (load.hpp)
  }
}

}  // namespace cohort::cli
