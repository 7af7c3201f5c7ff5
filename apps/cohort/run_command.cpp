#include <chrono>
#include <filesystem>
#include <iostream>

#include "cohort/io/run_writer.hpp"
#include "cohort/io/summary.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "load.hpp"
#include "progress.hpp"

namespace cohort::cli {
namespace {

void print_summary(const Json& j) {
  const auto text = [](const Json& v) { return v.is_null() ? std::string("n/a") : v.dump(); };
  std::cout << j["scenario"].get<std::string>() << ": " << j["steps"] << " steps, " << j["sim_time"]
            << " s simulated in " << j["wall_time_s"].get<double>() << " s\n"
            << "  formation   final " << text(j["formation"]["final_error"]) << " m, max "
            << text(j["formation"]["max_error"]) << " m, settled at "
            << text(j["formation"]["settling_time"]) << " s\n"
            << "  containment " << j["containment"]["followers_inside"] << "/"
            << j["containment"]["followers"] << " inside, final "
            << text(j["containment"]["final_error"]) << " m\n"
            << "  safety      min margins obstacle " << text(j["safety"]["min_obstacle_margin"])
            << " m, agent " << text(j["safety"]["min_agent_margin"]) << " m; violations "
            << j["safety"]["obstacle_violations"] << "+" << j["safety"]["agent_violations"]
            << ", collisions " << j["safety"]["collisions"] << '\n';
  if (!j["mission"].is_null()) {
    std::cout << "  mission     " << (j["mission"]["success"].get<bool>() ? "success" : "failed")
              << ": " << j["mission"]["rescued"] << "/" << j["mission"]["lost"]
              << " lost robots home, phases";
    for (const auto& phase : j["mission"]["phases"]) {
      std::cout << ' ' << phase["name"].get<std::string>() << '@' << phase["t"].get<double>();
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
    const Model model = load_model(options.scenario, options.overrides);
    const std::filesystem::path out = options.out_dir.empty()
                                          ? std::filesystem::path("out") / model.spec.name
                                          : std::filesystem::path(options.out_dir);
    // Refuses an --out it may not write before anything runs (output_dir.hpp).
    RunWriter writer(out, model);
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
      print_summary(summary);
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
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::cli
