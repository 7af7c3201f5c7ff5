#include "cohort/io/scenario_loader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/model.hpp"
#include "io/expect_reader.hpp"
#include "io/law_reader.hpp"
#include "io/overrides.hpp"
#include "io/scenario_fields.hpp"
#include "io/yaml_reader.hpp"

// The tables of io/scenario_fields.hpp read every key that needs nothing but its own value; what
// is here reads the rest (required keys, keys that name agents or kinds) and makes the
// cross-field checks, at the key each one blames.

namespace cohort::io {

// `motion:`: `type` first, then only the keys of that type.
PathSpec read_motion(const Value& value) {
  const MapReader map(value, "a motion map");
  check_fields(map, kMotionFields);
  PathSpec motion;
  const Value type = map.require("type", "type: " + enum_choices<PathType>());
  motion.type = read_enum<PathType>(type);
  check_variant(map, kMotionFields, variant_bit(motion.type),
                "to motion type " + std::string(to_string(motion.type)));
  read_fields(map, kMotionFields, motion, variant_bit(motion.type));
  if (motion.type == PathType::kWaypoints && motion.waypoints.empty()) {
    map.get("waypoints")
        .value_or(type)
        .fail("motion type waypoints needs a non-empty list 'waypoints: [[x, y, z], ...]'");
  }
  return motion;
}

void read_allow(const Value& value, GraphSpec& out, const Field<GraphSpec>& /*f*/) {
  for (const Value& item : read_list(value, "assumption names")) {
    const std::string name = item.node.IsScalar() ? item.node.Scalar() : "";
    if (std::find(std::begin(kAllowNames), std::end(kAllowNames), name) == std::end(kAllowNames)) {
      const std::string guess = name.empty() ? "" : nearest(name, kAllowNames);
      item.fail("expected one of " + join(kAllowNames, "|") + ", got " + describe(item.node) +
                (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
    }
    out.allow.push_back(name);
  }
}

// Entry k of `formations` is the formation for k + 1 followers: k + 1 points.
void read_formations(const Value& value, ResilienceSpec& r, const Field<ResilienceSpec>& /*f*/) {
  r.where = value.where();
  const std::vector<Value> entries =
      read_list(value, "formations (entry k a list of k + 1 points)");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Value& entry = entries[k];
    const auto count = [](std::size_t n) {
      return std::to_string(n) + (n == 1 ? " point" : " points");
    };
    const std::string need = "exactly " + count(k + 1) +
                             " (entry k is the formation for k + 1 followers, so formations[" +
                             std::to_string(k) + "] has " + std::to_string(k + 1) + ")";
    if (!entry.node.IsSequence()) {
      entry.fail("expected a list of " + need + ", got " + describe(entry.node));
    }
    const std::vector<Value> points = read_list(entry, "points [x, y, z]");
    if (points.size() != k + 1) {
      const bool numbers =
          !points.empty() && std::all_of(points.begin(), points.end(),
                                         [](const Value& p) { return p.node.IsScalar(); });
      entry.fail("expected " + need + ", got " +
                 (numbers ? "a single point (a list of " + std::to_string(points.size()) +
                                " numbers); write one point as [[x, y, z]]"
                          : count(points.size())));
    }
    std::vector<Vec3> offsets;
    offsets.reserve(points.size());
    for (const Value& point : points) offsets.push_back(read_vec3(point, kCoordinate));
    r.formations.push_back(std::move(offsets));
  }
}

void check_controller(const MapReader& map, const ControllerSpec& c) {
  if (c.k_max < c.k_f || c.k_max < c.k_c) {
    const std::string bound =
        "k_max >= k_f (" + format_number(c.k_f) + ") and >= k_c (" + format_number(c.k_c) + ")";
    const auto k_max = map.get("k_max");
    const auto culprit = k_max ? k_max : map.get(c.k_max < c.k_f ? "k_f" : "k_c");
    culprit.value_or(map.self())
        .fail("expected " + bound + ", got k_max " + format_number(c.k_max));
  }
}

void check_apf(const MapReader& map, const ApfSpec& apf) {
  if (apf.d_min >= apf.d_max) {
    if (auto d_min = map.get("d_min")) {
      d_min->fail("expected d_min in (0, d_max) = (0, " + format_number(apf.d_max) + "), got " +
                  format_number(apf.d_min));
    }
    map.get("d_max")->fail("expected d_max > d_min (" + format_number(apf.d_min) + "), got " +
                           format_number(apf.d_max));
  }
}

// `period: N` or `period: [lo, hi]` (each agent's drawn in [lo, hi]).
void read_period(const Value& value, AsynchronySpec& out, const Field<AsynchronySpec>& /*f*/) {
  if (!value.node.IsSequence()) {
    out.period = out.period_max = read_int(value, 1, kMaxAsyncSteps);
    return;
  }
  const std::vector<Value> ends = read_list(value, "a period [lo, hi], steps");
  if (ends.size() != 2) {
    value.fail("expected a period in steps or a range [lo, hi] of two integers, got a list of " +
               std::to_string(ends.size()));
  }
  out.period = read_int(ends[0], 1, kMaxAsyncSteps);
  out.period_max = read_int(ends[1], 1, kMaxAsyncSteps);
  if (out.period_max < out.period) {
    ends[1].fail("expected hi >= lo (" + std::to_string(out.period) + "), got " +
                 std::to_string(out.period_max));
  }
}

std::string write_period(const AsynchronySpec& a, const Field<AsynchronySpec>& /*f*/) {
  if (a.period == a.period_max) return std::to_string(a.period);
  return "[" + std::to_string(a.period) + ", " + std::to_string(a.period_max) + "]";
}

void check_asynchrony(const MapReader& map, const AsynchronySpec& a) {
  // A tick may be late by less than a period, so ticks keep their order (docs/network.md).
  if (a.jitter >= a.period) {
    map.get("jitter")->fail("expected jitter < the shortest period (" + std::to_string(a.period) +
                            " steps), got " + std::to_string(a.jitter));
  }
}

}  // namespace cohort::io

namespace cohort {
namespace {

// asynchrony.max_delay against dt: a whole number of steps, at least the longest hold (a period
// plus a late tick, less the step the command acts in), at most kMaxAsyncSteps.
void check_max_delay(const io::MapReader& top, const ScenarioSpec& spec) {
  const auto section = top.get("asynchrony");
  if (!section || !section->node.IsMap()) return;
  const AsynchronySpec& a = spec.asynchrony;
  const double steps = a.max_delay / spec.dt;
  const double whole = std::round(steps);
  const int hold = a.period_max + a.jitter - 1;
  const auto at = io::MapReader(*section).get("max_delay");
  const io::Value where = at ? *at : *section;
  const std::string dt = "dt = " + io::format_number(spec.dt) + " s";
  if (std::fabs(steps - whole) > 1e-9 * std::max(1.0, whole)) {
    where.fail("expected a whole number of steps of " + dt + ", got " +
               io::format_number(a.max_delay) + " s = " + io::format_number(steps) + " steps");
  }
  if (whole > io::kMaxAsyncSteps) {
    where.fail("expected at most " + std::to_string(io::kMaxAsyncSteps) + " steps of " + dt +
               ", got " + io::format_number(whole));
  }
  if (whole < hold) {
    where.fail("expected at least period + jitter - 1 = " + std::to_string(hold) + " steps (" +
               io::format_number(hold * spec.dt) + " s at " + dt +
               "): a command is held until the next tick's acts, got " + io::format_number(whole) +
               " steps");
  }
}

using io::check_fields;
using io::MapReader;
using io::read_fields;
using io::Value;

constexpr const char* kNameRule = "a name of letters, digits, '_' and '-'";

bool is_valid_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string read_name(const Value& value, std::string_view what) {
  std::string name = io::read_string(value);
  if (!is_valid_name(name)) {
    value.fail("expected " + std::string(what) + ": " + kNameRule + ", got '" + name + "'");
  }
  return name;
}

// "; did you mean 'x'?" or "", for messages about names.
std::string suggestion(std::string_view word, const std::vector<std::string>& names) {
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string guess = io::nearest(word, views);
  return guess.empty() ? "" : "; did you mean '" + guess + "'?";
}

std::string list_names(const std::vector<std::string>& names) {
  const std::vector<std::string_view> views(names.begin(), names.end());
  return io::join(views, ", ");
}

// The ids of `agents`, in order, and the agent of each id.
std::vector<std::string> agent_ids(const std::vector<AgentSpec>& agents) {
  std::vector<std::string> ids;
  ids.reserve(agents.size());
  for (const AgentSpec& a : agents) ids.push_back(a.id);
  return ids;
}

// Fails at `node` unless `id` is one of `ids`.
void expect_agent_id(const Value& node, const std::string& id,
                     const std::vector<std::string>& ids) {
  if (std::find(ids.begin(), ids.end(), id) != ids.end()) return;
  node.fail(
      "unknown agent id '" + id + "'" + suggestion(id, ids) +
      (ids.empty() ? "; no agents are listed under 'agents'" : "; agents: " + list_names(ids)));
}

RegionSpec read_region(const Value& value) {
  const MapReader map(value, "a region {min: [x, y, z], max: [x, y, z]}");
  check_fields(map, io::kRegionFields);
  RegionSpec region;
  region.min = io::read_vec3(map.require("min", "min: [x, y, z]"), io::kCoordinate);
  const Value max = map.require("max", "max: [x, y, z]");
  region.max = io::read_vec3(max, io::kCoordinate);
  if (region.min.x > region.max.x || region.min.y > region.max.y || region.min.z > region.max.z) {
    max.fail("expected max >= min in every coordinate, got min " + io::format_vec3(region.min) +
             " and max " + io::format_vec3(region.max));
  }
  return region;
}

// A kind, and an agent with nothing of its own but that kind (what read_agent starts from).
struct Kind {
  KindSpec spec;
  AgentSpec agent;
};

std::vector<Kind> read_kinds(const Value& value) {
  const MapReader kinds(value, "a map of kind name to kind");
  std::vector<Kind> out;
  for (const auto& [name, body] : kinds.entries()) {
    if (!is_valid_name(name)) body.fail("expected a kind name: " + std::string(kNameRule));
    const MapReader map(body, "a kind map");
    check_fields(map, io::kBodyFields<KindSpec>, io::kKindFields);
    Kind kind;
    kind.spec.name = name;
    read_fields(map, io::kBodyFields<KindSpec>, kind.spec);
    read_fields(map, io::kBodyFields<AgentSpec>, kind.agent);
    if (const auto control = map.get("control")) {
      kind.spec.control.emplace();
      read_control(*control, *kind.spec.control, kind.spec.law);
    }
    out.push_back(std::move(kind));
  }
  return out;
}

// The kind called `name` (read from `node`); fails at `node` when `kinds` has no such key.
const Kind& find_kind(const Value& node, const std::string& name, const std::vector<Kind>& kinds) {
  std::vector<std::string> names;
  for (const Kind& k : kinds) {
    if (k.spec.name == name) return k;
    names.push_back(k.spec.name);
  }
  node.fail("unknown kind '" + name + "'" + suggestion(name, names) +
            (names.empty() ? "; no kinds are defined under 'kinds'"
                           : "; kinds defined: " + list_names(names)));
}

// The nodes of an agent that name other agents, kept for the checks after all are read.
struct AgentRefs {
  Value id;
  std::optional<Value> control;
  std::optional<Value> reference;
  std::vector<Value> hears;
};

AgentSpec read_agent(const Value& value, const std::vector<Kind>& kinds, AgentRefs& refs) {
  const MapReader map(value, "an agent map");
  check_fields(map, io::kAgentHeadFields, io::kBodyFields<AgentSpec>, io::kAgentTailFields);
  refs.id = map.require("id", "id: " + std::string(kNameRule));
  std::string id = read_name(refs.id, "an agent id");
  const Role role = io::read_enum<Role>(map.require("role", "role: " + io::enum_choices<Role>()));
  // Resolution order: the agent's own key, its kind's, the built-in default.
  AgentSpec agent;
  const KindSpec* kind_of = nullptr;
  if (auto kind = map.get("kind")) {
    const std::string name = io::read_string(*kind);
    const Kind& found = find_kind(*kind, name, kinds);
    agent = found.agent;
    agent.kind = name;
    kind_of = &found.spec;
  }
  agent.id = std::move(id);
  agent.role = role;
  switch (agent.role) {
    case Role::kTarget:
      agent.control = ControlLaw::kPath;
      break;
    case Role::kLeader:
      agent.control = ControlLaw::kFormation;
      break;
    case Role::kFollower:
      agent.control = ControlLaw::kContainment;
      break;
  }
  if (kind_of != nullptr && kind_of->control) {
    agent.control = *kind_of->control;
    agent.law = kind_of->law;
  }
  const auto control = map.get("control");
  if (control) read_control(*control, agent.control, agent.law);
  refs.control = control;
  read_fields(map, io::kBodyFields<AgentSpec>, agent);

  const auto start = map.get("start");
  const auto region = map.get("start_region");
  if (start && region) {
    region->fail("give either 'start' or 'start_region', not both");
  }
  if (!start && !region) {
    value.fail(
        "missing key 'start'; give 'start: [x, y, z]' or 'start_region: {min: [x, y, z], "
        "max: [x, y, z]}'");
  }
  if (start) agent.start = io::read_vec3(*start, io::kCoordinate);
  if (region) agent.start_region = read_region(*region);
  read_fields(map, io::kAgentTailFields, agent);
  if (auto reference = map.get("reference")) {
    agent.reference = io::read_string(*reference);
    refs.reference = reference;
  }
  if (auto hears = map.get("hears")) {
    for (const Value& heard : io::read_list(*hears, "agent ids")) {
      agent.hears.push_back(io::read_string(heard));
      refs.hears.push_back(heard);
    }
  }

  // Cross-field checks.
  if (auto only = map.get("hears_only_listed"); only && agent.hears_only_listed) {
    if (!(agent.comm_range > 0.0)) {
      only->fail(
          "hears_only_listed needs comm_range > 0 (the listed agents are heard only within it), "
          "got comm_range " +
          io::format_number(agent.comm_range) + "; give 'comm_range' here or in the kind");
    }
    if (agent.hears.empty()) {
      only->fail(
          "hears_only_listed needs a non-empty 'hears: [ids]' naming the agents this one may "
          "hear");
    }
  }
  if (auto nearest = map.get("comm_nearest_leaders");
      nearest && agent.comm_nearest_leaders > 0 && !(agent.comm_range > 0.0)) {
    nearest->fail(
        "comm_nearest_leaders limits the links within comm_range, so it needs "
        "comm_range > 0; give 'comm_range' here or in the kind");
  }
  if (agent.control == ControlLaw::kGoal && !agent.goal) {
    control->fail("control goal needs a goal point: add 'goal: [x, y, z]'");
  }
  return agent;
}

// Checks that need every agent: unique ids, and `hears`/`reference` naming other agents.
void check_agent_refs(const std::vector<AgentSpec>& agents, const std::vector<AgentRefs>& refs) {
  std::map<std::string, std::size_t> index;
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto [it, inserted] = index.emplace(agents[i].id, i);
    if (!inserted) {
      refs[i].id.fail("duplicate agent id '" + agents[i].id + "' (also agents[" +
                      std::to_string(it->second) + "]); give every agent its own id");
    }
    ids.push_back(agents[i].id);
  }
  const auto check = [&](const Value& node, const std::string& id, const std::string& self,
                         const char* what) {
    if (id == self)
      node.fail("an agent cannot " + std::string(what) + " itself; name another agent");
    if (!index.contains(id)) {
      node.fail("unknown agent id '" + id + "'" + suggestion(id, ids) +
                "; agents: " + list_names(ids));
    }
  };
  std::unordered_set<std::string_view> heard;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const AgentSpec& agent = agents[i];
    heard.clear();
    for (std::size_t j = 0; j < agent.hears.size(); ++j) {
      check(refs[i].hears[j], agent.hears[j], agent.id, "hear");
      if (!heard.insert(agent.hears[j]).second) {
        refs[i].hears[j].fail("'" + agent.hears[j] + "' is listed twice; list each id once");
      }
    }
    if (refs[i].reference && !agent.reference.empty()) {
      check(*refs[i].reference, agent.reference, agent.id, "reference");
    }
  }
}

ObstacleSpec read_obstacle(const Value& value, std::size_t index, std::optional<Value>& id_node) {
  const MapReader map(value, "an obstacle map");
  check_fields(map, io::kObstacleFields);
  ObstacleSpec obstacle;
  obstacle.shape = io::read_enum<ObstacleShape>(
      map.require("shape", "shape: " + io::enum_choices<ObstacleShape>()));
  const std::uint32_t shape = io::variant_bit(obstacle.shape);
  io::check_variant(map, io::kObstacleFields, shape,
                    "to shape " + std::string(to_string(obstacle.shape)));

  id_node = map.get("id");
  obstacle.id =
      id_node ? read_name(*id_node, "an obstacle id") : "obstacle" + std::to_string(index);
  obstacle.center = io::read_vec3(map.require("center", "center: [x, y, z]"), io::kCoordinate);
  if (obstacle.shape == ObstacleShape::kBox) {
    const Value half = map.require("half_extents", "half_extents: [x, y, z], each > 0");
    if (half.node.IsSequence() && half.node.size() != 3) {
      half.fail("expected three half-extents [x, y, z], each > 0, got a list of " +
                std::to_string(half.node.size()));
    }
    obstacle.half_extents = io::read_vec3(half, io::kLength);
  } else {
    obstacle.radius =
        io::read_number(map.require("radius", "radius: a number in (0, 1e6]"), io::kLength);
  }
  read_fields(map, io::kObstacleFields, obstacle, shape);
  obstacle.where = value.where();
  obstacle.where.key = value.path + " (id " + obstacle.id + ")";
  return obstacle;
}

// `generate:`. The lattice bounds keep every swarm's start clear of its neighbours' (spacing) and
// of the obstacles between them (obstacle_radius).
GenerateSpec read_generate(const Value& value, const std::vector<Kind>& kinds) {
  const MapReader map(value, "a generate map");
  check_fields(map, io::kGenerateFields);
  GenerateSpec g;
  read_fields(map, io::kGenerateFields, g);
  if (auto kind = map.get("kind"); kind && !g.kind.empty()) find_kind(*kind, g.kind, kinds);

  const auto spacing = map.get("spacing");
  const auto radius = map.get("formation_radius");
  const double min_spacing = 2.0 * (g.formation_radius + 1.0);
  if (!(g.spacing > min_spacing)) {
    if (spacing) {
      spacing->fail("expected spacing > 2 * (formation_radius + 1) = " +
                    io::format_number(min_spacing) + ", got " + io::format_number(g.spacing));
    }
    radius.value_or(value).fail("expected formation_radius < spacing / 2 - 1 = " +
                                io::format_number(g.spacing / 2.0 - 1.0) +
                                " with the default spacing " + io::format_number(g.spacing) +
                                ", got " + io::format_number(g.formation_radius) +
                                "; or give a larger 'spacing'");
  }
  const double max_obstacle = g.spacing / 2.0 - g.formation_radius - 1.0;
  if (!(g.obstacle_radius < max_obstacle)) {
    if (auto obstacle = map.get("obstacle_radius")) {
      obstacle->fail("expected obstacle_radius < spacing / 2 - formation_radius - 1 = " +
                     io::format_number(max_obstacle) +
                     " (so no obstacle overlaps a swarm's start)" + ", got " +
                     io::format_number(g.obstacle_radius));
    }
    (spacing ? *spacing : radius.value_or(value))
        .fail("the default obstacle_radius " + io::format_number(g.obstacle_radius) +
              " needs spacing / 2 - formation_radius - 1 > " +
              io::format_number(g.obstacle_radius) + ", got " + io::format_number(max_obstacle) +
              "; give a larger spacing, a smaller formation_radius or a smaller obstacle_radius "
              "(0 = no obstacles)");
  }
  // The lattice is ceil(sqrt(swarms)) swarms wide: keep its far corner within the coordinate
  // bound every written point has.
  const double side = std::ceil(std::sqrt(static_cast<double>(g.swarms)));
  if (side * g.spacing > io::kMaxCoordinate) {
    (spacing ? *spacing : *map.get("swarms"))
        .fail("the field of " + std::to_string(g.swarms) + " swarms " +
              io::format_number(g.spacing) + " m apart is " + io::format_number(side * g.spacing) +
              " m wide, more than " + io::format_number(io::kMaxCoordinate) +
              " m; generate fewer swarms or a smaller spacing");
  }
  return g;
}

// `faults:`, after the agents: each names an agent of `agents`, at most one fault per agent.
std::vector<FaultSpec> read_faults(const Value& value, const std::vector<AgentSpec>& agents) {
  const std::vector<std::string> ids = agent_ids(agents);
  std::map<std::string, std::size_t> seen;
  std::vector<FaultSpec> out;
  const std::vector<Value> list = io::read_list(value, "faults {agent, at, mode, drift_velocity}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader map(list[i], "a fault map {agent, at, mode, drift_velocity}");
    check_fields(map, io::kFaultFields);
    FaultSpec fault;
    if (auto mode = map.get("mode")) fault.mode = io::read_enum<FaultMode>(*mode);
    const std::uint32_t mode = io::variant_bit(fault.mode);
    if (fault.mode != FaultMode::kDrift) {
      io::check_variant(map, io::kFaultFields, mode,
                        "to fault mode " + std::string(to_string(fault.mode)) +
                            " (a stopped agent does not move; use 'mode: drift' to give it a "
                            "drift_velocity)");
    }
    const Value agent = map.require("agent", "agent: the id of an agent of 'agents'");
    fault.agent = io::read_string(agent);
    expect_agent_id(agent, fault.agent, ids);
    const auto [it, inserted] = seen.emplace(fault.agent, i);
    if (!inserted) {
      agent.fail("agent '" + fault.agent + "' already has a fault (faults[" +
                 std::to_string(it->second) + "]); give each agent at most one fault");
    }
    fault.at =
        io::read_number(map.require("at", "at: the time of the fault in s, >= 0"), io::kTimeOrZero);
    read_fields(map, io::kFaultFields, fault, mode);
    fault.where = list[i].where();
    out.push_back(std::move(fault));
  }
  return out;
}

// `network:`: delay, loss and outages of the links; outages name agents of `agents`.
NetworkSpec read_network(const Value& value, const std::vector<AgentSpec>& agents) {
  const MapReader map(value, "a network map {delay, drop, outages}");
  check_fields(map, io::kNetworkFields);
  NetworkSpec n;
  read_fields(map, io::kNetworkFields, n);
  const auto outages = map.get("outages");
  if (!outages) return n;
  const std::vector<std::string> ids = agent_ids(agents);
  for (const Value& item : io::read_list(*outages, "outages {from, to, start, end}")) {
    const MapReader o(item, "an outage map {from, to, start, end}");
    check_fields(o, io::kOutageFields);
    OutageSpec out;
    for (std::string* field : {&out.from, &out.to}) {
      const char* key = field == &out.from ? "from" : "to";
      const Value id = o.require(key, std::string(key) + ": an agent id");
      *field = io::read_string(id);
      if (std::find(ids.begin(), ids.end(), *field) == ids.end()) {
        id.fail("unknown agent id '" + *field + "'" + suggestion(*field, ids) +
                "; agents: " + list_names(ids));
      }
    }
    out.start =
        io::read_number(o.require("start", "start: when the outage begins, s"), io::kTimeOrZero);
    const Value end = o.require("end", "end: when it ends, s");
    out.end = io::read_number(end, io::kTimeOrZero);
    if (!(out.end > out.start)) {
      end.fail("expected end > start (" + io::format_number(out.start) + "), got " +
               io::format_number(out.end));
    }
    out.where = item.where();
    n.outages.push_back(std::move(out));
  }
  return n;
}

// `mission.area`: the field to search, a non-empty rectangle in x-y (z is not used).
RegionSpec read_area(const Value& value) {
  const MapReader map(value, "an area {min: [x, y], max: [x, y]}");
  check_fields(map, io::kRegionFields);
  RegionSpec area;
  area.min = io::read_vec3(map.require("min", "min: [x, y]"), io::kCoordinate);
  const Value max = map.require("max", "max: [x, y]");
  area.max = io::read_vec3(max, io::kCoordinate);
  if (!(area.min.x < area.max.x) || !(area.min.y < area.max.y)) {
    max.fail("expected max > min in x and in y (a rectangle to search), got min " +
             io::format_vec3(area.min) + " and max " + io::format_vec3(area.max));
  }
  return area;
}

// `mission:`, after the agents: the three lists name agents of `agents`, each id in at most one
// list and once; every explorer has control mission; the rescuers split evenly, >= 2 each.
MissionSpec read_mission(const Value& value, const std::vector<AgentSpec>& agents) {
  const MapReader map(value, "a mission map");
  check_fields(map, io::kMissionFields);
  MissionSpec m;
  const std::vector<std::string> ids = agent_ids(agents);
  std::unordered_map<std::string_view, const AgentSpec*> by_id;
  for (const AgentSpec& a : agents) by_id.emplace(a.id, &a);
  // Each id listed so far: the element that listed it and the list's role.
  std::map<std::string, std::pair<std::string, const char*>> listed;
  const auto read_ids = [&](const Value& list, const char* role, bool explorer) {
    std::vector<std::string> out;
    for (const Value& item : io::read_list(list, "agent ids")) {
      std::string id = io::read_string(item);
      expect_agent_id(item, id, ids);
      const AgentSpec& found = *by_id.at(id);
      const auto [it, inserted] = listed.emplace(id, std::pair{item.path, role});
      if (!inserted) {
        if (std::string_view(it->second.second) == role) {
          item.fail("'" + id + "' is listed twice (also " + it->second.first +
                    "); list each id once");
        }
        item.fail("'" + id + "' is already " + it->second.second + " (" + it->second.first +
                  "); an agent takes one mission role: explorer, rescuer or lost");
      }
      if (explorer && found.control != ControlLaw::kMission) {
        item.fail("explorer '" + id + "' has control " + to_string(found.control) +
                  "; an explorer needs 'control: mission' in its agent entry");
      }
      out.push_back(std::move(id));
    }
    return out;
  };

  const Value explorers = map.require(
      "explorers", "explorers: a non-empty list of the ids of the agents with control mission");
  m.explorers = read_ids(explorers, "an explorer", true);
  if (m.explorers.empty()) {
    explorers.fail(
        "expected a non-empty list of explorer ids (agents with control: mission), got an empty "
        "list");
  }
  const Value rescuers =
      map.require("rescuers", "rescuers: a list of agent ids, at least 2 per explorer");
  m.rescuers = read_ids(rescuers, "a rescuer", false);
  const std::size_t n = m.explorers.size();
  if (m.rescuers.size() < 2 * n || m.rescuers.size() % n != 0) {
    rescuers.fail("expected the same number of rescuers for each of the " + std::to_string(n) +
                  (n == 1 ? " explorer" : " explorers") + ", at least 2 each: a multiple of " +
                  std::to_string(n) + " that is >= " + std::to_string(2 * n) + ", got " +
                  std::to_string(m.rescuers.size()));
  }
  if (auto lost = map.get("lost")) m.lost = read_ids(*lost, "lost", false);

  read_fields(map, io::kMissionFields, m);
  if (m.sweep) {
    m.area = read_area(map.require(
        "area",
        "area: {min: [x, y], max: [x, y]}, the field to sweep (needed with search: sweep)"));
  } else if (auto area = map.get("area")) {
    m.area = read_area(*area);
  }
  m.safe_zone = io::read_vec3(map.require("safe_zone", "safe_zone: [x, y], where everyone returns"),
                              io::kCoordinate);
  m.where = value.where();
  return m;
}

// An agent with control mission is one of the mission's explorers (reported at its `control`).
void check_mission_control(const ScenarioSpec& spec, const std::vector<AgentRefs>& refs) {
  for (std::size_t i = 0; i < spec.agents.size(); ++i) {
    const AgentSpec& agent = spec.agents[i];
    if (agent.control != ControlLaw::kMission) continue;
    const Value& control = *refs[i].control;  // never a role's default
    if (!spec.mission) {
      control.fail("control mission needs a 'mission:' section that lists '" + agent.id +
                   "' under 'explorers'");
    }
    const std::vector<std::string>& explorers = spec.mission->explorers;
    if (std::find(explorers.begin(), explorers.end(), agent.id) == explorers.end()) {
      control.fail("agent '" + agent.id +
                   "' has control mission but is not one of mission.explorers (" +
                   list_names(explorers) + "); add it to 'explorers' or give it another control");
    }
  }
}

ScenarioSpec interpret(const Value& root) {
  const MapReader top(root, "a scenario map");
  check_fields(top, io::kTopFields);
  ScenarioSpec spec;
  spec.name = read_name(top.require("name", "name: " + std::string(kNameRule)), "a scenario name");
  // Every key and section that needs only itself (io::kTopFields), then the ones that name
  // kinds or agents.
  read_fields(top, io::kTopFields, spec);
  std::vector<Kind> kinds;
  if (auto list = top.get("kinds")) kinds = read_kinds(*list);
  for (const Kind& kind : kinds) spec.kinds.push_back(kind.spec);

  if (auto generate = top.get("generate")) spec.generate = read_generate(*generate, kinds);

  // With generated swarms the list may be empty or missing; without, there must be an agent.
  const bool generated = spec.generate.swarms > 0;
  std::vector<Value> items;
  if (auto agents = top.get("agents"); agents || !generated) {
    const Value list =
        agents ? *agents
               : top.require("agents",
                             "agents: a non-empty list of agents (or 'generate: {swarms: N}' to "
                             "generate swarms of them)");
    items = io::read_list(list, "agents");
    if (items.empty() && !generated) {
      list.fail(
          "expected a non-empty list of agents, got an empty list; or generate swarms of agents "
          "with 'generate: {swarms: N}'");
    }
  }
  std::vector<AgentRefs> refs(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    AgentSpec agent = read_agent(items[i], kinds, refs[i]);
    agent.where = items[i].where();
    agent.where.key = items[i].path + " (id " + agent.id + ")";
    spec.agents.push_back(std::move(agent));
  }
  check_agent_refs(spec.agents, refs);

  if (auto obstacles = top.get("obstacles")) {
    std::map<std::string, std::size_t> seen;
    const std::vector<Value> list = io::read_list(*obstacles, "obstacles");
    for (std::size_t i = 0; i < list.size(); ++i) {
      std::optional<Value> id_node;
      ObstacleSpec obstacle = read_obstacle(list[i], i, id_node);
      const auto [it, inserted] = seen.emplace(obstacle.id, i);
      if (!inserted) {
        id_node.value_or(list[i]).fail("duplicate obstacle id '" + obstacle.id +
                                       "' (also obstacles[" + std::to_string(it->second) +
                                       "]); give every obstacle its own id");
      }
      spec.obstacles.push_back(std::move(obstacle));
    }
  }
  if (auto faults = top.get("faults")) spec.faults = read_faults(*faults, spec.agents);
  if (auto mission = top.get("mission")) spec.mission = read_mission(*mission, spec.agents);
  if (auto network = top.get("network")) spec.network = read_network(*network, spec.agents);
  check_mission_control(spec, refs);
  check_max_delay(top, spec);
  if (auto expect = top.get("expect")) spec.expect = io::read_expect(*expect);

  // What the run will need, refused at the key that asks for too much (compile checks again).
  if (const SizeProblem problem = check_run_size(spec); !problem.key.empty()) {
    std::optional<Value> at;
    const std::size_t dot = problem.key.find('.');
    if (dot == std::string::npos) {
      at = top.get(problem.key);
      if (!at && problem.key == "duration") at = top.get("dt");
    } else if (auto section = top.get(problem.key.substr(0, dot));
               section && section->node.IsMap()) {
      at = MapReader(*section).get(problem.key.substr(dot + 1));
      if (!at) at = section;
    }
    Value where = at ? *at : root;
    if (!at) where.path = problem.key;
    where.fail(problem.message);
  }
  return spec;
}

}  // namespace

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  std::string key = text.substr(0, eq);
  const std::size_t first = key.find_first_not_of(" \t");
  key =
      first == std::string::npos ? "" : key.substr(first, key.find_last_not_of(" \t") - first + 1);
  if (eq == std::string::npos || key.empty()) {
    throw ScenarioError(
        {"--set", 0, 0, ""},
        "expected KEY=VALUE (e.g. controller.k_f=2 or agents.L1.start=[1,2]), got '" + text + "'");
  }
  return {key, text.substr(eq + 1)};
}

