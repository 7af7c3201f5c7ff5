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
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "cohort/io/builtin_scenarios.hpp"
#include "cohort/io/summary.hpp"
#include "cohort/model.hpp"
#include "cohort/simulation.hpp"
#include "io/law_reader.hpp"
#include "io/overrides.hpp"
#include "io/yaml_reader.hpp"

namespace cohort {
namespace {

using io::MapReader;
using io::read_enum_field;
using io::read_field;
using io::Value;

constexpr std::string_view kTopKeys[] = {"name",
                                         "description",
                                         "seed",
                                         "dt",
                                         "duration",
                                         "stop",
                                         "controller",
                                         "apf",
                                         "kinds",
                                         "agents",
                                         "obstacles",
                                         "generate",
                                         "scaling",
                                         "faults",
                                         "resilience",
                                         "mission",
                                         "graph",
                                         "metrics",
                                         "output",
                                         "expect",
                                         "network",
                                         "safety",
                                         "allow_initial_overlap"};
constexpr std::string_view kSafetyKeys[] = {"filter", "gamma"};
constexpr std::string_view kNetworkKeys[] = {"delay", "drop", "outages"};
constexpr std::string_view kOutageKeys[] = {"from", "to", "start", "end"};
constexpr std::string_view kStopKeys[] = {"goals_reached", "mission_done"};
constexpr std::string_view kControllerKeys[] = {"k_f",
                                                "gamma",
                                                "k_c",
                                                "mu",
                                                "switching",
                                                "boundary_layer",
                                                "k_att",
                                                "adaptive",
                                                "adaptation_rate",
                                                "adaptation_leak",
                                                "k_max"};
constexpr std::string_view kApfKeys[] = {"enabled",     "k_rep",     "d_safe",      "d_max",
                                         "d_min",       "escape",    "stall_speed", "stall_time",
                                         "escape_gain", "stall_pull"};
constexpr std::string_view kDynamicsKeys[] = {"type", "accel_max", "velocity_gain", "lookahead",
                                              "omega_max"};
constexpr std::string_view kKindKeys[] = {"radius",           "u_max",         "sensor_range",
                                          "senses_obstacles", "senses_agents", "comm_range",
                                          "planar",           "dynamics",      "control"};
constexpr std::string_view kAgentKeys[] = {"id",
                                           "role",
                                           "kind",
                                           "control",
                                           "radius",
                                           "u_max",
                                           "sensor_range",
                                           "senses_obstacles",
                                           "senses_agents",
                                           "comm_range",
                                           "planar",
                                           "dynamics",
                                           "start",
                                           "start_region",
                                           "heading",
                                           "offset",
                                           "reference",
                                           "goal",
                                           "goal_tolerance",
                                           "motion",
                                           "hears",
                                           "hears_only_listed",
                                           "comm_nearest_leaders",
                                           "external"};
constexpr std::string_view kRegionKeys[] = {"min", "max"};
constexpr std::string_view kMotionKeys[] = {"type",  "speed",     "amplitude", "frequency",
                                            "phase", "waypoints", "loop",      "velocity"};
constexpr std::string_view kStaticKeys[] = {"type"};
constexpr std::string_view kSinusoidKeys[] = {"type", "speed", "amplitude", "frequency", "phase"};
constexpr std::string_view kWaypointsKeys[] = {"type", "speed", "waypoints", "loop"};
constexpr std::string_view kVelocityKeys[] = {"type", "velocity"};
constexpr std::string_view kObstacleKeys[] = {"id",     "shape",        "center", "radius",
                                              "height", "half_extents", "yaw",    "motion"};
constexpr std::string_view kSphereKeys[] = {"id", "shape", "center", "radius", "motion"};
constexpr std::string_view kCylinderKeys[] = {"id",     "shape",  "center",
                                              "radius", "height", "motion"};
constexpr std::string_view kBoxKeys[] = {"id", "shape", "center", "half_extents", "yaw", "motion"};
constexpr std::string_view kGenerateKeys[] = {
    "swarms",          "leaders", "followers", "spacing",   "formation_radius",
    "obstacle_radius", "speed",   "amplitude", "frequency", "kind"};
constexpr std::string_view kScalingKeys[] = {"enabled", "look_ahead", "stations",
                                             "margin",  "min_factor", "rate"};
constexpr std::string_view kFaultKeys[] = {"agent", "at", "mode", "drift_velocity"};
constexpr std::string_view kStopFaultKeys[] = {"agent", "at", "mode"};
constexpr std::string_view kResilienceKeys[] = {"heartbeat_timeout", "reconfigure", "elect_leader",
                                                "formations"};
constexpr std::string_view kMissionKeys[] = {
    "explorers", "rescuers",     "lost",      "allocation",  "formation_radius", "search",
    "area",      "lane_spacing", "safe_zone", "safe_radius", "settle_error",     "rescued_hold"};
constexpr std::string_view kAllocationNames[] = {"auto", "fixed"};  // index 0 = automatic
constexpr std::string_view kSearchNames[] = {"sweep", "known"};     // index 0 = sweep
constexpr std::string_view kGraphKeys[] = {"allow"};
constexpr std::string_view kAllowNames[] = {"spanning_tree", "leader_reachable", "hull"};
constexpr std::string_view kMetricsKeys[] = {"settling_tolerance"};
constexpr std::string_view kOutputKeys[] = {"trajectory_every", "replay", "replay_samples"};
constexpr std::string_view kExpectKeys[] = {"min", "max", "equals"};

constexpr const char* kNameRule = "a name of letters, digits, '_' and '-'";

// generate.swarms: at least 3 agents each (target + 2 leaders), so more could never fit kMaxAgents.
constexpr int kMaxSwarms = static_cast<int>(kMaxAgents / 3);
// output.replay_samples: positions replay.html keeps (24 bytes each in memory while running).
constexpr int kMaxReplaySamples = 10'000'000;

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

void read_dynamics(const Value& value, DynamicsSpec& out) {
  const MapReader map(value, "a dynamics map");
  map.check_keys(kDynamicsKeys);
  read_enum_field(map, "type", out.type);
  read_field(map, "accel_max", out.accel_max, io::kRate);
  read_field(map, "velocity_gain", out.velocity_gain, io::kRate);
  read_field(map, "lookahead", out.lookahead, io::kBodySize);
  read_field(map, "omega_max", out.omega_max, io::kRate);
}

// The per-body fields KindSpec and AgentSpec share; absent keys keep what `out` holds.
template <class Body>
void read_body(const MapReader& map, Body& out) {
  read_field(map, "radius", out.radius, io::kBodySize);
  read_field(map, "u_max", out.u_max, io::kSpeed);
  read_field(map, "sensor_range", out.sensor_range, io::kLength);
  read_field(map, "senses_obstacles", out.senses_obstacles);
  read_field(map, "senses_agents", out.senses_agents);
  read_field(map, "comm_range", out.comm_range, io::kLengthOrZero);
  read_field(map, "planar", out.planar);
  if (auto dynamics = map.get("dynamics")) read_dynamics(*dynamics, out.dynamics);
}

PathSpec read_motion(const Value& value) {
  const MapReader map(value, "a motion map");
  map.check_keys(kMotionKeys);
  PathSpec motion;
  const Value type = map.require("type", "type: " + io::enum_choices<PathType>());
  motion.type = io::read_enum<PathType>(type);
  std::span<const std::string_view> known = kStaticKeys;
  switch (motion.type) {
    case PathType::kStatic:
      break;
    case PathType::kSinusoid:
      known = kSinusoidKeys;
      break;
    case PathType::kWaypoints:
      known = kWaypointsKeys;
      break;
    case PathType::kVelocity:
      known = kVelocityKeys;
      break;
  }
  map.check_keys(known, kMotionKeys, "to motion type " + std::string(to_string(motion.type)));
  read_field(map, "speed", motion.speed, io::kSpeedOrZero);
  read_field(map, "amplitude", motion.amplitude, io::kLengthOrZero);
  read_field(map, "frequency", motion.frequency, io::kFrequency);
  read_field(map, "phase", motion.phase, io::kAngle);
  read_field(map, "loop", motion.loop);
  read_field(map, "velocity", motion.velocity, io::kVelocity);
  const auto waypoints = map.get("waypoints");
  if (waypoints) {
    for (const Value& point : io::read_list(*waypoints, "points [x, y, z]")) {
      motion.waypoints.push_back(io::read_vec3(point, io::kCoordinate));
    }
  }
  if (motion.type == PathType::kWaypoints && motion.waypoints.empty()) {
    (waypoints ? *waypoints : type)
        .fail("motion type waypoints needs a non-empty list 'waypoints: [[x, y, z], ...]'");
  }
  return motion;
}

RegionSpec read_region(const Value& value) {
  const MapReader map(value, "a region {min: [x, y, z], max: [x, y, z]}");
  map.check_keys(kRegionKeys);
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

std::vector<KindSpec> read_kinds(const Value& value) {
  const MapReader kinds(value, "a map of kind name to kind");
  std::vector<KindSpec> out;
  for (const auto& [name, body] : kinds.entries()) {
    KindSpec kind;
    kind.name = name;
    if (!is_valid_name(name)) body.fail("expected a kind name: " + std::string(kNameRule));
    const MapReader map(body, "a kind map");
    map.check_keys(kKindKeys);
    read_body(map, kind);
    if (const auto control = map.get("control")) {
      kind.control.emplace();
      read_control(*control, *kind.control, kind.law);
    }
    out.push_back(std::move(kind));
  }
  return out;
}

// The kind called `name` (read from `node`); fails at `node` when `kinds` has no such key.
const KindSpec& find_kind(const Value& node, const std::string& name,
                          const std::vector<KindSpec>& kinds) {
  std::vector<std::string> names;
  for (const KindSpec& k : kinds) {
    if (k.name == name) return k;
    names.push_back(k.name);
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

AgentSpec read_agent(const Value& value, const std::vector<KindSpec>& kinds, AgentRefs& refs) {
  const MapReader map(value, "an agent map");
  map.check_keys(kAgentKeys);
  AgentSpec agent;
  refs.id = map.require("id", "id: " + std::string(kNameRule));
  agent.id = read_name(refs.id, "an agent id");
  agent.role = io::read_enum<Role>(map.require("role", "role: " + io::enum_choices<Role>()));

  const KindSpec* kind_of = nullptr;
  if (auto kind = map.get("kind")) {
    agent.kind = io::read_string(*kind);
    const KindSpec* found = &find_kind(*kind, agent.kind, kinds);
    kind_of = found;
    agent.radius = found->radius;
    agent.u_max = found->u_max;
    agent.sensor_range = found->sensor_range;
    agent.senses_obstacles = found->senses_obstacles;
    agent.senses_agents = found->senses_agents;
    agent.comm_range = found->comm_range;
    agent.planar = found->planar;
    agent.dynamics = found->dynamics;
  }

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
  read_body(map, agent);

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

  read_field(map, "heading", agent.heading, io::kAngle);
  read_field(map, "offset", agent.offset, io::kCoordinate);
  if (auto reference = map.get("reference")) {
    agent.reference = io::read_string(*reference);
    refs.reference = reference;
  }
  if (auto goal = map.get("goal")) agent.goal = io::read_vec3(*goal, io::kCoordinate);
  read_field(map, "goal_tolerance", agent.goal_tolerance, io::kLength);
  if (auto motion = map.get("motion")) agent.motion = read_motion(*motion);
  if (auto hears = map.get("hears")) {
    for (const Value& heard : io::read_list(*hears, "agent ids")) {
      agent.hears.push_back(io::read_string(heard));
      refs.hears.push_back(heard);
    }
  }
  if (auto external = map.get("external")) agent.external = io::read_bool(*external);
  if (auto only = map.get("hears_only_listed")) {
    agent.hears_only_listed = io::read_bool(*only);
    if (agent.hears_only_listed && !(agent.comm_range > 0.0)) {
      only->fail(
          "hears_only_listed needs comm_range > 0 (the listed agents are heard only within it), "
          "got comm_range " +
          io::format_number(agent.comm_range) + "; give 'comm_range' here or in the kind");
    }
    if (agent.hears_only_listed && agent.hears.empty()) {
      only->fail(
          "hears_only_listed needs a non-empty 'hears: [ids]' naming the agents this one may "
          "hear");
    }
  }
  if (auto nearest = map.get("comm_nearest_leaders")) {
    read_field(map, "comm_nearest_leaders", agent.comm_nearest_leaders, 0, 1000);
    if (agent.comm_nearest_leaders > 0 && !(agent.comm_range > 0.0)) {
      nearest->fail(
          "comm_nearest_leaders limits the links within comm_range, so it needs "
          "comm_range > 0; give 'comm_range' here or in the kind");
    }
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
  map.check_keys(kObstacleKeys);
  ObstacleSpec obstacle;
  obstacle.shape = io::read_enum<ObstacleShape>(
      map.require("shape", "shape: " + io::enum_choices<ObstacleShape>()));
  std::span<const std::string_view> known = kSphereKeys;
  if (obstacle.shape == ObstacleShape::kCylinder) known = kCylinderKeys;
  if (obstacle.shape == ObstacleShape::kBox) known = kBoxKeys;
  map.check_keys(known, kObstacleKeys, "to shape " + std::string(to_string(obstacle.shape)));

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
    read_field(map, "yaw", obstacle.yaw, io::kAngle);
  } else {
    obstacle.radius =
        io::read_number(map.require("radius", "radius: a number in (0, 1e6]"), io::kLength);
    read_field(map, "height", obstacle.height, io::kLengthOrZero);
  }
  if (auto motion = map.get("motion")) obstacle.motion = read_motion(*motion);
  obstacle.where = value.where();
  obstacle.where.key = value.path + " (id " + obstacle.id + ")";
  return obstacle;
}

// A tiny scenario with every optional part of the summary present (formation slots, a follower,
// scaling, a fault, the mission), summarized after one step: the summary's keys as summary.cpp
// writes them, so the `expect:` check cannot drift from it.
constexpr const char* kSummaryProbe = R"(name: summary_keys
duration: 0.01
scaling: {enabled: true}
faults: [{agent: R2, at: 100}]
mission: {explorers: [E], rescuers: [R1, R2], lost: [F], search: known, safe_zone: [0, 0]}
agents:
  - {id: E, role: target, control: mission, start: [0, 0]}
  - {id: R1, role: leader, start: [2, 0], hears: [E]}
  - {id: R2, role: leader, start: [-2, 0], hears: [E]}
  - {id: F, role: follower, start: [0, 1], hears: [R1, R2]}
obstacles:
  - {shape: sphere, center: [0, 20], radius: 1}
graph: {allow: [spanning_tree, leader_reachable, hull]}
)";

const Json& summary_skeleton() {
  static const Json skeleton = [] {
    const Model model = compile(load_scenario_text(kSummaryProbe, "summary_keys"));
    Simulation sim(model, {1});
    sim.step();
    return summarize(sim, 0.0);
  }();
  return skeleton;
}

// Every path to a value of the skeleton, arrays through their element 0 ("a.b.0.c").
void leaf_paths(const Json& node, const std::string& prefix, std::vector<std::string>& out) {
  if (!prefix.empty()) out.push_back(prefix);
  const std::string dot = prefix.empty() ? "" : prefix + ".";
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it)
      leaf_paths(it.value(), dot + it.key(), out);
  } else if (node.is_array() && !node.empty()) {
    leaf_paths(node.front(), dot + "0", out);
  }
}

// True when `path` names a value of a summary (summary.cpp find_path): object keys by name,
// array elements by index; below an array the skeleton has empty, anything is accepted.
bool is_summary_path(const std::string& path) {
  const Json* node = &summary_skeleton();
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t dot = std::min(path.find('.', begin), path.size());
    const std::string part = path.substr(begin, dot - begin);
    begin = dot + 1;
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) return false;
      node = &*it;
    } else if (node->is_array()) {
      if (part.empty() ||
          !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        return false;
      }
      if (node->empty()) return true;
      node = &node->front();
    } else {
      return false;  // a single value has nothing inside it
    }
  }
  return true;
}

