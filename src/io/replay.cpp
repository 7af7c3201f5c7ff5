#include "cohort/io/replay.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "cohort/io/run_writer.hpp"

namespace cohort {
namespace {

// ceil(a / b) for a >= 0, b > 0.
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }

int stride_for(std::int64_t items, std::int64_t budget) {
  const std::int64_t s =
      std::max<std::int64_t>(1, ceil_div(items, std::max<std::int64_t>(1, budget)));
  return static_cast<int>(std::min<std::int64_t>(s, std::numeric_limits<int>::max()));
}

template <class T>
std::string packed(const std::vector<T>& values) {
  static_assert(sizeof(T) == 4);
  std::string bytes;
  if constexpr (std::endian::native == std::endian::little) {
    // The values' own bytes are already little-endian: one copy.
    bytes.resize(values.size() * 4);
    if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  } else {
    bytes.reserve(values.size() * 4);
    for (const T v : values) {
      const auto u = std::bit_cast<std::uint32_t>(v);
      for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((u >> (8 * k)) & 0xFFU));
    }
  }
  return base64(bytes);
}

Json vec(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json value_at(const Json& summary, std::initializer_list<const char*> path) {
  const Json* node = &summary;
  for (const char* key : path) {
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
  }
  return *node;
}

}  // namespace

namespace {

constexpr char kBase64Digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

// The two digits of every 12-bit value: a group of 3 bytes is two lookups instead of four.
struct Base64Pairs {
  char text[4096][2];
  constexpr Base64Pairs() : text{} {
    for (int v = 0; v < 4096; ++v) {
      text[v][0] = kBase64Digits[v >> 6];
      text[v][1] = kBase64Digits[v & 63];
    }
  }
};
constexpr Base64Pairs kBase64Pairs;

}  // namespace

std::string base64(std::string_view bytes) {
  const char* const kDigits = kBase64Digits;
  std::string out;
  // Whole groups written in place (no append per character), then the padded tail.
  out.resize(bytes.size() / 3 * 4);
  std::size_t i = 0;
  for (char* o = out.data(); i + 3 <= bytes.size(); i += 3, o += 4) {
    const std::uint32_t v =
        (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16) |
        (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8) |
        static_cast<unsigned char>(bytes[i + 2]);
    std::memcpy(o, kBase64Pairs.text[v >> 12], 2);
    std::memcpy(o + 2, kBase64Pairs.text[v & 4095], 2);
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])) << 16;
    const bool two = i + 1 < bytes.size();
    if (two) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1])) << 8;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += two ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

ReplayRecorder::ReplayRecorder(const Model& model, ReplayLimits limits)
    : model_(model), limits_(limits), metrics_(kMetricsColumns.size()) {
  // Row groups of trajectory.csv over the whole duration: steps 0, e, 2e, ... and the last.
  const std::int64_t steps = model.steps;
  const std::int64_t every = std::max(1, model.spec.output.trajectory_every);
  planned_frames_ = steps / every + 1 + (steps % every != 0 ? 1 : 0);
  const std::int64_t agents = std::max(1, model.agent_count);
  frame_stride_ = stride_for(planned_frames_ * agents, limits_.samples);
  metric_stride_ = stride_for(steps + 1, limits_.metric_rows);
  const std::int64_t frames = planned_frames_ / frame_stride_ + 1;
  for (const AgentParams& a : model.agents)
    has_yaw_ =
        has_yaw_ || (a.dynamics() != nullptr && a.dynamics()->type == DynamicsType::kUnicycle);
  t_.reserve(static_cast<std::size_t>(frames));
  position_.reserve(static_cast<std::size_t>(frames * agents * 3));
}