ScenarioSpec load_scenario_text(const std::string& text, const std::string& source,
                                std::span<const Override> overrides) {
  if (text.size() > io::kMaxScenarioBytes) {
    throw ScenarioError({source, 0, 0, ""}, "the scenario is " + std::to_string(text.size()) +
                                                " bytes, more than the limit of " +
                                                std::to_string(io::kMaxScenarioBytes >> 20) +
                                                " MiB");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp's own guard (its message is only "bad file"): say what is wrong.
    throw ScenarioError({source, e.mark.line + 1, e.mark.column + 1, ""},
                        "YAML nested too deep for the parser (maps and lists inside each other); "
                        "a scenario may nest at most " +
                            std::to_string(io::kMaxNesting) + " levels");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError({source, e.mark.line + 1, e.mark.column + 1, ""},
                        "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) {
    throw ScenarioError(
        {source, 0, 0, ""},
        "the scenario is empty; expected a map with at least 'name' and 'agents' (or "
        "'generate')");
  }
  if (!root.IsMap()) {
    throw ScenarioError(
        {source, root.Mark().line + 1, root.Mark().column + 1, ""},
        "expected a map of scenario keys (name, agents, ...) at the top level, got " +
            io::describe(root));
  }
  try {
    io::OverrideRecord record = io::apply_overrides(root, overrides);
    io::check_tree(root, source);
    const io::Document doc(source, std::move(record));
    ScenarioSpec spec = interpret(Value{&doc, root, root.Mark(), ""});
    spec.source = source;
    return spec;
  } catch (const YAML::Exception& e) {
    // Every access above is checked first; this only keeps a yaml-cpp surprise a ScenarioError.
    throw ScenarioError({source, e.mark.line + 1, e.mark.column + 1, ""}, e.msg);
  }
}

ScenarioSpec load_scenario_file(const std::string& path, std::span<const Override> overrides) {
  // Non-blocking open: a FIFO without a writer must not hang here; fstat then says what it is.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw ScenarioError({path, 0, 0, ""},
                        std::string("cannot open the scenario file: ") + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    throw ScenarioError({path, 0, 0, ""},
                        std::string("cannot read the scenario file: ") + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) {
    throw ScenarioError({path, 0, 0, ""}, "is a directory; expected a scenario .yaml file");
  }
  if (!S_ISREG(info.st_mode)) {
    const char* what = S_ISFIFO(info.st_mode)   ? "a FIFO"
                       : S_ISCHR(info.st_mode)  ? "a character device"
                       : S_ISBLK(info.st_mode)  ? "a block device"
                       : S_ISSOCK(info.st_mode) ? "a socket"
                                                : "not a regular file";
    throw ScenarioError({path, 0, 0, ""}, std::string("is ") + what +
                                              ", not a regular file; expected a scenario .yaml "
                                              "file");
  }
  const auto too_large = [&](std::uint64_t bytes) {
    return ScenarioError({path, 0, 0, ""}, "the file is " + std::to_string(bytes) +
                                               " bytes, more than the limit of " +
                                               std::to_string(io::kMaxScenarioBytes >> 20) +
                                               " MiB for a scenario file");
  };
  if (static_cast<std::uint64_t>(info.st_size) > io::kMaxScenarioBytes) {
    throw too_large(static_cast<std::uint64_t>(info.st_size));
  }
  // Read at most one byte past the limit: a file that grows while it is read is refused too.
  std::string text;
  text.resize(static_cast<std::size_t>(info.st_size) + 1);
  std::size_t used = 0;
  while (true) {
    if (used == text.size()) {
      if (text.size() > io::kMaxScenarioBytes) throw too_large(text.size());
      text.resize(std::min(text.size() * 2 + 4096, io::kMaxScenarioBytes + 1));
    }
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      throw ScenarioError({path, 0, 0, ""},
                          std::string("cannot read the scenario file: ") + std::strerror(errno));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  if (used > io::kMaxScenarioBytes) throw too_large(used);
  text.resize(used);
  return load_scenario_text(text, path, overrides);
}

ScenarioSpec load_scenario(const std::string& path_or_name, std::span<const Override> overrides) {
  if (const BuiltinScenario* builtin = find_builtin(path_or_name)) {
    return load_scenario_text(builtin->text, builtin->path, overrides);
  }
  std::error_code ec;
  if (std::filesystem::exists(path_or_name, ec)) return load_scenario_file(path_or_name, overrides);
  std::vector<std::string> names;
  for (const BuiltinScenario& b : builtin_scenarios()) names.emplace_back(b.name);
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::string guess = io::nearest(path_or_name, views);
  throw ScenarioError({path_or_name, 0, 0, ""},
                      "no such file and no built-in scenario of that name" +
                          (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                          "; give a path to a .yaml file or one of the built-in scenarios: " +
                          (names.empty() ? "(none)" : list_names(names)));
}

}  // namespace cohort