std::vector<ExpectCheck> read_expect(const Value& value) {
  const MapReader checks(value, "a map of summary path to {min, max, equals}");
  std::vector<ExpectCheck> out;
  for (const auto& [path, bounds] : checks.entries()) {
    if (path.empty()) bounds.fail("expected a summary path such as formation.final_error");
    if (!is_summary_path(path)) {
      std::vector<std::string> paths;
      leaf_paths(summary_skeleton(), "", paths);
      const std::vector<std::string_view> views(paths.begin(), paths.end());
      const std::string guess = io::nearest(path, views);
      bounds.fail("'" + path + "' names no value of summary.json" +
                  (guess.empty() ? "; see the summary.json keys in docs/scenarios.md"
                                 : "; did you mean '" + guess + "'?"));
    }
    const MapReader map(bounds, "a map with any of min, max, equals");
    map.check_keys(kExpectKeys);
    ExpectCheck check;
    check.path = path;
    if (auto min = map.get("min")) check.min = io::read_number(*min, io::kFinite);
    const auto max = map.get("max");
    if (max) check.max = io::read_number(*max, io::kFinite);
    if (auto equals = map.get("equals")) {
      if (!equals->node.IsScalar()) {
        equals->fail("expected a single value to compare with, got " + io::describe(equals->node));
      }
      check.equals = equals->node.Scalar();
    }
    if (!check.min && !check.max && !check.equals) {
      bounds.fail("expected at least one of min, max, equals");
    }
    if (check.min && check.max && *check.min > *check.max) {
      max->fail("expected max >= min (" + io::format_number(*check.min) + "), got " +
                io::format_number(*check.max));
    }
    check.where = bounds.where();
    out.push_back(std::move(check));
  }
  return out;
}

