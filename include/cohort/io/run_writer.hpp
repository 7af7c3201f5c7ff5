#pragma once
// Writes a run's folder: trajectory.csv and metrics.csv (or run.h5, OutputFormat) as the run
// goes, summary.json, scenario.resolved.yaml and replay.html (unless output.replay is false) at
// the end. Everything is
// written into a staging folder of this process beside the target (OutputStaging, output_dir.hpp)
// and moved into place only by commit(), with the manifest .cohort-run.json; a run that is
// interrupted or fails commits too, with its summary's status saying so. A process that dies
// before commit() leaves the target as it was. What the figures need besides: SceneWriter.

#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/io/output_dir.hpp"
#include "cohort/io/replay.hpp"
#include "cohort/io/scene_writer.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/metrics/metrics.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

class TextFile;
class Hdf5RunFile;

// What holds the trajectory, the metrics and the per-agent errors:
//   kCsv   trajectory.csv, metrics.csv, agent_metrics.csv (the default)
//   kHdf5  run.h5 instead of those three (layout: docs/performance.md "Writing results")
//   kBoth  all four, the same numbers in each
// Everything else of the folder is the same for all three.
enum class OutputFormat { kCsv, kHdf5, kBoth };

// run.h5's deflate level unless told otherwise: level 1 after the byte shuffle keeps most of
// what higher levels save at a fraction of their time (docs/performance.md).
inline constexpr int kDefaultCompression = 1;

// "csv", "hdf5" or "both"; nullopt for anything else.
COHORT_API std::optional<OutputFormat> parse_output_format(std::string_view text);
// True when this build can write run.h5 (configured with COHORT_WITH_HDF5, libhdf5 found).
COHORT_API bool hdf5_available();

class COHORT_API RunWriter {
 public:
  // Checks the target and creates the staging folder: throws OutputError when out_dir may not take
  // a run (output_dir.hpp), std::runtime_error when a file cannot be made (or run.h5 is asked of a
  // build without HDF5). `command` goes into the manifest ("run", "world", "python").
  // `compression`: run.h5's deflate level in [0, 9] (0: none).
  RunWriter(std::filesystem::path out_dir, const Model& model, std::string command = "run",
            OutputFormat format = OutputFormat::kCsv, int compression = kDefaultCompression);
  ~RunWriter();  // removes the staging folder unless commit() ran
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  // Appends the rows of the simulation's current moment (trajectory when the step is a
  // multiple of output.trajectory_every, metrics always).
  void record(const Simulation& sim);

  // Writes summary.json, scenario.resolved.yaml, replay.html and the `extra` files (name, content)
  // and moves the folder into place, replacing an earlier run's files there
  // (OutputStaging::publish; files cohort did not write stay).
  void commit(const Json& summary, const std::string& resolved_yaml,
              const std::vector<std::pair<std::string, std::string>>& extra = {});

  const std::filesystem::path& out_dir() const { return out_dir_; }

 private:
  std::filesystem::path out_dir_;
  std::string command_;
  std::unique_ptr<OutputStaging> output_;
  std::filesystem::path staging_;  // output_->dir()
  const Model& model_;
  std::unique_ptr<TextFile> trajectory_, metrics_;  // null without CSV
  std::unique_ptr<Hdf5RunFile> hdf5_;               // null without HDF5
  std::optional<SceneWriter> scene_;
  bool committed_ = false;
  std::vector<std::string> agent_prefix_;  // [agents] ",id,role,kind," of trajectory.csv's rows
  std::vector<char> unicycle_;             // [agents] 1: yaw is a state
  struct Cache;
  std::unique_ptr<Cache> cache_;            // the last text of every number column
  std::unique_ptr<ReplayRecorder> replay_;  // null when output.replay is false
};

// The columns of metrics.csv, in order, and one row's values (empty where it does not apply).
inline constexpr std::array<const char*, 11> kMetricsColumns = {"t",
                                                                "formation_error",
                                                                "containment_error",
                                                                "min_obstacle_margin",
                                                                "min_agent_margin",
                                                                "xi_norm",
                                                                "zeta_norm",
                                                                "followers_inside",
                                                                "apf_clamped",
                                                                "scale",
                                                                "filter_active"};
COHORT_API std::array<std::optional<double>, kMetricsColumns.size()> metrics_row(
    const StepMetrics& m);

// Shortest text that reads back as the same double (std::to_chars); "0" for -0.
COHORT_API void append_number(std::string& out, double value);

}  // namespace cohort
