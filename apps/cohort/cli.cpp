// The command line (cohort/cli.hpp): flags, then one subcommand of commands.hpp.
#include "cohort/cli.hpp"

#include <CLI/CLI.hpp>
#include <iostream>
#include <utility>
#ifdef COHORT_DDS_EXECUTABLE
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <string_view>
#endif

#include "commands.hpp"
#include "load.hpp"
#include "suggest.hpp"
#ifdef COHORT_HAVE_DDS
#include "dds/dds_commands.hpp"
#endif

namespace {

// Bounds of the flags (README "Exit codes": outside them, exit 2 with the flag named).
constexpr int kMaxBenchSteps = 1'000'000;
constexpr int kMaxThreads = 1024;
constexpr int kMaxJobs = 256;
constexpr int kMaxSeeds = 1'000'000;

#ifdef COHORT_DDS_EXECUTABLE
// The DDS commands (world, agent, launch, keys, topics) live in a sibling executable, so that
// every other command starts without loading the DDS library and its chain of libraries (about
// 12 ms of CPU at every start, docs/performance.md). This one runs only the commands below; for
// anything else (a DDS command, help, a usage error) it becomes the sibling with the same argv,
// so those read exactly as from one program.
bool runs_here(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string_view word = argv[1];
  if (argc == 2 && word == "--version") return true;
  for (const std::string_view c :
       {"run", "sweep", "bench", "bench-one", "validate", "list", "laws", "plot"}) {
    if (word == c) return true;
  }
  return false;
}

// Replaces this process by the sibling; returns only when that failed (after saying so), and
// the command line is then read here, without the DDS commands.
void become_dds_executable(char** argv) {
  char self[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return;
  std::string path(self, static_cast<std::size_t>(n));
  path = path.substr(0, path.rfind('/') + 1) + COHORT_DDS_EXECUTABLE;
  execv(path.c_str(), argv);
  const int error = errno;
  cohort::cli::print_error("cannot start " + path + " (" + std::strerror(error) +
                           "): without it there are no DDS commands (world, agent, launch)");
}
#endif

int run(int argc, char** argv) {
#ifdef COHORT_DDS_EXECUTABLE
  if (!runs_here(argc, argv)) become_dds_executable(argv);
#endif
  CLI::App app{"cohort: distributed formation-containment control of robot swarms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cohort ") + COHORT_VERSION);

  app.add_subcommand("list", "List the built-in scenarios");
  app.add_subcommand("laws", "List the control laws this program knows, with their parameters");

  auto* validate =
      app.add_subcommand("validate", "Check a scenario and print its agents and graph");
  std::string validate_scenario;
  std::vector<std::string> validate_sets;
  validate->add_option("scenario", validate_scenario, "YAML file or built-in scenario name")
      ->required();
  validate->add_option("--set", validate_sets, "Override a value: KEY=VALUE (dotted path)");

  auto* run = app.add_subcommand("run", "Run a scenario and write its results");
  cohort::cli::RunOptions options;
  run->add_option("scenario", options.scenario, "YAML file or built-in scenario name")
      ->capture_default_str();
  run->add_option("--out", options.out_dir, "Output folder (default out/<scenario name>)");
  run->add_option("--set", options.overrides, "Override a value: KEY=VALUE (dotted path)");
  run->add_flag("--check", options.check, "Exit 1 unless every expectation of `expect:` holds");
  run->add_flag("--quiet", options.quiet, "Print nothing but errors");
  bool no_replay = false;
  run->add_flag("--no-replay", no_replay, "Write no replay.html (as --set output.replay=false)");
  run->add_flag("--plots", options.plots,
                "Also write the figures (PNG and PDF) into the run folder, as `cohort plot`");
  run->add_option("--format", options.format,
                  "csv: trajectory.csv, metrics.csv, agent_metrics.csv; hdf5: run.h5 instead "
                  "(the fast path for large runs); both")
      ->check(CLI::IsMember({"csv", "hdf5", "both"}))
      ->capture_default_str();
  run->add_option("--compression", options.compression,
                  "run.h5's deflate level, 0 (none: the fastest) to 9")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();

  auto* plot =
      app.add_subcommand("plot", "Write the figures of a finished run or sweep (PNG and PDF)");
  cohort::cli::PlotOptions plot_options;
  plot->add_option("run_dir", plot_options.run_dir, "A folder `cohort run` or `cohort sweep` wrote")
      ->required();
  plot->add_option("--out", plot_options.out_dir, "Write the figures here (default: RUN_DIR)");
  plot->add_option("--times", plot_options.times, "Snapshot times, s (default: chosen per run)")
      ->delimiter(',');
  auto* links =
      plot->add_flag("--links", plot_options.links, "Draw communication links everywhere");
  plot->add_flag("--no-links", plot_options.no_links, "Draw no communication links")
      ->excludes(links);
  plot->add_flag("--quiet", plot_options.quiet, "Do not list the files written");

  auto* bench = app.add_subcommand(
      "bench", "Time the step: the generated swarm field at growing N, or any scenario as written");
  cohort::cli::BenchOptions bench_options;
  const auto agents_range = CLI::Range(1L, static_cast<long>(cohort::kMaxAgents));
  const auto threads_range = CLI::Range(0, kMaxThreads);
  const auto steps_range = CLI::Range(1, kMaxBenchSteps);
  const auto warmup_range = CLI::Range(0, kMaxBenchSteps);
  bench->add_option("--agents", bench_options.agents, "Agent counts")
      ->capture_default_str()
      ->check(agents_range);
  bench->add_option("--threads", bench_options.threads, "Thread counts (0 = every core)")
      ->capture_default_str()
      ->check(threads_range);
  bench->add_option("--steps", bench_options.steps, "Timed steps")
      ->capture_default_str()
      ->check(steps_range);
  bench->add_option("--warmup", bench_options.warmup, "Untimed steps first")
      ->capture_default_str()
      ->check(warmup_range);
  bench
      ->add_option("--scenario", bench_options.scenario,
                   "Scenario: one with a generate: section is scaled to each --agents N, any other "
                   "timed as written")
      ->capture_default_str();
  bench->add_flag("--brute", bench_options.brute, "All-pairs neighbour search instead of the grid");
  bench->add_option("--set", bench_options.overrides, "Override a scenario value: KEY=VALUE");
  bench->add_flag("--json", bench_options.json, "Print one JSON array and nothing else");

  auto* sweep =
      app.add_subcommand("sweep", "Run a scenario over many seeds and total the outcomes");
  cohort::cli::SweepOptions sweep_options;
  sweep->add_option("scenario", sweep_options.scenario, "YAML file or built-in scenario name")
      ->required();
  sweep->add_option("--seeds", sweep_options.seeds, "How many seeds")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& v) {
            const bool whole = !v.empty() && v.size() <= 7 &&
                               v.find_first_not_of("0123456789") == std::string::npos;
            return whole && std::stol(v) >= 1 && std::stol(v) <= kMaxSeeds
                       ? std::string()
                       : "must be a whole number, at most " + std::to_string(kMaxSeeds) +
                             " and at least 1 (got " + v + ")";
          },
          "N in [1, " + std::to_string(kMaxSeeds) + "]", ""));
  sweep->add_option("--first-seed", sweep_options.first_seed, "The first seed")
      ->capture_default_str();
  sweep->add_option("--jobs", sweep_options.jobs, "Runs at once (0 = every core)")
      ->check(CLI::Range(0, kMaxJobs));
  sweep->add_option("--out", sweep_options.out_dir, "Folder for sweep.csv and totals.json");
  sweep->add_option("--set", sweep_options.overrides, "Override a value: KEY=VALUE");
  sweep->add_option("--grid", sweep_options.grid,
                    "A grid axis: KEY=V1,V2,... or KEY=START:STOP:STEP (any --set key; repeat "
                    "for a Cartesian grid)");

  // One configuration in this process (what `bench` runs in each child).
  auto* bench_one = app.add_subcommand("bench-one", "")->group("");
  long one_agents = 10000;
  int one_threads = 0;
  bench_one->add_option("--agents", one_agents)->check(agents_range);
  bench_one->add_option("--threads", one_threads)->check(threads_range);
  bench_one->add_option("--steps", bench_options.steps)->check(steps_range);
  bench_one->add_option("--warmup", bench_options.warmup)->check(warmup_range);
  bench_one->add_option("--scenario", bench_options.scenario);
  bench_one->add_flag("--brute", bench_options.brute);
  bench_one->add_option("--set", bench_options.overrides);

