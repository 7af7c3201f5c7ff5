// cohort sweep: one scenario over many seeds, in parallel; a row per run and the totals.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cohort/io/output_dir.hpp"
#include "cohort/io/summary.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "load.hpp"

namespace cohort::cli {
namespace {

// The summary's scalar values by dotted path, in the summary's order (lists are left out).
void flatten(const Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, Json>>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object()) {
      flatten(*it, key, out);
    } else if (!it->is_array()) {
      out.emplace_back(key, *it);
    }
  }
}

std::string cell(const Json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

struct Outcome {
  Json summary;
  std::string error;  // the run could not be made (bad --set for this seed) or failed
};

Outcome run_seed(const SweepOptions& o, std::uint64_t seed) {
  Outcome out;
  try {
    std::vector<std::string> sets = o.overrides;
    sets.push_back("seed=" + std::to_string(seed));
    const Model model = load_model(o.scenario, sets);
    const auto start = std::chrono::steady_clock::now();
    Simulation sim(model, {1});
    while (!sim.finished() && interrupt_signal() == 0) sim.step();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.summary = summarize(sim, wall, interrupt_name());
    check_expectations(model.spec, out.summary);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  return out;
}

}  // namespace

int sweep(const SweepOptions& o) {
  try {
    // Fail early, with the usual message, if the scenario itself is bad.
    const Model probe = load_model(o.scenario, o.overrides);
    const std::filesystem::path dir =
        o.out_dir.empty() ? std::filesystem::path("out") / (probe.spec.name + "-sweep")
                          : std::filesystem::path(o.out_dir);
    OutputStaging output(dir);  // refuses an --out it may not write (output_dir.hpp)
    install_interrupt_handlers();

    std::vector<Outcome> outcomes(static_cast<std::size_t>(o.seeds));
    std::atomic<int> next{0};
    const int jobs =
        std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(jobs));
    for (int w = 0; w < jobs; ++w) {
      pool.emplace_back([&] {
        for (int k = next++; k < o.seeds && interrupt_signal() == 0; k = next++) {
          outcomes[static_cast<std::size_t>(k)] =
              run_seed(o, o.first_seed + static_cast<std::uint64_t>(k));
        }
      });
    }
    for (std::thread& t : pool) t.join();

    // Columns: the first completed run's summary, flattened.
    std::vector<std::string> columns;
    for (const Outcome& r : outcomes) {
      if (r.error.empty()) {
        std::vector<std::pair<std::string, Json>> flat;
        flatten(r.summary, "", flat);
        for (const auto& [key, value] : flat) columns.push_back(key);
        break;
      }
    }
    std::ofstream csv(output.dir() / "sweep.csv");
    csv << "seed";
    for (const std::string& c : columns) {
      if (c != "seed") csv << ',' << c;
    }
    csv << ",sweep_error\n";
    long failed = 0, errors = 0, obstacle_violations = 0, agent_violations = 0, collisions = 0;
    long violating_runs = 0, colliding_runs = 0, done = 0;
    for (std::size_t k = 0; k < outcomes.size(); ++k) {
      const Outcome& r = outcomes[k];
      if (r.summary.is_null() && r.error.empty()) continue;  // an interrupt kept it from starting
      ++done;
      csv << o.first_seed + k;
      std::vector<std::pair<std::string, Json>> flat;
      if (r.error.empty()) flatten(r.summary, "", flat);
      for (const std::string& c : columns) {
        if (c == "seed") continue;
        const auto it =
            std::find_if(flat.begin(), flat.end(), [&](const auto& p) { return p.first == c; });
        csv << ',' << (it == flat.end() ? "" : cell(it->second));
      }
      std::string error = r.error;
      std::replace(error.begin(), error.end(), ',', ';');
      csv << ',' << error << '\n';
      if (!r.error.empty()) {
        ++errors;
        continue;
      }
      const Json& s = r.summary;
      if (!s["expect"]["passed"].get<bool>()) ++failed;
      const long ov = s["safety"]["obstacle_violations"].get<long>();
      const long av = s["safety"]["agent_violations"].get<long>();
      const long co = s["safety"]["collisions"].get<long>();
      obstacle_violations += ov;
      agent_violations += av;
      collisions += co;
      violating_runs += (ov + av) > 0 ? 1 : 0;
      colliding_runs += co > 0 ? 1 : 0;
    }
    const Json totals = {{"scenario", probe.spec.name},
                         {"runs", o.seeds},
                         {"first_seed", o.first_seed},
                         {"errors", errors},
                         {"expectation_failures", failed},
                         {"obstacle_violations", obstacle_violations},
                         {"agent_violations", agent_violations},
                         {"runs_with_violations", violating_runs},
                         {"collisions", collisions},
                         {"runs_with_collisions", colliding_runs}};
    Json totals_out = totals;
    if (interrupt_signal() != 0) {
      totals_out["status"] = "interrupted";
      totals_out["reason"] = std::string("interrupted by ") + interrupt_name();
      totals_out["runs"] = done;
    }
    std::ofstream(output.dir() / "totals.json") << totals_out.dump(2) << '\n';
    csv.close();
    OutputManifest manifest;
    manifest.command = "sweep";
    manifest.scenario = probe.spec.name;
    manifest.seed = o.first_seed;
    manifest.status = interrupt_signal() != 0 ? "interrupted" : "completed";
    output.publish(manifest);
    if (interrupt_signal() != 0) {
      std::cerr << "interrupted (" << interrupt_name() << "): " << done << " of " << o.seeds
                << " runs in " << (dir / "sweep.csv").string() << '\n';
      return kInterruptedExit;
    }
    std::cout << probe.spec.name << ": " << o.seeds << " runs, " << o.seeds - failed - errors
              << " met every expectation, " << failed << " did not, " << errors << " errors; "
              << violating_runs << " runs with violations, " << colliding_runs
              << " with collisions -> " << (dir / "sweep.csv").string() << '\n';
    return 0;
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace cohort::cli
