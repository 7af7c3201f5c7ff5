#pragma once
// The CLI's subcommands; each is a thin layer over the library and returns the process exit code:
// 0 done, 1 an expectation failed (run --check) or the run failed, 2 bad input or usage.

#include <cstdint>
#include <string>
#include <vector>

namespace cohort::cli {

inline constexpr const char* kDefaultScenario = "rescue_mission";

struct RunOptions {
  std::string scenario = kDefaultScenario;
  std::string out_dir;  // "" = out/<scenario name>
  std::vector<std::string> overrides;
  bool check = false;
  bool quiet = false;
  bool plots = false;          // make the figures into the run folder at the end (plot_run)
  int compression = 1;         // run.h5's deflate level, 0-9 (0: none)
  std::string format = "csv";  // csv | hdf5 | both (OutputFormat, run_writer.hpp)
};

struct PlotOptions {
  std::string run_dir;
  std::string out_dir;        // "" = the run folder
  std::vector<double> times;  // snapshot times, s; empty = the script's choice
  bool links = false;         // communication links in every scene figure
  bool no_links = false;      // in none
  bool quiet = false;         // do not list the files written
};

struct BenchOptions {
  std::vector<long> agents{10000, 100000, 1000000};
  std::vector<int> threads{1, 0};  // 0 = every core
  int steps = 20;
  int warmup = 3;
  bool brute = false;
  bool json = false;
  std::string scenario = "scale_swarms";
  std::vector<std::string> overrides;  // --set KEY=VALUE on the scenario
};

struct SweepOptions {
  std::string scenario;
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int jobs = 0;         // 0 = every core
  std::string out_dir;  // "" = out/<scenario>-sweep
  std::vector<std::string> overrides;
  std::vector<std::string> grid;  // --grid KEY=V1,V2,... or KEY=START:STOP:STEP, one per axis
};

int list_scenarios();
// The registered control laws and their parameter tables (control/law.hpp).
int list_laws();
int sweep(const SweepOptions& options);
int bench(const BenchOptions& options);
int bench_one(const BenchOptions& options, long agents, int threads);
int validate_scenario(const std::string& scenario, const std::vector<std::string>& overrides);
int run_scenario(const RunOptions& options);
// Runs the figure script (plot/cohort_figures.py) on a finished run folder: 2 when the folder is
// not a run's, or Python, matplotlib or the script is missing; 1 when the script fails.
int plot_run(const PlotOptions& options);

}  // namespace cohort::cli
