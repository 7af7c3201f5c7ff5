#pragma once
// run.h5: the run's trajectory, metrics and per-agent errors as chunked, compressed HDF5
// datasets (docs/performance.md "Writing results"), written by RunWriter next to or instead of
// trajectory.csv, metrics.csv and agent_metrics.csv. Private to the library: the public header
// only forward-declares it, so nothing of hdf5.h reaches a user.
//
// Layout (S trajectory samples, N agents, M metrics rows; every dataset has a "units" and a
// "description" attribute; NaN where the CSV has an empty cell):
//   /            attributes format = "cohort-run/1", scenario, seed, dt, trajectory_every, agents
//   /agents/     id, role, kind: (N) UTF-8 strings
//   /trajectory/ t (S) s; x, y, z (S, N) m; vx, vy, vz (S, N) m/s; yaw (S, N) rad
//   /metrics/    one (M) dataset per metrics.csv column; the counts as int64
//   /agent_metrics/ formation_error, containment_error (S, N) m (agent_metrics.csv's values)

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cohort/simulation.hpp"

namespace cohort {

class Hdf5RunFile {
 public:
  // Creates `path` and its datasets, compressed with deflate at `compression` in [0, 9] (0: none,
  // the chunks stored as they are); throws std::runtime_error when it cannot (or, in a build
  // without HDF5, always).
  Hdf5RunFile(const std::filesystem::path& path, const Model& model, int compression);
  ~Hdf5RunFile();  // closes without flushing what is buffered when close() did not run
  Hdf5RunFile(const Hdf5RunFile&) = delete;
  Hdf5RunFile& operator=(const Hdf5RunFile&) = delete;

  // One trajectory sample of every agent (trajectory.csv's row group).
  void append_sample(const State& s);
  // The per-agent errors at that sample, [N] each, NaN where agent_metrics.csv has no value.
  void append_agent_metrics(std::span<const double> formation, std::span<const double> containment);
  // One metrics row, metrics.csv's columns (kMetricsColumns) in order.
  void append_metrics(std::span<const std::optional<double>> row);

  // Writes what is buffered and closes the file; throws std::runtime_error on a write error.
  void close();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// True when this build writes HDF5 (configured with COHORT_WITH_HDF5 and libhdf5 found).
bool hdf5_built();

}  // namespace cohort
