#include "cohort/io/run_writer.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "io/hdf5_writer.hpp"
#include "io/text_file.hpp"

namespace cohort {
namespace fs = std::filesystem;

void append_number(std::string& out, double value) {
  char buffer[kMaxNumberText];
  out.append(buffer, format_number(buffer, value));
}

std::optional<OutputFormat> parse_output_format(std::string_view text) {
  if (text == "csv") return OutputFormat::kCsv;
  if (text == "hdf5") return OutputFormat::kHdf5;
  if (text == "both") return OutputFormat::kBoth;
  return std::nullopt;
}

bool hdf5_available() { return hdf5_built(); }

namespace {

std::ofstream open_file(const fs::path& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  return f;
}

constexpr std::size_t kTrajectoryNumbers = 7;  // x, y, z, vx, vy, vz, yaw

}  // namespace

// The last text of each number column: trajectory.csv's [agents][7] and metrics.csv's.
struct RunWriter::Cache {
  std::vector<NumberCache> trajectory;
  std::array<NumberCache, kMetricsColumns.size()> metrics;
};

std::array<std::optional<double>, kMetricsColumns.size()> metrics_row(const StepMetrics& m) {
  return {m.t,
          m.formation_error,
          m.containment_error,
          m.min_obstacle_margin,
          m.min_agent_margin,
          m.xi_norm,
          m.zeta_norm,
          static_cast<double>(m.followers_inside),
          static_cast<double>(m.apf_clamped),
          m.scale,
          static_cast<double>(m.filter_active)};
}

RunWriter::RunWriter(fs::path out_dir, const Model& model, std::string command, OutputFormat format,
                     int compression)
    : out_dir_(std::move(out_dir)), command_(std::move(command)), model_(model) {
  output_ = std::make_unique<OutputStaging>(out_dir_);
  staging_ = output_->dir();
  const bool csv = format != OutputFormat::kHdf5;
  if (format != OutputFormat::kCsv)
    hdf5_ = std::make_unique<Hdf5RunFile>(staging_ / "run.h5", model, compression);
  if (csv) {
    trajectory_ = std::make_unique<TextFile>(staging_ / "trajectory.csv");
    metrics_ = std::make_unique<TextFile>(staging_ / "metrics.csv");
    trajectory_->put("t,id,role,kind,x,y,z,vx,vy,vz,yaw\n");
    for (const char* column : kMetricsColumns) {
      if (column != kMetricsColumns.front()) metrics_->put(',');
      metrics_->put(column);
    }
    metrics_->put('\n');
  }
  // What every row of an agent repeats, made once.
  cache_ = std::make_unique<Cache>();
  cache_->trajectory.resize(static_cast<std::size_t>(model.agent_count) * kTrajectoryNumbers);
  for (int i = 0; i < model_.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    agent_prefix_.push_back(',' + model_.ids[ui] + ',' + to_string(model_.agents[ui].role) + ',' +
                            model_.kind_names[model_.kind[ui]] + ',');
    const DynamicsSpec* dynamics = model_.agents[ui].dynamics();  // null: single integrator
    unicycle_.push_back(dynamics != nullptr && dynamics->type == DynamicsType::kUnicycle ? 1 : 0);
  }
  if (model_.spec.output.replay) {
    ReplayLimits limits;
    limits.samples = model_.spec.output.replay_samples;
    replay_ = std::make_unique<ReplayRecorder>(model_, limits);
  }
  scene_.emplace(staging_, model, csv);
}

RunWriter::~RunWriter() {
  if (committed_) return;
  trajectory_.reset();
  metrics_.reset();
  hdf5_.reset();
  if (scene_) scene_->close();
  output_.reset();  // removes the staging folder
}

void RunWriter::record(const Simulation& sim) {
  const State& s = sim.state();
  const bool sampled = s.step % model_.spec.output.trajectory_every == 0 || sim.finished();
  scene_->record(sim, sampled);
  if (sampled) {
    if (trajectory_) {
      TextFile& f = *trajectory_;
      char t[kMaxNumberText];
      const std::string_view time(t, static_cast<std::size_t>(format_number(t, s.t) - t));
      // A row is assembled in the buffer directly, after one check that it has room for the
      // longest row: the time, the agent's prefix, 7 numbers and their separators.
      const std::size_t numbers = kTrajectoryNumbers * sizeof(NumberCache::text) + 8;
      for (int i = 0; i < model_.agent_count; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const std::string& prefix = agent_prefix_[ui];
        char* at = f.room(time.size() + prefix.size() + numbers);
        at = std::copy(time.begin(), time.end(), at);
        at = std::copy(prefix.begin(), prefix.end(), at);
        NumberCache* cell = cache_->trajectory.data() + ui * kTrajectoryNumbers;
        const Vec3& p = s.position[ui];
        const Vec3& v = s.velocity[ui];
        at = put_cached(at, cell[0], p.x);
        *at++ = ',';
        at = put_cached(at, cell[1], p.y);
        *at++ = ',';
        at = put_cached(at, cell[2], p.z);
        *at++ = ',';
        at = put_cached(at, cell[3], v.x);
        *at++ = ',';
        at = put_cached(at, cell[4], v.y);
        *at++ = ',';
        at = put_cached(at, cell[5], v.z);
        *at++ = ',';
        // yaw: the heading of a unicycle (its state, rad); empty for the other dynamics, whose
        // heading is not a state (the velocity's direction is atan2(vy, vx)).
        if (unicycle_[ui] != 0) at = put_cached(at, cell[6], s.heading[ui]);
        *at++ = '\n';
        f.advance(at);
      }
    }
    if (hdf5_) {
      hdf5_->append_sample(s);
      hdf5_->append_agent_metrics(scene_->agent_formation_error(),
                                  scene_->agent_containment_error());
    }
    if (replay_) replay_->record_frame(sim);
  }
  // In the order of the header: a value per column, empty where it does not apply.
  const auto row = metrics_row(sim.metrics());
  if (metrics_) {
    TextFile& f = *metrics_;
    char* at = f.room(row.size() * (sizeof(NumberCache::text) + 1));
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c > 0) *at++ = ',';
      // empty cell: not applicable (no obstacle, one agent)
      if (row[c]) at = put_cached(at, cache_->metrics[c], *row[c]);
    }
    *at++ = '\n';
    f.advance(at);
  }
  if (hdf5_) hdf5_->append_metrics(row);
  if (replay_) replay_->record_metrics(sim, row);
}