#ifdef COHORT_HAVE_DDS
  auto* dds_commands = cohort::cli::add_dds_commands(app);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    // A usage error: one line, like every other error, with the nearest command or option.
    if (const std::string hint = cohort::cli::usage_hint(app, argc, argv); !hint.empty()) {
      cohort::cli::print_error(hint);
    } else {
      cohort::cli::print_error(std::string(e.what()) + " (run with --help for the options)");
    }
    return cohort::cli::kExitBadInput;
  }

  if (no_replay) options.overrides.emplace_back("output.replay=false");
#ifdef COHORT_HAVE_DDS
  if (const int code = cohort::cli::dispatch_dds(app, dds_commands, argv[0]); code >= 0)
    return code;
#endif
  if (app.got_subcommand("list")) return cohort::cli::list_scenarios();
  if (app.got_subcommand("laws")) return cohort::cli::list_laws();
  if (app.got_subcommand("plot")) return cohort::cli::plot_run(plot_options);
  if (app.got_subcommand("bench")) return cohort::cli::bench(bench_options);
  if (app.got_subcommand("sweep")) return cohort::cli::sweep(sweep_options);
  if (app.got_subcommand("bench-one")) {
    return cohort::cli::bench_one(bench_options, one_agents, one_threads);
  }
  if (app.got_subcommand("validate")) {
    return cohort::cli::validate_scenario(validate_scenario, validate_sets);
  }
  return cohort::cli::run_scenario(options);
}

}  // namespace

// Every failure is an exit code and one line, never an abort: 2 bad input, 1 anything else.
int cohort::cli::main(int argc, char** argv) noexcept {
  return guarded([&] { return run(argc, argv); });
}

int cohort::cli::main(int argc, char** argv, std::vector<Law> laws) noexcept {
  return guarded([&] {
    for (Law& law : laws) register_law(std::move(law));
    return run(argc, argv);
  });
}
