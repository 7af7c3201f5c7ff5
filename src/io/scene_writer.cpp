#include "cohort/io/scene_writer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "cohort/geometry/hull.hpp"
#include "cohort/io/run_writer.hpp"
#include "io/text_file.hpp"

namespace cohort {
namespace fs = std::filesystem;

namespace {

std::unique_ptr<TextFile> open_csv(const fs::path& path, const char* header) {
  auto f = std::make_unique<TextFile>(path);
  f->put(header);
  f->put('\n');
  return f;
}

Json vec3(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

}  // namespace

SceneWriter::SceneWriter(const fs::path& folder, const Model& model, bool agent_csv)
    : model_(model) {
  if (agent_csv)
    agents_ = open_csv(folder / "agent_metrics.csv", "t,id,formation_error,containment_error");
  const auto n = static_cast<std::size_t>(model.agent_count);
  formation_error_.assign(n, std::numeric_limits<double>::quiet_NaN());
  containment_error_.assign(n, std::numeric_limits<double>::quiet_NaN());
  obstacles_ = open_csv(folder / "obstacles.csv", "t,id,x,y,z");
  links_ = open_csv(folder / "links.csv", "t,receiver,sender,up");
  for (int i = 0; i < model.agent_count; ++i) {
    if (std::isfinite(model.fault_at[static_cast<std::size_t>(i)])) faulty_.push_back(i);
  }
  struck_at_.assign(faulty_.size(), -1.0);
  detected_at_.assign(faulty_.size(), -1.0);
}

SceneWriter::~SceneWriter() = default;
SceneWriter::SceneWriter(SceneWriter&&) noexcept = default;

void SceneWriter::record(const Simulation& sim, bool sampled) {
  const Model& m = model_;
  const State& s = sim.state();
  const RunRecord& rec = sim.record();
  for (std::size_t k = 0; k < faulty_.size(); ++k) {
    const auto i = static_cast<std::size_t>(faulty_[k]);
    if (struck_at_[k] < 0.0 && s.failed[i] != 0) struck_at_[k] = m.fault_at[i];  // as scheduled
    if (detected_at_[k] < 0.0 && i < rec.detected_at.size() && rec.detected_at[i] >= 0.0)
      detected_at_[k] = rec.detected_at[i];
  }
  if (!sampled) return;

  // Each agent's terms of the group norms, from the same functions Simulation::measure() sums:
  // (2) against slot_reference with the offset it holds now; (4) the distance to its
  // containment_hull (tests/figures/figures_test.py checks they add up to metrics.csv).
  const std::vector<AgentMemory>& memory = sim.next_memory();
  char t[kMaxNumberText];
  const std::string_view time(t, static_cast<std::size_t>(format_number(t, s.t) - t));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const AgentParams& a = m.agents[ui];
    const Vec3& p = s.position[ui];
    formation_error_[ui] = nan;
    containment_error_[ui] = nan;
    const int ref = slot_reference(m, s, memory, i);
    const bool slot = ref >= 0;
    bool contained = false;
    if (a.control == ControlLaw::kContainment) {
      containment_hull(m, s, sim.links(), i, hull_points_, hull_, queue_);
      if (!hull_points_.empty()) {
        contained = true;
        containment_error_[ui] = distance_to_hull(p, hull_points_);
      }
    }
    if (!slot && !contained) continue;
    if (slot) {
      const Vec3 e = p - s.position[static_cast<std::size_t>(ref)] - memory[ui].offset;
      formation_error_[ui] = std::sqrt(norm_squared(e));
    }
    if (!agents_) continue;
    TextFile& f = *agents_;
    f.put(time);
    f.put(',');
    f.put(m.ids[ui]);
    f.put(',');
    if (slot) put_number(f, formation_error_[ui]);
    f.put(',');
    if (contained) put_number(f, containment_error_[ui]);
    f.put('\n');
  }

