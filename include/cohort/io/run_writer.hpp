#pragma once
// Writes a run's folder: trajectory.csv and metrics.csv as the run goes, summary.json,
// scenario.resolved.yaml and replay.html (unless output.replay is false) at the end. Everything is
// written into a staging folder next to the target and moved into place only by commit(), so a run
// that fails or is interrupted never leaves a folder that looks like a result. What the figures
// need besides: SceneWriter.

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "cohort/export.hpp"
#include "cohort/io/replay.hpp"
#include "cohort/io/scene_writer.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/metrics/metrics.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

class COHORT_API RunWriter {
 public:
  // Creates the staging folder; throws std::runtime_error when it cannot.
  RunWriter(std::filesystem::path out_dir, const Model& model);
  ~RunWriter();  // removes the staging folder unless commit() ran
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  // Appends the rows of the simulation's current moment (trajectory when the step is a
  // multiple of output.trajectory_every, metrics always).
  void record(const Simulation& sim);

  // Writes summary.json, scenario.resolved.yaml and replay.html and moves the folder into place,
  // replacing an earlier run's folder of the same name.
  void commit(const Json& summary, const std::string& resolved_yaml);

 private:
  std::filesystem::path out_dir_;
  std::filesystem::path staging_;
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
