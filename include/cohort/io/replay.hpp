#pragma once
// replay.html: the run in 3D in a browser. The page itself (web/replay, three.js and uPlot) is
// bundled at build time into one HTML template that is compiled into the library; a run only
// embeds its data into it, as one JSON object in place of the template's placeholder. What the
// JSON holds and how it is decimated is docs/replay.md's.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/simulation.hpp"

namespace cohort {

// The bundled page; holds kReplayPlaceholder exactly once (generated at build time).
COHORT_API std::string_view replay_template();
inline constexpr std::string_view kReplayPlaceholder = "__COHORT_REPLAY_DATA__";
inline constexpr const char* kReplayFormat = "cohort-replay/1";

// How much of a run the page keeps, so a large run still opens in a few seconds.
struct ReplayLimits {
  std::int64_t samples = 600000;       // agent positions (frames x agents): output.replay_samples
  std::int64_t metric_rows = 20000;    // metrics rows
  std::int64_t link_entries = 300000;  // communication edges over all stored link frames
};

// Collects what the page shows while the run goes: every frame-stride-th row group of
// trajectory.csv (and the last one), positions as float32; the links when they change; every
// metrics-stride-th metrics row (and the last one).
class COHORT_API ReplayRecorder {
 public:
  ReplayRecorder(const Model& model, ReplayLimits limits);

  // With every row group written to trajectory.csv, in order.
  void record_frame(const Simulation& sim);
  // With every metrics row; `row` is metrics_row(sim.metrics()) when the caller has it.
  void record_metrics(const Simulation& sim);
  void record_metrics(const Simulation& sim, std::span<const std::optional<double>> row);

  // The JSON object the page reads; `summary` is the run's summary.json.
  Json data(const Json& summary) const;
  // replay_html(page_template, data(summary)), the same bytes, with the large arrays (frame
  // times, metrics columns, the packed positions) written straight into the text instead of
  // through a JSON tree of one node per number.
  std::string html(std::string_view page_template, const Json& summary) const;

  int frame_stride() const { return frame_stride_; }
  int metric_stride() const { return metric_stride_; }

 private:
  Json data(const Json& summary, bool bulk) const;  // bulk false: frames, metrics null

  const Model& model_;
  ReplayLimits limits_;
  std::int64_t planned_frames_ = 0;  // row groups trajectory.csv will hold if the run goes on
  int frame_stride_ = 1;
  int metric_stride_ = 1;
  int link_stride_ = 1;
  std::int64_t seen_frames_ = 0;  // row groups of trajectory.csv so far
  std::vector<double> t_;
  std::vector<float> position_;         // [frames][agents][3]
  std::vector<float> obstacle_center_;  // [frames][obstacles][3] when obstacles move
  std::vector<float> yaw_;              // [frames][agents] rad, when some agent is a unicycle
  bool has_yaw_ = false;
  std::vector<int> link_frame_;  // replay frame index of each stored link set
  std::vector<std::vector<std::uint32_t>> link_edges_;  // (sender, receiver) pairs
  std::vector<std::uint32_t> edge_scratch_;             // this frame's pairs
  std::int64_t link_entries_ = 0;
  std::vector<std::vector<std::optional<double>>> metrics_;  // [column][row], metrics.csv order
  std::vector<double> detected_at_;                          // [agents] s; < 0: never
};

// The page with `data` embedded: the template's placeholder replaced by the JSON text with every
// '<' written as \u003c, so nothing in the data can close the <script> element it sits in.
COHORT_API std::string replay_html(std::string_view page_template, const Json& data);

// Standard base64 (RFC 4648, with padding).
COHORT_API std::string base64(std::string_view bytes);

}  // namespace cohort
