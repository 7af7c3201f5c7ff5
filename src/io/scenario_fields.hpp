#pragma once
// The field table of every scenario section (fields.hpp): each key once, in the order the valid
// keys are listed in messages and written to scenario.resolved.yaml. Adding a scalar key is its
// member in spec.hpp, one row here and its row in docs/scenarios.md (tests/unit/
// scenario_keys_test.cpp checks the docs against these tables: key, unit, range, default).
//
// Rows `.needed()` or `.by_hand()` are read by scenario_loader.cpp (they are required, name other
// agents, or keep their node for a later check); cross-field checks are the functions a section
// names after its table.

#include <string>
#include <string_view>
#include <vector>

#include "cohort/model.hpp"
#include "cohort/spec.hpp"
#include "io/fields.hpp"
#include "io/law_reader.hpp"

namespace cohort::io {

// generate.swarms: at least 3 agents each (target + 2 leaders), so more could never fit kMaxAgents.
inline constexpr int kMaxSwarms = static_cast<int>(kMaxAgents / 3);
// output.replay_samples: positions replay.html keeps (24 bytes each in memory while running).
inline constexpr int kMaxReplaySamples = 10'000'000;

inline constexpr Range kUnitInterval{0.0, true, 1.0, false};  // (0, 1]
inline constexpr Range kProbability{0.0, false, 1.0, true};   // [0, 1)

inline constexpr std::string_view kAllocationNames[] = {"auto", "fixed"};  // [0] = automatic
inline constexpr std::string_view kSearchNames[] = {"sweep", "known"};     // [0] = sweep
inline constexpr std::string_view kAllowNames[] = {"spanning_tree", "leader_reachable", "hull"};

// ---- Readers, writers and cross-field checks the tables name (scenario_loader.cpp). ----

PathSpec read_motion(const Value& value);
void read_allow(const Value& value, GraphSpec& out, const Field<GraphSpec>& f);
void read_formations(const Value& value, ResilienceSpec& out, const Field<ResilienceSpec>& f);
void check_controller(const MapReader& map, const ControllerSpec& c);
void check_apf(const MapReader& map, const ApfSpec& apf);
void read_period(const Value& value, AsynchronySpec& out, const Field<AsynchronySpec>& f);
std::string write_period(const AsynchronySpec& a, const Field<AsynchronySpec>& f);
void check_asynchrony(const MapReader& map, const AsynchronySpec& a);

// asynchrony: periods, offsets and jitters in steps; max_delay in whole steps of dt.
inline constexpr int kMaxAsyncSteps = 10'000;

inline std::string point_list(const std::vector<Vec3>& points) {
  std::string out = "[";
  for (std::size_t i = 0; i < points.size(); ++i) out += (i ? ", " : "") + format_vec3(points[i]);
  return out + "]";
}

// `{min: [x, y, z], max: [x, y, z]}`: a start region, the mission's area.
inline constexpr Field<RegionSpec> kRegionFields[] = {
    field<&RegionSpec::min>("min", kCoordinate, "m", "lowest corner").needed(),
    field<&RegionSpec::max>("max", kCoordinate, "m", "highest corner").needed(),
};
inline std::string region_text(const RegionSpec& r) { return flow_map(kRegionFields, r); }

// ---- controller, apf, safety, stop, metrics, output, scaling ----

inline constexpr Field<StopSpec> kStopFields[] = {
    field<&StopSpec::goals_reached>("goals_reached", "stop once every agent with a goal is there"),
    field<&StopSpec::mission_done>("mission_done", "stop once every rescue explorer is done"),
};

inline constexpr Field<ControllerSpec> kControllerFields[] = {
    field<&ControllerSpec::k_f>("k_f", kRate, "1/s", "formation gain of (9)"),
    field<&ControllerSpec::gamma>("gamma", kSpeedOrZero, "m/s", "formation switching gain (9)"),
    field<&ControllerSpec::k_c>("k_c", kRate, "1/s", "containment gain of (14)"),
    field<&ControllerSpec::mu>("mu", kSpeedOrZero, "m/s", "containment switching gain (14)"),
    field<&ControllerSpec::switching>("switching", "the discontinuous term of (9)/(14)"),
    field<&ControllerSpec::boundary_layer>("boundary_layer", kLength, "m", "eps of sat/tanh"),
    field<&ControllerSpec::k_att>("k_att", kRate, "1/s", "goal attraction"),
    field<&ControllerSpec::adaptive>("adaptive", "adapt k_f, k_c online"),
    field<&ControllerSpec::adaptation_rate>("adaptation_rate", kRateOrZero, "1/(s m^2)",
                                            "rate of the adaptation"),
    field<&ControllerSpec::adaptation_leak>("adaptation_leak", kRateOrZero, "1/s",
                                            "leak back towards the initial gain"),
    field<&ControllerSpec::k_max>("k_max", kRate, "1/s", "upper bound of adapted gains"),
};

inline constexpr Field<ApfSpec> kApfFields[] = {
    field<&ApfSpec::enabled>("enabled", "add the repulsive forces (27)"),
    field<&ApfSpec::k_rep>("k_rep", kRate, "m^3/s", "gain of (20)/(24)"),
    field<&ApfSpec::d_safe>("d_safe", kBodySizeOrZero, "m", "buffer of (5)/(6)"),
    field<&ApfSpec::d_max>("d_max", kLength, "m", "activation distance of (20)/(24)"),
    field<&ApfSpec::d_min>("d_min", kLength, "m", "the force below it is the force at it"),
    field<&ApfSpec::escape>("escape", "walk round a local minimum"),
    field<&ApfSpec::stall_speed>("stall_speed", kSpeed, "m/s", "a stall moves less than this"),
    field<&ApfSpec::stall_time>("stall_time", kTime, "s", "how long the stall must last"),
    field<&ApfSpec::stall_pull>("stall_pull", kSpeed, "m/s", "a stall asks for more than this"),
    field<&ApfSpec::escape_gain>("escape_gain", kRate, "", "escape speed / the pull"),
};

inline constexpr Field<SafetySpec> kSafetyFields[] = {
    field<&SafetySpec::filter>("filter", "none or the barrier-condition filter"),
    field<&SafetySpec::gamma>("gamma", kUnitInterval, "", "h(t + dt) >= (1 - gamma) h(t)"),
    field<&SafetySpec::delay_margin>("delay_margin", "margins allow for asynchrony.max_delay")
        .when_set(),
    field<&SafetySpec::infeasible>("infeasible", "stop, or relax every condition by the least")
        .when_set(),
};

inline constexpr Field<MetricsSpec> kMetricsFields[] = {
    field<&MetricsSpec::settling_tolerance>("settling_tolerance", kLength, "m",
                                            "formation error bound of settling_time"),
};

inline constexpr Field<OutputSpec> kOutputFields[] = {
    field<&OutputSpec::trajectory_every>("trajectory_every", integers(1, 1'000'000'000), "steps",
                                         "trajectory.csv decimation"),
    field<&OutputSpec::replay>("replay", "write replay.html"),
    field<&OutputSpec::replay_samples>("replay_samples", integers(1, kMaxReplaySamples),
                                       "positions", "the most positions replay.html keeps"),
};

inline constexpr Field<ScalingSpec> kScalingFields[] = {
    field<&ScalingSpec::enabled>("enabled", "scale the formation to the passage (10)-(11)"),
    field<&ScalingSpec::look_ahead>("look_ahead", kLength, "m", "how far ahead it measures"),
    field<&ScalingSpec::stations>("stations", integers(1, 1000), "", "measuring points"),
    field<&ScalingSpec::margin>("margin", kLengthOrZero, "m", "clearance beyond r + d_safe"),
    field<&ScalingSpec::min_factor>("min_factor", kUnitInterval, "", "the smallest factor"),
    field<&ScalingSpec::rate>("rate", kRate, "1/s", "how fast the factor may change"),
};

// ---- kinds and agents ----

inline constexpr Field<DynamicsSpec> kDynamicsFields[] = {
    field<&DynamicsSpec::type>("type", "single_integrator (1), double_integrator, unicycle"),
    field<&DynamicsSpec::accel_max>("accel_max", kRate, "m/s^2", "acceleration bound"),
    field<&DynamicsSpec::velocity_gain>("velocity_gain", kRate, "1/s", "a = k_v (u - v)"),
    field<&DynamicsSpec::lookahead>("lookahead", kBodySize, "m", "controlled point ahead"),
    field<&DynamicsSpec::omega_max>("omega_max", kRate, "rad/s", "turn-rate bound"),
};

// The per-body keys of a kind (KindSpec) and of an agent (AgentSpec), which overrides its kind's.
template <class Body>
inline constexpr Field<Body> kBodyFields[] = {
    field<&Body::radius>("radius", kBodySize, "m", "body radius r_i"),
    field<&Body::u_max>("u_max", kSpeed, "m/s", "speed bound of (1)"),
    field<&Body::sensor_range>("sensor_range", kLength, "m", "what its own sensor sees"),
    field<&Body::senses_obstacles>("senses_obstacles", "has an obstacle sensor"),
    field<&Body::senses_agents>("senses_agents", "sees other agents for (23)-(25)"),
    field<&Body::comm_range>("comm_range", kLengthOrZero, "m", "hears any agent within it"),
    field<&Body::planar>("planar", "z stays at its start value"),
    section<&Body::dynamics, kDynamicsFields>("dynamics", "a dynamics map",
                                              "what turns u into motion"),
};

inline constexpr Field<PathSpec> kMotionFields[] = {
    field<&PathSpec::type>("type", "static, sinusoid (18), waypoints, velocity").needed(),
    field<&PathSpec::speed>("speed", kSpeedOrZero, "m/s", "along x (sinusoid), the path")
        .only(variant_bits(PathType::kSinusoid, PathType::kWaypoints)),
    field<&PathSpec::amplitude>("amplitude", kLengthOrZero, "m", "of the sinusoid")
        .only(variant_bit(PathType::kSinusoid)),
    field<&PathSpec::frequency>("frequency", kFrequency, "Hz", "of the sinusoid")
        .only(variant_bit(PathType::kSinusoid)),
    field<&PathSpec::phase>("phase", kAngle, "rad", "of the sinusoid")
        .only(variant_bit(PathType::kSinusoid)),
    other<PathSpec>(
        "waypoints", "m", "the points visited in order",
        +[](const Value& value, PathSpec& out, const Field<PathSpec>& /*f*/) {
          for (const Value& point : read_list(value, "points [x, y, z]")) {
            out.waypoints.push_back(read_vec3(point, kCoordinate));
          }
        },
        +[](const PathSpec& in, const Field<PathSpec>& /*f*/) { return point_list(in.waypoints); })
        .only(variant_bit(PathType::kWaypoints)),
    field<&PathSpec::loop>("loop", "back to the first waypoint after the last")
        .only(variant_bit(PathType::kWaypoints)),
    field<&PathSpec::velocity>("velocity", kVelocity, "m/s", "p(t) = p0 + velocity t")
        .only(variant_bit(PathType::kVelocity)),
};

// `motion:` of an agent or an obstacle: `type` and the keys of that type.
template <class Owner>
void read_motion_member(const Value& value, Owner& out, const Field<Owner>& /*f*/) {
  out.motion = read_motion(value);
}
template <class Owner>
void write_motion_member(Writer& w, const Owner& in, const Field<Owner>& f) {
  w.open(f.key);
  write_fields(w, kMotionFields, in.motion, variant_bit(in.motion.type));
  w.close();
}
template <class Owner>
constexpr Field<Owner> motion_field(std::string_view doc) {
  return other<Owner>("motion", "", doc, &read_motion_member<Owner>, nullptr,
                      &write_motion_member<Owner>);
}

// A kind's key beyond its body's: the law of its agents that name none (read by hand).
inline constexpr Field<KindSpec> kKindFields[] = {
    other<KindSpec>(
        "control", "", "the law of its agents that give none", nullptr,
        +[](const KindSpec& k, const Field<KindSpec>& /*f*/) {
          return k.control ? control_text(*k.control, k.law) : std::string();
        }),
};

// An agent's keys: these, then kBodyFields<AgentSpec>, then kAgentTailFields.
inline constexpr Field<AgentSpec> kAgentHeadFields[] = {
    field<&AgentSpec::id>("id", "unique identifier").needed(),
    field<&AgentSpec::role>("role", "target, leader, follower").needed(),
    field<&AgentSpec::kind>("kind", "a key of kinds").by_hand().when_set(),
    // Read by hand (its default is the role's, then the kind's); written as control_text.
    other<AgentSpec>(
        "control", "", "the law that decides its command", nullptr,
        +[](const AgentSpec& a, const Field<AgentSpec>& /*f*/) {
          return control_text(a.control, a.law);
        }),
};

inline constexpr Field<AgentSpec> kAgentTailFields[] = {
    field<&AgentSpec::start>("start", kCoordinate, "m", "initial position").by_hand(),
    other<AgentSpec>(
        "start_region", "m", "initial position drawn from this box", nullptr,
        +[](const AgentSpec& a, const Field<AgentSpec>& /*f*/) {
          return a.start_region ? region_text(*a.start_region) : std::string();
        }),
    field<&AgentSpec::heading>("heading", kAngle, "rad", "initial yaw"),
    field<&AgentSpec::offset>("offset", kCoordinate, "m", "formation vector h_i of (2)"),
    field<&AgentSpec::reference>("reference", "id of p_k in (2)").by_hand().when_set(),
    field<&AgentSpec::goal>("goal", kCoordinate, "m", "goal point of control goal"),
    field<&AgentSpec::goal_tolerance>("goal_tolerance", kLength, "m", "reached within it"),
    motion_field<AgentSpec>("prescribed motion (18)"),
    other<AgentSpec>(
        "hears", "", "fixed in-neighbours", nullptr,
        +[](const AgentSpec& a, const Field<AgentSpec>& /*f*/) { return id_list(a.hears); }),
    field<&AgentSpec::hears_only_listed>("hears_only_listed", "hear only `hears`, in range"),
    field<&AgentSpec::comm_nearest_leaders>("comm_nearest_leaders", integers(0, 1000), "",
                                            "range links to the k nearest leaders only"),
    field<&AgentSpec::external>("external", "driven from outside cohort over DDS").when_set(),
};

// ---- obstacles, generate, faults, resilience, mission, network, graph, expect ----

inline constexpr Field<ObstacleSpec> kObstacleFields[] = {
    field<&ObstacleSpec::id>("id", "unique identifier").by_hand(),
    field<&ObstacleSpec::shape>("shape", "sphere, cylinder, box").needed(),
    field<&ObstacleSpec::center>("center", kCoordinate, "m", "centre").needed(),
    field<&ObstacleSpec::radius>("radius", kLength, "m", "radius")
        .needed()
        .only(variant_bits(ObstacleShape::kSphere, ObstacleShape::kCylinder)),
    field<&ObstacleSpec::height>("height", kLengthOrZero, "m", "height; 0 = unbounded")
        .only(variant_bit(ObstacleShape::kCylinder)),
    field<&ObstacleSpec::half_extents>("half_extents", kLength, "m", "half sizes")
        .needed()
        .only(variant_bit(ObstacleShape::kBox)),
    field<&ObstacleSpec::yaw>("yaw", kAngle, "rad", "rotation about z")
        .only(variant_bit(ObstacleShape::kBox)),
    motion_field<ObstacleSpec>("prescribed motion relative to center"),
};

inline constexpr Field<GenerateSpec> kGenerateFields[] = {
    field<&GenerateSpec::swarms>("swarms", integers(0, kMaxSwarms), "", "number of swarms"),
    field<&GenerateSpec::leaders>("leaders", integers(2, 1000), "", "leaders per swarm"),
    field<&GenerateSpec::followers>("followers", integers(0, 1000), "", "followers per swarm"),
    field<&GenerateSpec::spacing>("spacing", kLength, "m", "between neighbouring swarms"),
    field<&GenerateSpec::formation_radius>("formation_radius", kLength, "m", "leaders' polygon"),
    field<&GenerateSpec::obstacle_radius>("obstacle_radius", kLengthOrZero, "m", "0 = none"),
    field<&GenerateSpec::speed>("speed", kSpeedOrZero, "m/s", "the targets' speed along +x"),
    field<&GenerateSpec::amplitude>("amplitude", kLengthOrZero, "m", "the targets' sinusoid"),
    field<&GenerateSpec::frequency>("frequency", kFrequency, "Hz", "the targets' sinusoid"),
    field<&GenerateSpec::kind>("kind", "a key of kinds for the generated agents"),
};

inline constexpr Field<FaultSpec> kFaultFields[] = {
    field<&FaultSpec::agent>("agent", "the agent that fails").needed(),
    field<&FaultSpec::at>("at", kTimeOrZero, "s", "time of the failure").needed(),
    field<&FaultSpec::mode>("mode", "stop or drift"),
    field<&FaultSpec::drift_velocity>("drift_velocity", kVelocity, "m/s", "while drifting")
        .only(variant_bit(FaultMode::kDrift)),
};

inline constexpr Field<ResilienceSpec> kResilienceFields[] = {
    field<&ResilienceSpec::heartbeat_timeout>("heartbeat_timeout", kTime, "s",
                                              "silent this long = failed"),
    field<&ResilienceSpec::reconfigure>("reconfigure", "adopt the redundancy formation"),
    field<&ResilienceSpec::elect_leader>("elect_leader", "replace a failed leader"),
    other<ResilienceSpec>(
        "formations", "m", "the redundancy set H_r", &read_formations, nullptr,
        +[](Writer& w, const ResilienceSpec& r, const Field<ResilienceSpec>& f) {
          if (r.formations.empty()) return w.line(f.key, "[]");
          w.open(f.key);
          for (const std::vector<Vec3>& formation : r.formations) w.entry(point_list(formation));
          w.close();
        }),
};

inline constexpr Field<MissionSpec> kMissionFields[] = {
    other<MissionSpec>(
        "explorers", "", "agents with control mission", nullptr,
        +[](const MissionSpec& m, const Field<MissionSpec>& /*f*/) {
          return id_list(m.explorers);
        }),
    other<MissionSpec>(
        "rescuers", "", "the rescuer leaders", nullptr,
        +[](const MissionSpec& m, const Field<MissionSpec>& /*f*/) { return id_list(m.rescuers); }),
    other<MissionSpec>(
        "lost", "", "the lost robots", nullptr,
        +[](const MissionSpec& m, const Field<MissionSpec>& /*f*/) { return id_list(m.lost); }),
    choice<&MissionSpec::automatic_allocation, kAllocationNames>("allocation",
                                                                 "rescuers to explorers"),
    field<&MissionSpec::formation_radius>("formation_radius", kLength, "m", "rescuers' polygon"),
    choice<&MissionSpec::sweep, kSearchNames>("search", "sweep the area or go to known robots"),
    // Left out only when not given (search known): the loader rejects an empty area.
    other<MissionSpec>(
        "area", "m", "the field to search (x-y)", nullptr,
        +[](const MissionSpec& m, const Field<MissionSpec>& /*f*/) {
          const bool given = m.area.min.x < m.area.max.x && m.area.min.y < m.area.max.y;
          return m.sweep || given ? region_text(m.area) : std::string();
        }),
    field<&MissionSpec::lane_spacing>("lane_spacing", kLength, "m", "between sweep lanes"),
    field<&MissionSpec::safe_zone>("safe_zone", kCoordinate, "m", "where everyone returns")
        .needed(),
    field<&MissionSpec::safe_radius>("safe_radius", kLength, "m", "radius of the safe zone"),
    field<&MissionSpec::settle_error>("settle_error", kLength, "m", "slot error to start"),
    field<&MissionSpec::rescued_hold>("rescued_hold", kTimeOrZero, "s", "inside this long"),
};

// One element of `network.outages`: `to` hears nothing from `from` in [start, end).
inline constexpr Field<OutageSpec> kOutageFields[] = {
    field<&OutageSpec::from>("from", "the sender's id").needed(),
    field<&OutageSpec::to>("to", "the receiver's id").needed(),
    field<&OutageSpec::start>("start", kTimeOrZero, "s", "when the outage begins").needed(),
    field<&OutageSpec::end>("end", kTimeOrZero, "s", "when it ends").needed(),
};

inline constexpr Field<NetworkSpec> kNetworkFields[] = {
    field<&NetworkSpec::delay>("delay", kTimeOrZero, "s", "latency of every message"),
    field<&NetworkSpec::drop>("drop", kProbability, "", "probability a message is lost"),
    other<NetworkSpec>(
        "outages", "s", "links cut for a while", nullptr,
        +[](const NetworkSpec& n, const Field<NetworkSpec>& /*f*/) {
          std::string list = "[";
          for (const OutageSpec& o : n.outages) {
            list += (list.size() > 1 ? ", " : "") + flow_map(kOutageFields, o);
          }
          return list + "]";
        }),
};

inline constexpr Field<AsynchronySpec> kAsynchronyFields[] = {
    other<AsynchronySpec>("period", "steps", "control period, or [lo, hi] drawn per agent",
                          &read_period, &write_period),
    field<&AsynchronySpec::offset>("offset", integers(0, kMaxAsyncSteps), "steps",
                                   "clock offset drawn per agent in [0, offset]"),
    field<&AsynchronySpec::jitter>("jitter", integers(0, kMaxAsyncSteps), "steps",
                                   "each tick up to this late"),
    field<&AsynchronySpec::max_delay>("max_delay", kTimeOrZero, "s",
                                      "largest age of the view a command was decided from"),
};

inline constexpr Field<GraphSpec> kGraphFields[] = {
    other<GraphSpec>(
        "allow", "", "assumptions allowed to fail", &read_allow,
        +[](const GraphSpec& g, const Field<GraphSpec>& /*f*/) { return id_list(g.allow); }),
};

inline constexpr Field<ExpectCheck> kExpectFields[] = {
    other<ExpectCheck>("min", "", "the value must be >= this"),
    other<ExpectCheck>("max", "", "the value must be <= this"),
    other<ExpectCheck>("equals", "", "the value's text must be this"),
};

// `asynchrony:` is written only when it differs from the defaults (every agent deciding every
// step), so the resolved file of a scenario without it stays as it was.
inline bool is_default(const AsynchronySpec& a) {
  const AsynchronySpec d;
  return a.period == d.period && a.period_max == d.period_max && a.offset == d.offset &&
         a.jitter == d.jitter && a.max_delay == d.max_delay;
}
inline void write_asynchrony(Writer& w, const ScenarioSpec& s, const Field<ScenarioSpec>& f) {
  if (is_default(s.asynchrony)) return;
  w.open(f.key);
  write_fields(w, kAsynchronyFields, s.asynchrony);
  w.close();
}
constexpr Field<ScenarioSpec> asynchrony_section() {
  Field<ScenarioSpec> f = section<&ScenarioSpec::asynchrony, kAsynchronyFields, &check_asynchrony>(
      "asynchrony", "an asynchrony map {period, offset, jitter, max_delay}",
      "free-running control ticks and staleness");
  f.write_block = &write_asynchrony;
  return f;
}

// ---- the top level, in the order of scenario.resolved.yaml ----

inline constexpr Field<ScenarioSpec> kTopFields[] = {
    field<&ScenarioSpec::name>("name", "names the scenario and its output folder").needed(),
    field<&ScenarioSpec::description>("description", "one line for cohort list"),
    field<&ScenarioSpec::seed>("seed", "random starts are drawn from it"),
    field<&ScenarioSpec::dt>("dt", kUnitInterval, "s", "time step"),
    field<&ScenarioSpec::duration>("duration", kTime, "s", "simulated time"),
    field<&ScenarioSpec::allow_initial_overlap>("allow_initial_overlap", "overlap at t = 0 is ok")
        .when_set(),
    section<&ScenarioSpec::stop, kStopFields>("stop", "a stop map", "end early"),
    section<&ScenarioSpec::controller, kControllerFields, &check_controller>(
        "controller", "a controller map", "gains of the control laws"),
    section<&ScenarioSpec::apf, kApfFields, &check_apf>("apf", "an apf map",
                                                        "artificial potential field"),
    section<&ScenarioSpec::safety, kSafetyFields>("safety", "a safety map {filter, gamma}",
                                                  "the safety filter"),
    other<ScenarioSpec>("kinds", "", "shared defaults for groups of agents"),
    other<ScenarioSpec>("agents", "", "the agents"),
    other<ScenarioSpec>("obstacles", "", "the obstacles"),
    section<&ScenarioSpec::generate, kGenerateFields>("generate", "a generate map",
                                                      "generated swarms")
        .by_hand(),
    section<&ScenarioSpec::network, kNetworkFields>(
        "network", "a network map {delay, drop, outages}", "delay, loss and outages")
        .by_hand(),
    asynchrony_section(),
    section<&ScenarioSpec::scaling, kScalingFields>("scaling", "a scaling map",
                                                    "formation scaling"),
    other<ScenarioSpec>("faults", "", "scheduled agent failures"),
    section<&ScenarioSpec::resilience, kResilienceFields>("resilience", "a resilience map",
                                                          "heartbeats, reconfiguration"),
    other<ScenarioSpec>("mission", "", "the rescue mission"),
    section<&ScenarioSpec::graph, kGraphFields>("graph", "a graph map",
                                                "assumptions allowed to fail"),
    section<&ScenarioSpec::metrics, kMetricsFields>("metrics", "a metrics map", "metric options"),
    section<&ScenarioSpec::output, kOutputFields>("output", "an output map", "output options"),
    other<ScenarioSpec>("expect", "", "what the run must achieve"),
};

// The key that names the elements of a list in a --set path (`agents.L1.radius`); lists not
// named here are addressed by index, or by `id` when their elements have one.
struct ListId {
  std::string_view list;
  std::string_view id_key;
};
inline constexpr ListId kListIds[] = {{"agents", "id"}, {"obstacles", "id"}, {"faults", "agent"}};

inline std::string_view list_id_key(std::string_view list) {
  for (const ListId& l : kListIds) {
    if (l.list == list) return l.id_key;
  }
  return "id";
}

}  // namespace cohort::io
