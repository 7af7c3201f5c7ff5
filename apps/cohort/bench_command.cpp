// cohort bench: the generated swarm field (scenarios/scale_swarms.yaml) at growing N, or any
// other scenario as written (the small end, timed the same way). Each (N, threads) runs in a
// child process of its own, so its peak resident memory is its own.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cohort/io/scenario_loader.hpp"
#include "cohort/simulation.hpp"
#include "commands.hpp"
#include "load.hpp"

namespace cohort::cli {
namespace {

using Json = nlohmann::ordered_json;

long resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * sysconf(_SC_PAGESIZE);
}

long peak_resident_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss * 1024L;  // kilobytes on Linux
}

std::string self_path() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  return n > 0 ? std::string(buffer, static_cast<std::size_t>(n)) : std::string("cohort");
}

// The child's standard output, or "" when it failed; `code` is its exit code (1 when it died).
std::string run_child(const std::string& command, int& code) {
  std::string out;
  code = 1;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  const int status = pclose(pipe);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (WIFEXITED(status)) code = WEXITSTATUS(status);
    return "";
  }
  code = 0;
  return out;
}

// A scenario with a `generate:` section is scaled to the requested N; any other runs as written.
bool generated(const ScenarioSpec& spec) { return spec.generate.swarms > 0; }

}  // namespace

int bench_one(const BenchOptions& o, long agents, int threads) {
  // main checks the flags; this keeps a direct call from dividing by zero steps or agents.
  if (agents < 1 || o.steps < 1 || o.warmup < 0 || threads < 0) {
    std::cerr << "error: bench needs --agents >= 1, --steps >= 1, --warmup >= 0 and --threads "
                 ">= 0, got "
              << agents << ", " << o.steps << ", " << o.warmup << " and " << threads << '\n';
    return 2;
  }
  try {
    const long before = resident_bytes();
    // N agents = swarms * (1 + leaders + followers) of the generated field.
    std::vector<Override> overrides;
    for (const std::string& text : o.overrides) overrides.push_back(parse_override(text));
    ScenarioSpec spec = load_scenario(o.scenario, overrides);
    if (generated(spec)) {
      const long per_swarm = 1 + spec.generate.leaders + spec.generate.followers;
      const long swarms = std::max(1L, (agents + per_swarm / 2) / per_swarm);
      overrides.push_back({"generate.swarms", std::to_string(swarms)});
      spec = load_scenario(o.scenario, overrides);
    }
    const Model model = compile(spec);
    Simulation sim(model, {threads, o.brute ? NeighbourSearch::kBrute : NeighbourSearch::kAuto});
    for (int k = 0; k < o.warmup; ++k) sim.step();
    const StepProfile before_profile = sim.profile();
    // A scenario as written ends at its duration: only the steps it still has are timed.
    std::vector<double> step_ns;
    step_ns.reserve(static_cast<std::size_t>(std::max(o.steps, 0)));
    for (int k = 0; k < o.steps && !sim.finished(); ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      sim.step();
      step_ns.push_back(
          std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    }
    if (step_ns.empty()) {
      std::cerr << "error: " << o.scenario << " ends within the " << o.warmup
                << " warm-up steps: nothing left to time (lower --warmup)\n";
      return 2;
    }
    std::sort(step_ns.begin(), step_ns.end());
    const double n = model.agent_count;
    const double timed = static_cast<double>(step_ns.size());
    const double median_step = step_ns[step_ns.size() / 2];
    const double median = median_step / n;
    const StepProfile& p = sim.profile();
    const double per = 1e9 / (n * timed);
    const long peak = peak_resident_bytes();
    const auto phases = [&](double scale) {
      return Json{{"index", (p.index - before_profile.index) * scale},
                  {"decide", (p.decide - before_profile.decide) * scale},
                  {"act", (p.act - before_profile.act) * scale},
                  {"measure", (p.measure - before_profile.measure) * scale}};
    };
    Json j = {{"scenario", model.spec.name},
              {"agents", model.agent_count},
              {"threads", sim.threads()},
              {"steps", step_ns.size()},
              {"brute", o.brute},
              {"ns_per_agent_step", median},
              {"agent_steps_per_s", 1e9 / median},
              {"ns_per_step", median_step},
              {"peak_rss_bytes", peak},
              {"bytes_per_agent", static_cast<double>(peak - before) / n},
              {"phase_ns_per_agent_step", phases(per)},
              {"phase_ns_per_step", phases(per * n)},
              {"obstacles", model.obstacle_geometry.size()},
              {"collisions", sim.record().safety.collisions.size()}};
    std::cout << j.dump() << '\n';
    return 0;
  } catch (...) {
    return report_current_exception();  // 2 for bad input, 1 for anything else, one line
  }
}

int bench(const BenchOptions& o) {
  Json results = Json::array();
  const std::string exe = self_path();
  // A scenario as written has its own N: one row per thread count, whatever --agents says.
  std::vector<long> counts = o.agents;
  try {
    std::vector<Override> overrides;
    for (const std::string& text : o.overrides) overrides.push_back(parse_override(text));
    const ScenarioSpec spec = load_scenario(o.scenario, overrides);
    if (!generated(spec)) {
      const Model model = compile(spec);
      if (model.steps <= o.warmup) {
        std::cerr << "error: " << o.scenario << " has " << model.steps << " steps, --warmup "
                  << o.warmup << " leaves nothing left to time (lower --warmup)\n";
        return 2;
      }
      counts = {static_cast<long>(model.agent_count)};
    }
  } catch (const ScenarioError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
  if (!o.json) {
    std::cout << std::left << std::setw(10) << "agents" << std::setw(8) << "threads" << std::setw(7)
              << "brute" << std::setw(14) << "ns/agent-step" << std::setw(18) << "agent-steps/s"
              << std::setw(12) << "peak RSS" << std::setw(13) << "bytes/agent"
              << "ns/step\n";
  }
  for (long n : counts) {
    for (int t : o.threads) {
      std::ostringstream cmd;
      cmd << '\'' << exe << "' bench-one --agents " << n << " --threads " << t << " --steps "
          << o.steps << " --warmup " << o.warmup << " --scenario '" << o.scenario << '\''
          << (o.brute ? " --brute" : "");
      for (const std::string& set : o.overrides) cmd << " --set '" << set << '\'';
      int code = 0;
      const std::string out = run_child(cmd.str(), code);
      if (out.empty()) {
        std::cerr << "error: the run with " << n << " agents and " << t << " threads failed\n";
        return code == 2 ? 2 : 1;  // bad input stays bad input (the child said which)
      }
      const Json j = Json::parse(out);
      results.push_back(j);
      if (!o.json) {
        std::cout << std::setw(10) << j["agents"].get<long>() << std::setw(8)
                  << j["threads"].get<int>() << std::setw(7) << (o.brute ? "yes" : "no")
                  << std::setw(14) << std::setprecision(4) << j["ns_per_agent_step"].get<double>()
                  << std::setw(18) << std::setprecision(4) << j["agent_steps_per_s"].get<double>()
                  << std::setw(12) << std::setprecision(4)
                  << j["peak_rss_bytes"].get<double>() / (1024.0 * 1024.0) << std::setw(13)
                  << std::setprecision(4) << j["bytes_per_agent"].get<double>()
                  << std::setprecision(4) << j["ns_per_step"].get<double>() << '\n';
        std::cout.flush();
      }
    }
  }
  if (o.json) std::cout << results.dump(2) << '\n';
  return 0;
}

}  // namespace cohort::cli