void read_controller(const Value& value, ControllerSpec& c) {
  const MapReader map(value, "a controller map");
  map.check_keys(kControllerKeys);
  read_field(map, "k_f", c.k_f, io::kRate);
  read_field(map, "gamma", c.gamma, io::kSpeedOrZero);
  read_field(map, "k_c", c.k_c, io::kRate);
  read_field(map, "mu", c.mu, io::kSpeedOrZero);
  read_enum_field(map, "switching", c.switching);
  read_field(map, "boundary_layer", c.boundary_layer, io::kLength);
  read_field(map, "k_att", c.k_att, io::kRate);
  read_field(map, "adaptive", c.adaptive);
  read_field(map, "adaptation_rate", c.adaptation_rate, io::kRateOrZero);
  read_field(map, "adaptation_leak", c.adaptation_leak, io::kRateOrZero);
  read_field(map, "k_max", c.k_max, io::kRate);
  if (c.k_max < c.k_f || c.k_max < c.k_c) {
    const std::string bound = "k_max >= k_f (" + io::format_number(c.k_f) + ") and >= k_c (" +
                              io::format_number(c.k_c) + ")";
    const auto k_max = map.get("k_max");
    const auto culprit = k_max ? k_max : map.get(c.k_max < c.k_f ? "k_f" : "k_c");
    (culprit ? *culprit : value)
        .fail("expected " + bound + ", got k_max " + io::format_number(c.k_max));
  }
}

