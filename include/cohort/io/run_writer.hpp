#pragma once
// Writes a run's folder: trajectory.csv and metrics.csv as the run goes, summary.json,
// scenario.resolved.yaml and replay.html (unless output.replay is false) at the end. Everything is
// written into a staging folder of this process beside the target (OutputStaging, output_dir.hpp)
// and moved into place only by commit(), with the manifest .cohort-run.json; a run that is
// interrupted or fails commits too, with its summary's status saying so. A process that dies
// before commit() leaves the target as it was. What the figures need besides: SceneWriter.

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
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

class COHORT_API RunWriter {
 public:
  // Checks the target and creates the staging folder: throws OutputError when out_dir may not take
  // a run (output_dir.hpp), std::runtime_error when a file cannot be made. `command` goes into the
  // manifest ("run", "world", "python").
  RunWriter(std::filesystem::path out_dir, const Model& model, std::string command = "run");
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
  std::ofstream trajectory_;
  std::ofstream metrics_;
  std::optional<SceneWriter> scene_;
  bool committed_ = false;
  std::string line_;                        // reused row buffer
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