void ReplayRecorder::record_frame(const Simulation& sim) {
  const std::int64_t index = seen_frames_++;
  const bool last = sim.finished();
  if (index % frame_stride_ != 0 && !last) return;
  const State& s = sim.state();
  const int replay_frame = static_cast<int>(t_.size());
  t_.push_back(s.t);
  for (const Vec3& p : s.position) {
    position_.push_back(static_cast<float>(p.x));
    position_.push_back(static_cast<float>(p.y));
    position_.push_back(static_cast<float>(p.z));
  }
  if (has_yaw_) {
    // A unicycle's heading (trajectory.csv's yaw); 0 for the others, which the page turns
    // along their motion instead.
    for (int i = 0; i < model_.agent_count; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const bool unicycle = (model_.agents[ui].dynamics() != nullptr &&
                             model_.agents[ui].dynamics()->type == DynamicsType::kUnicycle);
      yaw_.push_back(unicycle ? static_cast<float>(s.heading[ui]) : 0.0F);
    }
  }
  if (model_.obstacles_move) {
    for (const Vec3& c : s.obstacle_center) {
      obstacle_center_.push_back(static_cast<float>(c.x));
      obstacle_center_.push_back(static_cast<float>(c.y));
      obstacle_center_.push_back(static_cast<float>(c.z));
    }
  }

  // Links: once for a fixed graph; with range links every link-stride-th frame where they
  // changed, the stride set from the first frame's edge count and doubled whenever the stored
  // edges would pass the budget.
  const Digraph& g = sim.links();
  if (replay_frame == 0) {
    if (model_.has_range_links) {
      const std::int64_t frames = planned_frames_ / frame_stride_ + 1;
      link_stride_ =
          stride_for(static_cast<std::int64_t>(g.edge_count()) * frames, limits_.link_entries);
    }
  } else if (!model_.has_range_links || replay_frame % link_stride_ != 0) {
    return;
  }
  // Built in a reused scratch list: most frames' links equal the last stored set.
  std::vector<std::uint32_t>& edges = edge_scratch_;
  edges.clear();
  for (int i = 0; i < g.nodes; ++i) {
    for (const int j : g.in_neighbours(i)) {
      edges.push_back(static_cast<std::uint32_t>(j));
      edges.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (!link_edges_.empty() && edges == link_edges_.back()) return;
  const auto entries = static_cast<std::int64_t>(edges.size() / 2);
  if (replay_frame > 0 && link_entries_ + entries > limits_.link_entries) {
    link_stride_ *= 2;
    if (replay_frame % link_stride_ != 0) return;
  }
  link_entries_ += entries;
  link_frame_.push_back(replay_frame);
  link_edges_.push_back(edges);
}

void ReplayRecorder::record_metrics(const Simulation& sim) {
  const State& s = sim.state();
  if (s.step % metric_stride_ != 0 && !sim.finished()) return;
  record_metrics(sim, metrics_row(sim.metrics()));
}

void ReplayRecorder::record_metrics(const Simulation& sim,
                                    std::span<const std::optional<double>> row) {
  const State& s = sim.state();
  if (s.step % metric_stride_ != 0 && !sim.finished()) return;
  for (std::size_t c = 0; c < row.size(); ++c) metrics_[c].push_back(row[c]);
  if (sim.finished()) {
    const auto& detected = sim.record().detected_at;
    detected_at_.assign(detected.begin(), detected.end());
  }
}

Json ReplayRecorder::data(const Json& summary) const { return data(summary, true); }

namespace {

// JSON text the way Json::dump(-1) writes it, for the parts html() writes by hand: numbers
// by nlohmann's own formatter (its Grisu2, not std::to_chars: the bytes must be dump()'s),
// non-finite and absent values as null.
void append_json_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buffer[64];
  out.append(buffer, nlohmann::detail::to_chars(buffer, buffer + sizeof buffer, v));
}

template <class Range, class Put>
void append_json_array(std::string& out, const Range& values, Put put) {
  out += '[';
  bool first = true;
  for (const auto& v : values) {
    if (!first) out += ',';
    first = false;
    put(out, v);
  }
  out += ']';
}

// A dumped value with every '<' written as \u003c (replay_html's rule).
void append_escaped(std::string& out, const std::string& json) {
  for (std::size_t from = 0; from < json.size();) {
    const std::size_t lt = std::min(json.find('<', from), json.size());
    out.append(json, from, lt - from);
    if (lt < json.size()) out += "\\u003c";
    from = lt + 1;
  }
}

void append_dump(std::string& out, const Json& value) {
  append_escaped(out, value.dump(-1, ' ', false, Json::error_handler_t::replace));
}

// A base64 text as a JSON string: its alphabet needs no escapes.
void append_base64(std::string& out, const std::string& text) {
  out += '"';
  out += text;
  out += '"';
}

}  // namespace

std::string ReplayRecorder::html(std::string_view page_template, const Json& summary) const {
  const std::size_t at = page_template.find(kReplayPlaceholder);
  if (at == std::string_view::npos)
    throw std::runtime_error("the replay template has no placeholder");
  const Json d = data(summary, false);
  std::string out;
  out.reserve(page_template.size() + t_.size() * 20 + position_.size() * 6 + yaw_.size() * 6 +
              obstacle_center_.size() * 6 + metrics_.size() * metrics_.front().size() * 22 +
              (std::size_t{1} << 16));
  out.append(page_template.substr(0, at));
  // The top-level object key by key, in data()'s order; frames and metrics by hand.
  out += '{';
  bool first = true;
  for (auto it = d.begin(); it != d.end(); ++it) {
    if (!first) out += ',';
    first = false;
    append_dump(out, Json(it.key()));
    out += ':';
    if (it.key() == "frames") {
      out += "{\"stride\":";
      append_dump(out, Json(frame_stride_));
      out += ",\"trajectory_frames\":";
      append_dump(out, Json(seen_frames_));
      out += ",\"trajectory_every\":";
      append_dump(out, Json(model_.spec.output.trajectory_every));
      out += ",\"t\":";
      append_json_array(out, t_, append_json_number);
      out += ",\"position\":";
      append_base64(out, packed(position_));
      out += ",\"yaw\":";
      if (has_yaw_) {
        append_base64(out, packed(yaw_));
      } else {
        out += "null";
      }
      out += ",\"obstacle_center\":";
      if (model_.obstacles_move) {
        append_base64(out, packed(obstacle_center_));
      } else {
        out += "null";
      }
      out += '}';
    } else if (it.key() == "metrics") {
      out += "{\"stride\":";
      append_dump(out, Json(metric_stride_));
      out += ",\"rows\":";
      append_dump(out, Json(metrics_.front().size()));
      out += ",\"columns\":{";
      for (std::size_t c = 0; c < kMetricsColumns.size(); ++c) {
        if (c > 0) out += ',';
        append_dump(out, Json(kMetricsColumns[c]));
        out += ':';
        // A value that repeats the one before it (a zero, a scale of 1, a margin that held)
        // copies its text instead of formatting it again.
        std::uint64_t last = 0;  // the bits of the last value
        std::string last_text;
        append_json_array(out, metrics_[c], [&](std::string& o, const std::optional<double>& v) {
          if (!v) {
            o += "null";
            return;
          }
          if (last_text.empty() || std::bit_cast<std::uint64_t>(*v) != last) {
            last = std::bit_cast<std::uint64_t>(*v);
            last_text.clear();
            append_json_number(last_text, *v);
          }
          o += last_text;
        });
      }
      out += "}}";
    } else {
      append_dump(out, it.value());
    }
  }
  out += '}';
  out.append(page_template.substr(at + kReplayPlaceholder.size()));
  return out;
}

Json ReplayRecorder::data(const Json& summary, bool bulk) const {
  const Model& m = model_;
  const ScenarioSpec& spec = m.spec;
  Json d = Json::object();
  d["format"] = kReplayFormat;
  d["scenario"] = {{"name", spec.name},     {"description", spec.description},
                   {"source", spec.source}, {"seed", spec.seed},
                   {"dt", spec.dt},         {"duration", spec.duration}};
  d["run"] = {{"steps", value_at(summary, {"steps"})},
              {"sim_time", value_at(summary, {"sim_time"})},
              {"status", value_at(summary, {"status"})}};
  d["roles"] = Json::array();
  for (const Role r : {Role::kTarget, Role::kLeader, Role::kFollower})
    d["roles"].push_back(to_string(r));
  d["laws"] = Json::array();
  for (const ControlLaw law : {ControlLaw::kFormation, ControlLaw::kContainment, ControlLaw::kPath,
                               ControlLaw::kGoal, ControlLaw::kNone, ControlLaw::kMission}) {
    d["laws"].push_back(to_string(law));
  }
  d["kinds"] = m.kind_names;

  Json ids = Json::array(), role = Json::array(), kind = Json::array(), control = Json::array(),
       radius = Json::array(), unicycle = Json::array();
  Json goals = Json::array();
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const AgentParams& a = m.agents[ui];
    ids.push_back(m.ids[ui]);
    role.push_back(static_cast<int>(a.role));
    kind.push_back(m.kind[ui]);
    control.push_back(static_cast<int>(a.control));
    radius.push_back(a.role == Role::kTarget ? 0.0 : a.radius());
    unicycle.push_back(
        (a.dynamics() != nullptr && a.dynamics()->type == DynamicsType::kUnicycle) ? 1 : 0);
    if (a.goal != nullptr) {
      goals.push_back(
          {{"agent", i}, {"position", vec(*a.goal)}, {"tolerance", m.goal_tolerance[ui]}});
    }
  }
  d["agents"] = {{"count", m.agent_count},         {"id", std::move(ids)},
                 {"role", std::move(role)},        {"kind", std::move(kind)},
                 {"control", std::move(control)},  {"radius", std::move(radius)},
                 {"unicycle", std::move(unicycle)}};
  d["goals"] = std::move(goals);

  Json obstacles = Json::array();
  for (std::size_t k = 0; k < m.obstacle_geometry.size(); ++k) {
    const ObstacleGeometry& g = m.obstacle_geometry[k];
    obstacles.push_back({{"id", m.obstacle_ids[k]},
                         {"shape", to_string(g.shape)},
                         {"center", vec(m.obstacle_start[k])},
                         {"radius", g.radius},
                         {"half_height", g.half_height},
                         {"half_extents", vec(g.half_extents)},
                         {"yaw", std::atan2(g.sin_yaw, g.cos_yaw)}});
  }
  d["obstacles"] = std::move(obstacles);

  d["frames"] = nullptr;  // in its place among the keys; html() writes it
  if (bulk) {
    d["frames"] = {
        {"stride", frame_stride_},
        {"trajectory_frames", seen_frames_},
        {"trajectory_every", spec.output.trajectory_every},
        {"t", t_},
        {"position", packed(position_)},
        {"yaw", has_yaw_ ? Json(packed(yaw_)) : Json(nullptr)},
        {"obstacle_center", m.obstacles_move ? Json(packed(obstacle_center_)) : Json(nullptr)}};
  }
  Json link_sets = Json::array();
  for (const auto& edges : link_edges_) link_sets.push_back(packed(edges));
  d["links"] = {{"range", m.has_range_links},
                {"stride", link_stride_},
                {"frame", link_frame_},
                {"edges", std::move(link_sets)}};

  d["metrics"] = nullptr;
  if (bulk) {
    Json columns = Json::object();
    for (std::size_t c = 0; c < kMetricsColumns.size(); ++c) {
      Json column = Json::array();
      for (const std::optional<double>& v : metrics_[c])
        column.push_back(v ? Json(*v) : Json(nullptr));
      columns[kMetricsColumns[c]] = std::move(column);
    }
    d["metrics"] = {{"stride", metric_stride_},
                    {"rows", metrics_.front().size()},
                    {"columns", std::move(columns)}};
  }

  // Events for the charts: faults as injected and as first detected, the mission's phases.
  Json faults = Json::array();
  Json events = Json::array();
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (ui >= m.fault_at.size() || !std::isfinite(m.fault_at[ui])) continue;
    const double detected = ui < detected_at_.size() ? detected_at_[ui] : -1.0;
    faults.push_back({{"agent", i},
                      {"at", m.fault_at[ui]},
                      {"mode", to_string(m.fault_mode[ui])},
                      {"detected", detected >= 0.0 ? Json(detected) : Json(nullptr)}});
    events.push_back({{"t", m.fault_at[ui]}, {"label", m.ids[ui] + " fails"}});
    if (detected >= 0.0) events.push_back({{"t", detected}, {"label", m.ids[ui] + " detected"}});
  }
  d["faults"] = std::move(faults);
  Json outages = Json::array();
  for (const Model::Outage& o : m.outages) {
    outages.push_back({{"from", o.from}, {"to", o.to}, {"start", o.start}, {"end", o.end}});
  }
  d["outages"] = std::move(outages);
  Json mission = nullptr;
  if (spec.mission) {
    const MissionSpec& ms = *spec.mission;
    mission = {{"safe_zone", vec(ms.safe_zone)},
               {"safe_radius", ms.safe_radius},
               {"area", {{"min", vec(ms.area.min)}, {"max", vec(ms.area.max)}}}};
    const Json phases = value_at(summary, {"mission", "phases"});
    if (phases.is_array()) {
      for (const Json& p : phases) {
        if (p.contains("t") && p["t"].is_number() && p["t"].get<double>() > 0.0) {
          events.push_back({{"t", p["t"]}, {"label", p["name"]}});
        }
      }
    }
  }
  d["mission"] = std::move(mission);
  d["events"] = std::move(events);

  d["summary"] = {{"formation_final_error", value_at(summary, {"formation", "final_error"})},
                  {"formation_max_error", value_at(summary, {"formation", "max_error"})},
                  {"settling_time", value_at(summary, {"formation", "settling_time"})},
                  {"containment_followers", value_at(summary, {"containment", "followers"})},
                  {"containment_inside", value_at(summary, {"containment", "followers_inside"})},
                  {"containment_final_error", value_at(summary, {"containment", "final_error"})},
                  {"min_obstacle_margin", value_at(summary, {"safety", "min_obstacle_margin"})},
                  {"min_agent_margin", value_at(summary, {"safety", "min_agent_margin"})},
                  {"collisions", value_at(summary, {"safety", "collisions"})}};
  return d;
}

std::string replay_html(std::string_view page_template, const Json& data) {
  const std::size_t at = page_template.find(kReplayPlaceholder);
  if (at == std::string_view::npos)
    throw std::runtime_error("the replay template has no placeholder");
  const std::string json = data.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string out;
  out.reserve(page_template.size() + json.size() + 64);
  out.append(page_template.substr(0, at));
  // '<' occurs only inside JSON strings, where the escape reads back as '<'.
  append_escaped(out, json);
  out.append(page_template.substr(at + kReplayPlaceholder.size()));
  return out;
}

}  // namespace cohort