void read_apf(const Value& value, ApfSpec& apf) {
  const MapReader map(value, "an apf map");
  map.check_keys(kApfKeys);
  read_field(map, "enabled", apf.enabled);
  read_field(map, "k_rep", apf.k_rep, io::kRate);
  read_field(map, "d_safe", apf.d_safe, io::kBodySizeOrZero);
  read_field(map, "d_max", apf.d_max, io::kLength);
  read_field(map, "d_min", apf.d_min, io::kLength);
  read_field(map, "escape", apf.escape);
  read_field(map, "stall_speed", apf.stall_speed, io::kSpeed);
  read_field(map, "stall_time", apf.stall_time, io::kTime);
  read_field(map, "stall_pull", apf.stall_pull, io::kSpeed);
  read_field(map, "escape_gain", apf.escape_gain, io::kRate);
  if (apf.d_min >= apf.d_max) {
    if (auto d_min = map.get("d_min")) {
      d_min->fail("expected d_min in (0, d_max) = (0, " + io::format_number(apf.d_max) + "), got " +
                  io::format_number(apf.d_min));
    }
    map.get("d_max")->fail("expected d_max > d_min (" + io::format_number(apf.d_min) + "), got " +
                           io::format_number(apf.d_max));
  }
}

// `generate:`. The lattice bounds keep every swarm's start clear of its neighbours' (spacing) and
// of the obstacles between them (obstacle_radius).
GenerateSpec read_generate(const Value& value, const std::vector<KindSpec>& kinds) {
  const MapReader map(value, "a generate map");
  map.check_keys(kGenerateKeys);
  GenerateSpec g;
  read_field(map, "swarms", g.swarms, 0, kMaxSwarms);
  read_field(map, "leaders", g.leaders, 2, 1000);
  read_field(map, "followers", g.followers, 0, 1000);
  read_field(map, "spacing", g.spacing, io::kLength);
  read_field(map, "formation_radius", g.formation_radius, io::kLength);
  read_field(map, "obstacle_radius", g.obstacle_radius, io::kLengthOrZero);
  read_field(map, "speed", g.speed, io::kSpeedOrZero);
  read_field(map, "amplitude", g.amplitude, io::kLengthOrZero);
  read_field(map, "frequency", g.frequency, io::kFrequency);
  if (auto kind = map.get("kind")) {
    g.kind = io::read_string(*kind);
    if (!g.kind.empty()) find_kind(*kind, g.kind, kinds);
  }

  const auto spacing = map.get("spacing");
  const auto radius = map.get("formation_radius");
  const double min_spacing = 2.0 * (g.formation_radius + 1.0);
  if (!(g.spacing > min_spacing)) {
    if (spacing) {
      spacing->fail("expected spacing > 2 * (formation_radius + 1) = " +
                    io::format_number(min_spacing) + ", got " + io::format_number(g.spacing));
    }
    (radius ? *radius : value)
        .fail("expected formation_radius < spacing / 2 - 1 = " +
              io::format_number(g.spacing / 2.0 - 1.0) + " with the default spacing " +
              io::format_number(g.spacing) + ", got " + io::format_number(g.formation_radius) +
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
    (spacing ? *spacing : (radius ? *radius : value))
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

// `scaling:`; absent keys keep their defaults.
void read_scaling(const Value& value, ScalingSpec& s) {
  const MapReader map(value, "a scaling map");
  map.check_keys(kScalingKeys);
  read_field(map, "enabled", s.enabled);
  read_field(map, "look_ahead", s.look_ahead, io::kLength);
  read_field(map, "stations", s.stations, 1, 1000);
  read_field(map, "margin", s.margin, io::kLengthOrZero);
  read_field(map, "min_factor", s.min_factor, io::Range{0.0, true, 1.0, false});
  read_field(map, "rate", s.rate, io::kRate);
}

// `faults:`, after the agents: each names an agent of `agents`, at most one fault per agent.
std::vector<FaultSpec> read_faults(const Value& value, const std::vector<AgentSpec>& agents) {
  std::vector<std::string> ids;
  ids.reserve(agents.size());
  for (const AgentSpec& a : agents) ids.push_back(a.id);
  const std::unordered_set<std::string_view> known(ids.begin(), ids.end());
  std::map<std::string, std::size_t> seen;
  std::vector<FaultSpec> out;
  const std::vector<Value> list = io::read_list(value, "faults {agent, at, mode, drift_velocity}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const MapReader map(list[i], "a fault map {agent, at, mode, drift_velocity}");
    map.check_keys(kFaultKeys);
    FaultSpec fault;
    read_enum_field(map, "mode", fault.mode);
    if (fault.mode != FaultMode::kDrift) {
      map.check_keys(kStopFaultKeys, kFaultKeys,
                     "to fault mode " + std::string(to_string(fault.mode)) +
                         " (a stopped agent does not move; use 'mode: drift' to give it a "
                         "drift_velocity)");
    }
    const Value agent = map.require("agent", "agent: the id of an agent of 'agents'");
    fault.agent = io::read_string(agent);
    if (!known.contains(fault.agent)) {
      agent.fail(
          "unknown agent id '" + fault.agent + "'" + suggestion(fault.agent, ids) +
          (ids.empty() ? "; no agents are listed under 'agents'" : "; agents: " + list_names(ids)));
    }
    const auto [it, inserted] = seen.emplace(fault.agent, i);
    if (!inserted) {
      agent.fail("agent '" + fault.agent + "' already has a fault (faults[" +
                 std::to_string(it->second) + "]); give each agent at most one fault");
    }
    fault.at =
        io::read_number(map.require("at", "at: the time of the fault in s, >= 0"), io::kTimeOrZero);
    read_field(map, "drift_velocity", fault.drift_velocity, io::kVelocity);
    fault.where = list[i].where();
    out.push_back(std::move(fault));
  }
  return out;
}

// `network:`: delay, loss and outages of the links; outages name agents of `agents`.
NetworkSpec read_network(const Value& value, const std::vector<AgentSpec>& agents) {
  const MapReader map(value, "a network map {delay, drop, outages}");
  map.check_keys(kNetworkKeys);
  NetworkSpec n;
  read_field(map, "delay", n.delay, io::kTimeOrZero);
  read_field(map, "drop", n.drop, io::Range{0.0, false, 1.0, true});
  const auto outages = map.get("outages");
  if (!outages) return n;
  std::vector<std::string> ids;
  ids.reserve(agents.size());
  for (const AgentSpec& a : agents) ids.push_back(a.id);
  const std::unordered_set<std::string_view> known(ids.begin(), ids.end());
  const std::vector<Value> list = io::read_list(*outages, "outages {from, to, start, end}");
  for (const Value& item : list) {
    const MapReader o(item, "an outage map {from, to, start, end}");
    o.check_keys(kOutageKeys);
    OutageSpec out;
    for (const char* key : {"from", "to"}) {
      const Value id = o.require(key, std::string(key) + ": an agent id");
      std::string& field = std::string(key) == "from" ? out.from : out.to;
      field = io::read_string(id);
      if (!known.contains(field)) {
        id.fail("unknown agent id '" + field + "'" + suggestion(field, ids) +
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

// `resilience:`. Entry k of `formations` is the formation for k + 1 followers: k + 1 points.
void read_resilience(const Value& value, ResilienceSpec& r) {
  const MapReader map(value, "a resilience map");
  map.check_keys(kResilienceKeys);
  read_field(map, "heartbeat_timeout", r.heartbeat_timeout, io::kTime);
  read_field(map, "reconfigure", r.reconfigure);
  read_field(map, "elect_leader", r.elect_leader);
  const auto formations = map.get("formations");
  if (!formations) return;
  r.where = formations->where();
  const std::vector<Value> entries =
      io::read_list(*formations, "formations (entry k a list of k + 1 points)");
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Value& entry = entries[k];
    const auto count = [](std::size_t n) {
      return std::to_string(n) + (n == 1 ? " point" : " points");
    };
    const std::string need = "exactly " + count(k + 1) +
                             " (entry k is the formation for k + 1 followers, so formations[" +
                             std::to_string(k) + "] has " + std::to_string(k + 1) + ")";
    if (!entry.node.IsSequence()) {
      entry.fail("expected a list of " + need + ", got " + io::describe(entry.node));
    }
    const std::vector<Value> points = io::read_list(entry, "points [x, y, z]");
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
    for (const Value& point : points) offsets.push_back(io::read_vec3(point, io::kCoordinate));
    r.formations.push_back(std::move(offsets));
  }
}

// `mission.area`: the field to search, a non-empty rectangle in x-y (z is not used).
RegionSpec read_area(const Value& value) {
  const MapReader map(value, "an area {min: [x, y], max: [x, y]}");
  map.check_keys(kRegionKeys);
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
  map.check_keys(kMissionKeys);
  MissionSpec m;
  std::vector<std::string> ids;
  ids.reserve(agents.size());
  for (const AgentSpec& a : agents) ids.push_back(a.id);
  std::unordered_map<std::string_view, const AgentSpec*> by_id;
  for (const AgentSpec& a : agents) by_id.emplace(a.id, &a);
  // Each id listed so far: the element that listed it and the list's role.
  std::map<std::string, std::pair<std::string, const char*>> listed;
  const auto read_ids = [&](const Value& list, const char* role, bool explorer) {
    std::vector<std::string> out;
    for (const Value& item : io::read_list(list, "agent ids")) {
      std::string id = io::read_string(item);
      const auto found = by_id.find(id);
      if (found == by_id.end()) {
        item.fail("unknown agent id '" + id + "'" + suggestion(id, ids) +
                  (ids.empty() ? "; no agents are listed under 'agents'"
                               : "; agents: " + list_names(ids)));
      }
      const auto [it, inserted] = listed.emplace(id, std::pair{item.path, role});
      if (!inserted) {
        if (std::string_view(it->second.second) == role) {
          item.fail("'" + id + "' is listed twice (also " + it->second.first +
                    "); list each id once");
        }
        item.fail("'" + id + "' is already " + it->second.second + " (" + it->second.first +
                  "); an agent takes one mission role: explorer, rescuer or lost");
      }
      if (explorer && found->second->control != ControlLaw::kMission) {
        item.fail("explorer '" + id + "' has control " + to_string(found->second->control) +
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

  if (auto allocation = map.get("allocation")) {
    m.automatic_allocation = io::read_choice(*allocation, kAllocationNames) == 0;
  }
  read_field(map, "formation_radius", m.formation_radius, io::kLength);
  if (auto search = map.get("search")) m.sweep = io::read_choice(*search, kSearchNames) == 0;
  if (m.sweep) {
    m.area = read_area(map.require(
        "area",
        "area: {min: [x, y], max: [x, y]}, the field to sweep (needed with search: sweep)"));
  } else if (auto area = map.get("area")) {
    m.area = read_area(*area);
  }
  read_field(map, "lane_spacing", m.lane_spacing, io::kLength);
  m.safe_zone = io::read_vec3(map.require("safe_zone", "safe_zone: [x, y], where everyone returns"),
                              io::kCoordinate);
  read_field(map, "safe_radius", m.safe_radius, io::kLength);
  read_field(map, "settle_error", m.settle_error, io::kLength);
  read_field(map, "rescued_hold", m.rescued_hold, io::kTimeOrZero);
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

GraphSpec read_graph(const Value& value) {
  const MapReader map(value, "a graph map");
  map.check_keys(kGraphKeys);
  GraphSpec graph;
  if (auto allow = map.get("allow")) {
    for (const Value& item : io::read_list(*allow, "assumption names")) {
      const std::string name = item.node.IsScalar() ? item.node.Scalar() : "";
      if (std::find(std::begin(kAllowNames), std::end(kAllowNames), name) ==
          std::end(kAllowNames)) {
        const std::string guess = name.empty() ? "" : io::nearest(name, kAllowNames);
        item.fail("expected one of " + io::join(kAllowNames, "|") + ", got " +
                  io::describe(item.node) +
                  (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
      }
      graph.allow.push_back(name);
    }
  }
  return graph;
}

ScenarioSpec interpret(const Value& root) {
  const MapReader top(root, "a scenario map");
  top.check_keys(kTopKeys);
  ScenarioSpec spec;
  spec.name = read_name(top.require("name", "name: " + std::string(kNameRule)), "a scenario name");
  read_field(top, "description", spec.description);
  if (auto seed = top.get("seed")) spec.seed = io::read_uint64(*seed);
  read_field(top, "dt", spec.dt, io::Range{0.0, true, 1.0, false});
  read_field(top, "duration", spec.duration, io::kTime);
  read_field(top, "allow_initial_overlap", spec.allow_initial_overlap);
  if (auto stop = top.get("stop")) {
    const MapReader map(*stop, "a stop map");
    map.check_keys(kStopKeys);
    read_field(map, "goals_reached", spec.stop.goals_reached);
    read_field(map, "mission_done", spec.stop.mission_done);
  }
  if (auto controller = top.get("controller")) read_controller(*controller, spec.controller);
  if (auto apf = top.get("apf")) read_apf(*apf, spec.apf);
  if (auto safety = top.get("safety")) {
    const MapReader map(*safety, "a safety map {filter, gamma}");
    map.check_keys(kSafetyKeys);
    read_enum_field(map, "filter", spec.safety.filter);
    read_field(map, "gamma", spec.safety.gamma, io::Range{0.0, true, 1.0, false});
  }
  if (auto kinds = top.get("kinds")) spec.kinds = read_kinds(*kinds);

  if (auto generate = top.get("generate")) spec.generate = read_generate(*generate, spec.kinds);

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
    AgentSpec agent = read_agent(items[i], spec.kinds, refs[i]);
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
        (id_node ? *id_node : list[i])
            .fail("duplicate obstacle id '" + obstacle.id + "' (also obstacles[" +
                  std::to_string(it->second) + "]); give every obstacle its own id");
      }
      spec.obstacles.push_back(std::move(obstacle));
    }
  }
  if (auto scaling = top.get("scaling")) read_scaling(*scaling, spec.scaling);
  if (auto faults = top.get("faults")) spec.faults = read_faults(*faults, spec.agents);
  if (auto resilience = top.get("resilience")) read_resilience(*resilience, spec.resilience);
  if (auto mission = top.get("mission")) spec.mission = read_mission(*mission, spec.agents);
  if (auto network = top.get("network")) spec.network = read_network(*network, spec.agents);
  check_mission_control(spec, refs);
  if (auto graph = top.get("graph")) spec.graph = read_graph(*graph);
  if (auto metrics = top.get("metrics")) {
    const MapReader map(*metrics, "a metrics map");
    map.check_keys(kMetricsKeys);
    read_field(map, "settling_tolerance", spec.metrics.settling_tolerance, io::kLength);
  }
  if (auto output = top.get("output")) {
    const MapReader map(*output, "an output map");
    map.check_keys(kOutputKeys);
    read_field(map, "trajectory_every", spec.output.trajectory_every, 1, 1000000000);
    read_field(map, "replay", spec.output.replay);
    read_field(map, "replay_samples", spec.output.replay_samples, 1, kMaxReplaySamples);
  }
  if (auto expect = top.get("expect")) spec.expect = read_expect(*expect);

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