  for (std::size_t k = 0; k < s.obstacle_center.size(); ++k) {
    if (!first_ && m.obstacle_motion[k].type == PathType::kStatic) continue;
    TextFile& f = *obstacles_;
    f.put(time);
    f.put(',');
    f.put(m.obstacle_ids[k]);
    for (const double v :
         {s.obstacle_center[k].x, s.obstacle_center[k].y, s.obstacle_center[k].z}) {
      f.put(',');
      put_number(f, v);
    }
    f.put('\n');
  }
  record_links(sim);
  first_ = false;
}

void SceneWriter::record_links(const Simulation& sim) {
  // The links in use: the graph's edges less those with a failed end (a failed agent neither
  // publishes nor listens), so a fault shows as the failed agent's links going down.
  const Digraph& g = sim.links();
  const std::vector<std::uint8_t>& failed = sim.state().failed;
  const auto live = [&](int i) { return failed[static_cast<std::size_t>(i)] == 0; };
  if (std::none_of(failed.begin(), failed.end(), [](std::uint8_t f) { return f != 0; })) {
    // Nobody failed (most steps): the links in use are the graph's, compared as they are.
    if (!first_ && g.offsets == offsets_ && g.sources == sources_) return;
    now_offsets_ = g.offsets;
    now_sources_ = g.sources;
  } else {
    now_offsets_.assign(1, 0);
    now_sources_.clear();
    for (int i = 0; i < g.nodes; ++i) {
      if (live(i)) {
        for (const int j : g.in_neighbours(i))
          if (live(j)) now_sources_.push_back(j);
      }
      now_offsets_.push_back(static_cast<int>(now_sources_.size()));
    }
    if (!first_ && now_offsets_ == offsets_ && now_sources_ == sources_) return;
  }
  char t[kMaxNumberText];
  const std::string_view time(t, static_cast<std::size_t>(format_number(t, sim.state().t) - t));
  const auto row = [&](int receiver, int sender, bool up) {
    TextFile& f = *links_;
    f.put(time);
    f.put(',');
    f.put(model_.ids[static_cast<std::size_t>(receiver)]);
    f.put(',');
    f.put(model_.ids[static_cast<std::size_t>(sender)]);
    f.put(up ? ",1\n" : ",0\n");
  };
  // Both lists are ascending per receiver: merge them.
  for (int i = 0; i < g.nodes; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const std::span<const int> now = {now_sources_.data() + now_offsets_[ui],
                                      now_sources_.data() + now_offsets_[ui + 1]};
    std::span<const int> before;
    if (!first_) before = {sources_.data() + offsets_[ui], sources_.data() + offsets_[ui + 1]};
    std::size_t a = 0, b = 0;
    while (a < now.size() || b < before.size()) {
      if (b == before.size() || (a < now.size() && now[a] < before[b])) {
        row(i, now[a++], true);
      } else if (a == now.size() || before[b] < now[a]) {
        row(i, before[b++], false);
      } else {
        ++a;
        ++b;
      }
    }
  }
  offsets_.swap(now_offsets_);
  sources_.swap(now_sources_);
}

void SceneWriter::close() {
  // Abandoned: the files go with the staging folder, unfinished.
  agents_.reset();
  obstacles_.reset();
  links_.reset();
}

void SceneWriter::commit(const fs::path& folder) {
  if (agents_) agents_->close();
  obstacles_->close();
  links_->close();
  const Model& m = model_;
  Json agents = Json::array();
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const AgentParams& a = m.agents[ui];
    Json group = nullptr;
    if (a.group != nullptr) group = static_cast<int>(a.group - m.groups.data());
    agents.push_back(
        {{"id", m.ids[ui]},
         {"role", to_string(a.role)},
         {"kind", m.kind_names[m.kind[ui]]},
         {"control", to_string(a.control)},
         {"radius", m.body_radius[ui] < 0.0 ? Json(nullptr) : Json(a.radius())},
         {"planar", a.planar},
         {"group", group},
         {"goal", a.goal != nullptr ? vec3(*a.goal) : Json(nullptr)},
         {"goal_tolerance", a.goal != nullptr ? Json(m.goal_tolerance[ui]) : Json(nullptr)},
         {"unicycle", (a.dynamics() != nullptr && a.dynamics()->type == DynamicsType::kUnicycle)}});
  }
  Json obstacles = Json::array();
  for (std::size_t k = 0; k < m.obstacle_geometry.size(); ++k) {
    const ObstacleGeometry& g = m.obstacle_geometry[k];
    Json o = {{"id", m.obstacle_ids[k]},
              {"shape", to_string(g.shape)},
              {"center", vec3(m.obstacle_start[k])},
              {"moves", m.obstacle_motion[k].type != PathType::kStatic}};
    if (g.shape == ObstacleShape::kBox) {
      o["half_extents"] = vec3(g.half_extents);
      o["yaw"] = std::atan2(g.sin_yaw, g.cos_yaw);
    } else {
      o["radius"] = g.radius;
      if (g.shape == ObstacleShape::kCylinder)
        o["height"] = g.half_height > 0.0 ? Json(2.0 * g.half_height) : Json(nullptr);
    }
    obstacles.push_back(std::move(o));
  }
  Json groups = Json::array();
  for (const FormationGroup& g : m.groups) {
    Json members = Json::array();
    Json offsets = Json::array();
    for (std::size_t k = 0; k < g.members.size(); ++k) {
      members.push_back(m.ids[static_cast<std::size_t>(g.members[k])]);
      offsets.push_back(vec3(g.original[k]));
    }
    groups.push_back({{"reference", members[0]}, {"members", members}, {"offsets", offsets}});
  }
  Json events = Json::array();
  for (std::size_t k = 0; k < faulty_.size(); ++k) {
    const auto i = static_cast<std::size_t>(faulty_[k]);
    if (struck_at_[k] >= 0.0) {
      events.push_back({{"t", struck_at_[k]},
                        {"event", "fault"},
                        {"agent", m.ids[i]},
                        {"mode", to_string(m.fault_mode[i])}});
    }
    if (detected_at_[k] >= 0.0)
      events.push_back({{"t", detected_at_[k]}, {"event", "detected"}, {"agent", m.ids[i]}});
  }
  Json mission = nullptr;
  if (m.spec.mission) {
    const MissionSpec& ms = *m.spec.mission;
    mission = {{"area", {{"min", vec3(ms.area.min)}, {"max", vec3(ms.area.max)}}},
               {"safe_zone", vec3(ms.safe_zone)},
               {"safe_radius", ms.safe_radius}};
  }
  Json scene = {{"scenario", m.spec.name},
                {"dt", m.spec.dt},
                {"trajectory_every", m.spec.output.trajectory_every},
                {"d_safe", m.spec.apf.d_safe},
                {"agents", std::move(agents)},
                {"obstacles", std::move(obstacles)},
                {"groups", std::move(groups)},
                {"events", std::move(events)},
                {"mission", std::move(mission)}};
  std::ofstream f(folder / "scene.json", std::ios::binary);
  f << scene.dump(1) << '\n';
  if (!f) throw std::runtime_error("cannot write " + (folder / "scene.json").string());
}

}  // namespace cohort
