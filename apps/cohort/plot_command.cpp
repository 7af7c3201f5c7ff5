// `cohort plot RUN_DIR` and `cohort run ... --plots`: the figures of a finished run, made by the
// matplotlib script plot/cohort_figures.py (docs/figures.md) run with /usr/bin/python3 or
// $COHORT_PYTHON. The build copies the script to <build>/share/cohort/, next to bin/.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string_view>
#include <system_error>

#include "cohort/io/output_dir.hpp"
#include "commands.hpp"

extern char** environ;

namespace cohort::cli {
namespace fs = std::filesystem;

namespace {

constexpr const char* kRunScript = "cohort_figures.py";
constexpr const char* kSweepScript = "cohort_sweep_figures.py";  // a sweep folder's figures

// Where a figure script is: next to the binary (<prefix>/share/cohort, the build copies it
// there), else where the package was installed (a user's own CLI over cohort::cli), else in the
// source tree the library was built from (plot/, beside cohort_figures.py).
fs::path find_script(const char* name, std::vector<fs::path>& tried) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) tried.push_back(exe.parent_path().parent_path() / "share" / "cohort" / name);
#ifdef COHORT_FIGURES_INSTALLED
  tried.push_back(fs::path(COHORT_FIGURES_INSTALLED) / name);
#endif
#ifdef COHORT_FIGURES_SOURCE
  tried.push_back(fs::path(COHORT_FIGURES_SOURCE).parent_path() / name);
#endif
  for (const fs::path& p : tried) {
    if (fs::is_regular_file(p, ec)) return p;
  }
  return {};
}

// Runs argv[0] with argv and waits; stdout to /dev/null when quiet. Returns the exit status,
// or -1 with `error` set when it could not be started, or 128 + signal.
int run_process(const std::vector<std::string>& args, bool quiet, std::string& error) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::cout.flush();
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) {
    error = std::strerror(started);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = std::strerror(errno);
      return -1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

int plot_run(const PlotOptions& options) {
  const fs::path run_dir(options.run_dir);
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec)) {
    std::cerr << "error: " << options.run_dir << ": no such run folder\n";
    return 2;
  }
  // A sweep folder (cohort sweep): its own figures, docs/sweeps.md.
  const bool is_sweep = !fs::is_regular_file(run_dir / "summary.json", ec) &&
                        fs::is_regular_file(run_dir / "sweep.csv", ec);
  if (is_sweep && !fs::is_regular_file(run_dir / "totals.json", ec)) {
    std::cerr << "error: " << options.run_dir
              << " is not a finished sweep folder: no totals.json (make one with: cohort sweep "
                 "SCENARIO --out DIR)\n";
    return 2;
  }
  // The trajectory and metrics as CSV or as run.h5 (--format hdf5); the script reads either.
  const bool h5 = fs::is_regular_file(run_dir / "run.h5", ec);
  for (const char* name : {"summary.json", "metrics.csv", "trajectory.csv"}) {
    if (h5 && std::string_view(name) != "summary.json") continue;
    if (!is_sweep && !fs::is_regular_file(run_dir / name, ec)) {
      std::cerr << "error: " << options.run_dir << " is not a finished run folder: no " << name
                << " (make one with: cohort run SCENARIO --out DIR, or a sweep folder with "
                   "cohort sweep SCENARIO --out DIR)\n";
      return 2;
    }
  }
  std::vector<fs::path> tried;
  const char* script_name = is_sweep ? kSweepScript : kRunScript;
  const fs::path script = find_script(script_name, tried);
  if (script.empty()) {
    std::cerr << "error: the figure script " << script_name << " is not installed; looked in:\n";
    for (const fs::path& p : tried) std::cerr << "  " << p.string() << '\n';
    return 2;
  }
  // The figures are made in a staging folder of this process and moved into the run folder (or
  // --out) by the output rules: added to a run's manifest, never over files cohort did not write.
  const fs::path target = options.out_dir.empty() ? run_dir : fs::path(options.out_dir);
  std::unique_ptr<OutputStaging> output;
  try {
    output = std::make_unique<OutputStaging>(target);
  } catch (const std::runtime_error& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  }
  const char* python_env = std::getenv("COHORT_PYTHON");
  const std::string python =
      python_env != nullptr && *python_env != '\0' ? python_env : "/usr/bin/python3";

  if (is_sweep && (!options.times.empty() || options.links || options.no_links)) {
    std::cerr << "error: --times, --links and --no-links are for a run folder; " << options.run_dir
              << " is a sweep\n";
    return 2;
  }
  std::vector<std::string> args{python, script.string(), options.run_dir, "--out",
                                output->dir().string()};
  if (!options.times.empty()) {
    std::ostringstream times;
    for (std::size_t k = 0; k < options.times.size(); ++k) {
      times << (k > 0 ? "," : "") << options.times[k];
    }
    args.insert(args.end(), {"--times", times.str()});
  }
  if (options.links) args.emplace_back("--links");
  if (options.no_links) args.emplace_back("--no-links");

  // matplotlib takes seconds (tens for a long 3D run): say so before the silence, on a terminal
  // only (stdout lists the files written, for scripts).
  if (!options.quiet && isatty(STDERR_FILENO) == 1) {
    std::cerr << "making the figures of " << options.run_dir << " (matplotlib) ..." << std::endl;
  }
  std::string error;
  const int code = run_process(args, true, error);  // it would list the staging folder's paths
  if (code == -1) {
    std::cerr << "error: cannot run " << python << ": " << error
              << " (the figures need Python 3 with matplotlib: sudo apt-get install "
                 "python3-matplotlib python3-numpy, or set COHORT_PYTHON)\n";
    return 2;
  }
  if (code == 0) {
    std::vector<std::string> made;
    for (const fs::directory_entry& e : fs::directory_iterator(output->dir())) {
      made.push_back(e.path().filename().string());
    }
    std::sort(made.begin(), made.end());
    try {
      OutputManifest manifest;
      manifest.command = "plot";
      output->publish(manifest, true);
    } catch (const std::runtime_error& e) {
      std::cerr << "error: " << e.what() << '\n';
      return 2;
    }
    if (!options.quiet) {
      for (const std::string& name : made) std::cout << (target / name).string() << '\n';
    }
    return 0;
  }
  if (code == 2) return code;  // the script said what was wrong
  std::cerr << "error: the figure script failed (" << python << " " << script.string()
            << " exited with " << code << ")\n";
  return 1;
}

}  // namespace cohort::cli
