#pragma once
// What the figures need beyond trajectory.csv and metrics.csv, written next to them by the
// RunWriter (docs/figures.md):
//   scene.json         agents (role, kind, body radius, formation), obstacle shapes, formations
//                      and their offsets, fault and detection events, the mission's search area
//                      and safe zone; written at the end of the run
//   agent_metrics.csv  t,id,formation_error,containment_error: each agent's share of the group
//                      norms of metrics.csv (slot error (2), distance to its leaders' hull (4)),
//                      at the trajectory's times; empty where it does not apply
//   obstacles.csv      t,id,x,y,z: every obstacle's centre at t = 0, then at the trajectory's
//                      times those that move
//   links.csv          t,receiver,sender,up: the communication links in use as a change log (up =
//                      1 the link appears, 0 it goes; a failed agent's links go when it fails),
//                      at the trajectory's times

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

class TextFile;

class COHORT_API SceneWriter {
 public:
  // Opens the CSV files in `folder` (agent_metrics.csv only with `agent_csv`: run.h5 holds the
  // same values otherwise); throws std::runtime_error when it cannot.
  SceneWriter(const std::filesystem::path& folder, const Model& model, bool agent_csv = true);
  ~SceneWriter();
  SceneWriter(SceneWriter&&) noexcept;
  SceneWriter& operator=(SceneWriter&&) = delete;
  SceneWriter(const SceneWriter&) = delete;
  SceneWriter& operator=(const SceneWriter&) = delete;

  // The rows of the simulation's current moment; `sampled` is true at the trajectory's times.
  void record(const Simulation& sim, bool sampled);

  // Closes the CSV files and writes scene.json; throws std::runtime_error on a write error.
  void commit(const std::filesystem::path& folder);

  void close();

  // The per-agent errors of the last sampled record(), [agents] m: agent_metrics.csv's row
  // values, NaN where it has no value (no slot, not contained).
  std::span<const double> agent_formation_error() const { return formation_error_; }
  std::span<const double> agent_containment_error() const { return containment_error_; }

 private:
  void record_links(const Simulation& sim);

  const Model& model_;
  std::unique_ptr<TextFile> agents_, obstacles_, links_;     // agents_ null without agent_csv
  std::vector<double> formation_error_, containment_error_;  // [agents] m; NaN: none
  std::vector<int> offsets_, sources_;          // the links last written (CSR, live ends only)
  std::vector<int> now_offsets_, now_sources_;  // the links now, scratch
  bool first_ = true;
  // Events: agents whose fault may strike, when it struck and when it was first detected.
  std::vector<int> faulty_;
  std::vector<double> struck_at_, detected_at_;
  std::vector<int> hull_, queue_;  // leaders_reaching scratch
  std::vector<Vec3> hull_points_;
};

}  // namespace cohort
