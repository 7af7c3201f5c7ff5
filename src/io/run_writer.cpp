#include "cohort/io/run_writer.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace cohort {
namespace fs = std::filesystem;

void append_number(std::string& out, double value) {
  if (value == 0.0) value = 0.0;  // no "-0" in the files
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

namespace {

void append_optional(std::string& out, const std::optional<double>& value) {
  if (value) append_number(out, *value);  // empty cell: not applicable (no obstacle, one agent)
}

std::ofstream open_file(const fs::path& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path.string());
  return f;
}

}  // namespace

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

RunWriter::RunWriter(fs::path out_dir, const Model& model, std::string command)
    : out_dir_(std::move(out_dir)), command_(std::move(command)), model_(model) {
  output_ = std::make_unique<OutputStaging>(out_dir_);
  staging_ = output_->dir();
  trajectory_ = open_file(staging_ / "trajectory.csv");
  metrics_ = open_file(staging_ / "metrics.csv");
  trajectory_ << "t,id,role,kind,x,y,z,vx,vy,vz,yaw\n";
  for (const char* column : kMetricsColumns) {
    if (column != kMetricsColumns.front()) metrics_ << ',';
    metrics_ << column;
  }
  metrics_ << '\n';
  if (model_.spec.output.replay) {
    ReplayLimits limits;
    limits.samples = model_.spec.output.replay_samples;
    replay_ = std::make_unique<ReplayRecorder>(model_, limits);
  }
  scene_.emplace(staging_, model);
}

RunWriter::~RunWriter() {
  if (committed_) return;
  trajectory_.close();
  metrics_.close();
  if (scene_) scene_->close();
  output_.reset();  // removes the staging folder
}

void RunWriter::record(const Simulation& sim) {
  const State& s = sim.state();
  const bool sampled = s.step % model_.spec.output.trajectory_every == 0 || sim.finished();
  scene_->record(sim, sampled);
  if (sampled) {
    for (int i = 0; i < model_.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      line_.clear();
      append_number(line_, s.t);
      line_ += ',';
      line_ += model_.ids[ui];
      line_ += ',';
      line_ += to_string(model_.agents[ui].role);
      line_ += ',';
      line_ += model_.kind_names[model_.kind[ui]];
      for (const double v : {s.position[ui].x, s.position[ui].y, s.position[ui].z, s.velocity[ui].x,
                             s.velocity[ui].y, s.velocity[ui].z}) {
        line_ += ',';
        append_number(line_, v);
      }
      // yaw: the heading of a unicycle (its state, rad); empty for the other dynamics, whose
      // heading is not a state (the velocity's direction is atan2(vy, vx)).
      line_ += ',';
      const DynamicsSpec* dynamics = model_.agents[ui].dynamics;  // null: single integrator
      if (dynamics != nullptr && dynamics->type == DynamicsType::kUnicycle)
        append_number(line_, s.heading[ui]);
      line_ += '\n';
      trajectory_ << line_;
    }
    if (replay_) replay_->record_frame(sim);
  }
  // In the order of the header: a value per column, empty where it does not apply.
  const auto row = metrics_row(sim.metrics());
  line_.clear();
  for (const std::optional<double>& v : row) {
    if (&v != row.data()) line_ += ',';
    append_optional(line_, v);
  }
  line_ += '\n';
  metrics_ << line_;
  if (replay_) replay_->record_metrics(sim);
}

void RunWriter::commit(const Json& summary, const std::string& resolved_yaml,
                       const std::vector<std::pair<std::string, std::string>>& extra) {
  trajectory_.close();
  metrics_.close();
  if (!trajectory_ || !metrics_)
    throw std::runtime_error("writing " + staging_.string() + " failed");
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
    r << replay_html(replay_template(), replay_->data(summary));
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