void RunWriter::commit(const Json& summary, const std::string& resolved_yaml,
                       const std::vector<std::pair<std::string, std::string>>& extra) {
  if (trajectory_) trajectory_->close();
  if (metrics_) metrics_->close();
  if (hdf5_) hdf5_->close();
  scene_->commit(staging_);
  {
    std::ofstream f = open_file(staging_ / "summary.json");
    f << summary.dump(2) << '\n';
    std::ofstream y = open_file(staging_ / "scenario.resolved.yaml");
    y << resolved_yaml;
    if (!f || !y) throw std::runtime_error("writing " + staging_.string() + " failed");
  }
  if (replay_) {
    std::ofstream r = open_file(staging_ / "replay.html");
    r << replay_->html(replay_template(), summary);
    if (!r) throw std::runtime_error("writing " + staging_.string() + " failed");
  }
  for (const auto& [name, text] : extra) {
    std::ofstream f = open_file(staging_ / name);
    f << text;
    if (!f) throw std::runtime_error("writing " + staging_.string() + " failed");
  }
  OutputManifest manifest;
  manifest.command = command_;
  manifest.scenario = model_.spec.name;
  manifest.seed = model_.spec.seed;
  manifest.status = summary.value("status", "");
  committed_ = true;  // from here the staging folder is OutputStaging's to keep or remove
  output_->publish(manifest);
}

}  // namespace cohort
