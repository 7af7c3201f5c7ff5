#pragma once
// The scenario as the user wrote it, after parsing and defaulting: plain value structs, one per
// YAML section. Nothing here is derived; `compile` (model.hpp) validates the whole and builds the
// immutable Model from it. Every field documents its YAML key, unit, default and valid range; the
// same text is in docs/scenarios.md.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cohort/error.hpp"
#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Role in the report's formation–containment hierarchy (§3.3): the virtual target is node N+1.
enum class Role : std::uint8_t { kTarget, kLeader, kFollower };

// Which law decides an agent's nominal command.
enum class ControlLaw : std::uint8_t {
  kFormation,    // (7)/(15) tracking error and (9): holds offset h_i from its reference
  kContainment,  // (13)/(16) containment error and (14): moves into its leaders' hull
  kPath,         // (18): follows a prescribed motion (sinusoid, waypoints, static)
  kGoal,         // attracted to a goal point, avoiding with APF (report Fig 11, rescue target)
  kNone,         // holds still
  kMission,      // a rescue explorer's projection: allocation, search, rescue, return (mission:)
  kCustom,       // a registered law by name (control/law.hpp): `control: {law: NAME, params: {}}`
};

// The discontinuous term of (9)/(14): the report's sgn, or a boundary-layer replacement.
enum class Switching : std::uint8_t {
  kSign,        // sgn(x) element-wise, sgn(0) = 0 (report)
  kSaturation,  // sat(x / boundary_layer) element-wise
  kTanh,        // tanh(x / boundary_layer) element-wise
};

enum class DynamicsType : std::uint8_t { kSingleIntegrator, kDoubleIntegrator, kUnicycle };

enum class PathType : std::uint8_t { kStatic, kSinusoid, kWaypoints, kVelocity };

enum class ObstacleShape : std::uint8_t {
  kSphere,    // center, radius
  kCylinder,  // vertical axis through center.xy, radius, height centred on center.z
  kBox,       // center, half_extents, yaw about z (walls and corridors are boxes)
};

// Axis-aligned box from which a random start is drawn uniformly. YAML: `start_region: {min, max}`.
struct RegionSpec {
  Vec3 min;
  Vec3 max;
};

// A prescribed motion relative to the owner's start position (agents) or center (obstacles).
// YAML `motion:` with key `type`.
struct PathSpec {
  PathType type = PathType::kStatic;
  // sinusoid (18): p(t) = p0 + [speed*t, amplitude*sin(2*pi*frequency*t + phase), 0].
  double speed = 0.0;  // `speed`, m/s, in [0, 1e4] (sinusoid: along x; waypoints: along the path)
  double amplitude = 0.0;  // `amplitude`, m, in [0, 1e6]
  double frequency = 0.0;  // `frequency`, Hz, in [0, 1e3]
  double phase = 0.0;      // `phase`, rad, in [-1e3, 1e3]
  // waypoints: absolute points visited in order at `speed`; the owner starts at its own start.
  std::vector<Vec3> waypoints;  // `waypoints`, m, each coordinate in [-1e6, 1e6]
  bool loop = false;            // `loop`: after the last waypoint go back to the first
  // velocity: p(t) = p0 + velocity * t.
  Vec3 velocity;  // `velocity`, m/s, each component in [-1e4, 1e4]
};

// Dynamics behind the controller's velocity command u (SPEC "Model").
struct DynamicsSpec {
  DynamicsType type = DynamicsType::kSingleIntegrator;  // `type`: single_integrator (1) |
                                                        // double_integrator | unicycle
  double accel_max = 4.0;  // `accel_max`, m/s^2, in (0, 1e4] (double integrator)
  // `velocity_gain`, 1/s, in (0, 1e4]: a = k_v (u - v) (double integrator)
  double velocity_gain = 8.0;
  double lookahead = 0.1;  // `lookahead`, m, in (0, 1e3]: the controlled point ahead of the axle
  double omega_max = 6.0;  // `omega_max`, rad/s, in (0, 1e4] (unicycle)
};

// Defaults shared by agents of one kind (UAV, UGV, lost robot, ...). YAML: `kinds: {name: {...}}`.
// `control: {law: NAME, params: {KEY: VALUE, ...}}`: a law registered by name (control/law.hpp),
// with its own parameters, checked against the law's table when the scenario is read.
struct LawSpec {
  std::string name;                 // the law; "" unless control is ControlLaw::kCustom
  std::vector<std::string> params;  // `params:` keys in file order
  std::vector<double> values;       // [params] their values, each within the table's [min, max]
};

struct KindSpec {
  std::string name;
  double radius = 0.2;           // `radius`, m, in (0, 1e3]: body radius r_i
  double u_max = 1.0;            // `u_max`, m/s, in (0, 1e4]: speed bound of (1)
  double sensor_range = 2.0;     // `sensor_range`, m, in (0, 1e6]: what the agent's own sensor sees
  bool senses_obstacles = true;  // `senses_obstacles`: has an obstacle sensor (lost robots: no)
  bool senses_agents = true;     // `senses_agents`: sees other agents for (23)-(25)
  // `comm_range`, m, in [0, 1e6]: hears any agent within it; 0 = fixed only
  double comm_range = 0.0;
  bool planar = true;     // `planar`: z stays at its start value (ground robots)
  DynamicsSpec dynamics;  // `dynamics`
  // `control`: the law of its agents that give none (the role's default when unset)
  std::optional<ControlLaw> control;
  LawSpec law;
};

// One agent, with its kind's defaults already filled in where the agent does not override them.
struct AgentSpec {
  std::string id;               // `id`: unique, [A-Za-z0-9_-]+
  Role role = Role::kFollower;  // `role`: target | leader | follower
  std::string kind;             // `kind`: a key of `kinds`; "" = built-in defaults
  // `control`; default by role: target -> path, leader -> formation, follower -> containment.
  ControlLaw control = ControlLaw::kContainment;
  LawSpec law;  // with control kCustom: which registered law, and its parameters
  double radius = 0.2;
  double u_max = 1.0;
  double sensor_range = 2.0;
  bool senses_obstacles = true;
  bool senses_agents = true;
  double comm_range = 0.0;
  bool planar = true;
  DynamicsSpec dynamics;
  // Exactly one of `start` (m) and `start_region` gives the initial position.
  std::optional<Vec3> start;
  std::optional<RegionSpec> start_region;
  double heading = 0.0;  // `heading`, rad, in [-1e3, 1e3]: initial yaw (unicycle)
  // `offset`, m, each in [-1e6, 1e6]: formation vector h_i relative to the reference (2)
  Vec3 offset;
  std::string reference;     // `reference`: id of p_k in (2); "" = nearest upstream path/goal agent
  std::optional<Vec3> goal;  // `goal`, m, each in [-1e6, 1e6]: required for control goal
  double goal_tolerance = 0.1;  // `goal_tolerance`, m, in (0, 1e6]: "reached" radius for navigation
  PathSpec motion;              // `motion`: for control path
  std::vector<std::string> hears;  // `hears`: fixed in-neighbours j with a_ij = 1
  // `hears_only_listed`: with comm_range > 0, hear only the agents of `hears`, and each only while
  // it is within comm_range (a lost robot whose radio pairs with three rescuers). Default false:
  // `hears` always, plus anyone within comm_range.
  bool hears_only_listed = false;
  // `comm_nearest_leaders`, in [0, 1000]: with comm_range > 0, range links only to the k nearest
  // leaders within range (a radio that pairs with k peers); 0 = every agent within range.
  int comm_nearest_leaders = 0;
  // `external`: over DDS (`cohort world`/`launch`) this agent's commands come from a controller
  // outside cohort on rt/cohort/<id>/command (docs/distributed.md); launch starts no process for
  // it. The library ignores it: `cohort run` decides it with its `control` law. Default false.
  bool external = false;
  SourceLocation where;  // where the agent was declared (for compile errors)
};

// Gains of (9), (14) and the options SPEC adds. YAML `controller:`.
struct ControllerSpec {
  double k_f = 1.0;    // `k_f`, 1/s, in (0, 1e4]: formation gain of (9)
  double gamma = 0.1;  // `gamma`, m/s, in [0, 1e4]: formation switching gain of (9)
  double k_c = 1.0;    // `k_c`, 1/s, in (0, 1e4]: containment gain of (14)
  double mu = 0.1;     // `mu`, m/s, in [0, 1e4]: containment switching gain of (14)
  Switching switching = Switching::kSign;  // `switching`: sign | saturation | tanh
  double boundary_layer = 0.05;            // `boundary_layer`, m, in (0, 1e6]: epsilon of sat/tanh
  double k_att = 1.0;  // `k_att`, 1/s, in (0, 1e4]: goal attraction u = k_att (goal - p)
  // Adaptive gains (report §4.1): k' = rate * |e|^2 - leak * (k - k0), k <= k_max.
  bool adaptive = false;         // `adaptive`
  double adaptation_rate = 0.5;  // `adaptation_rate`, 1/(s m^2), in [0, 1e4]
  double adaptation_leak = 0.0;  // `adaptation_leak`, 1/s, in [0, 1e4]
  double k_max = 10.0;           // `k_max`, 1/s, in (0, 1e4], >= k_f and >= k_c
};

// Artificial potential field (19)-(27). YAML `apf:`.
struct ApfSpec {
  bool enabled = true;  // `enabled`: add the repulsive forces (27) to every agent that senses
  double k_rep = 0.05;  // `k_rep`, m^3/s, in (0, 1e4]: gain of (20)/(24)
  double d_safe = 0.1;  // `d_safe`, m, in [0, 1e3]: buffer of (5)/(6)
  double d_max = 1.0;   // `d_max`, m, in (0, 1e6]: activation distance of (20)/(24)
  double d_min = 0.01;  // `d_min`, m, in (0, d_max): effective distances below it use the
                        // force at d_min (direction kept) and count as a safety event
  // Local-minimum escape (SPEC "Beyond the report"), off by default: an agent whose speed has
  // stayed below `stall_speed` for `stall_time` while its own error has not vanished adds a
  // tangential term around what repels it most, until it has moved on.
  bool escape = false;        // `escape`
  double stall_speed = 0.05;  // `stall_speed`, m/s, in (0, 1e4]
  double stall_time = 1.0;    // `stall_time`, s, in (0, 1e7]
  double stall_pull =
      0.5;  // `stall_pull`, m/s, in (0, 1e4]: the controller must ask for more than this
  double escape_gain =
      1.0;  // `escape_gain`, in (0, 1e4]: tangential term as a multiple of the repulsion
};

// The safety filter (SPEC "Beyond the report"): after its controller, each agent projects its
// command onto the commands that keep (5) and (6) true at the next step. YAML `safety:`.
enum class SafetyFilter : std::uint8_t { kNone, kCbf };
// What an agent does when no command within u_max meets every condition (docs/safety.md,
// "When no command meets every condition").
enum class SafetyInfeasible : std::uint8_t { kStop, kRelax };
struct SafetySpec {
  SafetyFilter filter = SafetyFilter::kNone;  // `filter`: none | cbf
  double gamma = 0.5;  // `gamma`, in (0, 1]: each margin h keeps h(t + dt) >= (1 - gamma) h(t)
  // `delay_margin`: every margin is taken short by how far the two bodies can move in
  // asynchrony.max_delay (docs/safety.md, "Delay"); false only to show what it prevents.
  bool delay_margin = true;
  // `infeasible`: stop (the run ends before the step, as an error) | relax (the command that
  // falls short of its conditions by the least: what a robot that cannot stop the world does).
  SafetyInfeasible infeasible = SafetyInfeasible::kStop;
};

struct ObstacleSpec {
  std::string id;                                // `id`: unique; "" = "obstacle<index>"
  ObstacleShape shape = ObstacleShape::kSphere;  // `shape`: sphere | cylinder | box
  Vec3 center;                                   // `center`, m, each in [-1e6, 1e6]
  double radius = 0;                             // `radius`, m, in (0, 1e6] (sphere, cylinder)
  double height = 0.0;  // `height`, m, in [0, 1e6] (cylinder): centred on center.z; 0 = unbounded
  Vec3 half_extents;    // `half_extents`, m, each in (0, 1e6] (box)
  double yaw = 0.0;     // `yaw`, rad, in [-1e3, 1e3] (box)
  PathSpec motion;      // `motion`: static by default
  SourceLocation where;
};

// Report assumption checks that the scenario accepts as failing on purpose. YAML `graph:`.
struct GraphSpec {
  // `allow`: any of spanning_tree (Assumption 2), leader_reachable (4), hull (3).
  std::vector<std::string> allow;
};

struct MetricsSpec {
  double settling_tolerance = 0.1;  // `settling_tolerance`, m, in (0, 1e6]: formation error bound
                                    // for settling_time
};

struct OutputSpec {
  int trajectory_every = 1;  // `trajectory_every`, steps, in [1, 1e9]: trajectory.csv decimation
  bool replay = true;        // `replay`: write replay.html (the run in 3D, docs/replay.md)
  // `replay_samples`, in [1, 1e7]: the most agent positions (frames x agents) replay.html keeps;
  // its frames are every k-th row group of trajectory.csv, k as small as fits.
  int replay_samples = 600000;
};

// One line of `expect:`: a summary value by dotted path and its bounds.
struct ExpectCheck {
  std::string path;                   // e.g. "formation.final_error"
  std::optional<double> min;          // `min`, finite, |x| <= 1e300
  std::optional<double> max;          // `max`, finite, |x| <= 1e300
  std::optional<std::string> equals;  // `equals` (compared as text of the JSON value)
  SourceLocation where;
};

// What `stop:` says: end before `duration` when a condition holds.
struct StopSpec {
  bool goals_reached = false;  // `goals_reached`: every agent with a goal is within tolerance
  bool mission_done = false;   // `mission_done`: every rescue explorer is done (RunRecord::done_at)
};

// A generated field of swarms, for runs at scale (`cohort bench`): `swarms` swarms on a square
// lattice `spacing` apart, each a virtual target on a sinusoid (18) along +x, `leaders` leaders
// in a regular polygon around it (15)+(9) and `followers` followers inside (16)+(14); one
// cylinder obstacle at the centre of every lattice cell between swarms. The density of agents and
// obstacles is the same for every `swarms`, so the work per agent stays constant as N grows.
// YAML `generate:`; the generated agents come after those of `agents`.
struct GenerateSpec {
  int swarms = 0;                 // `swarms`, in [0, 3333333], all agents <= 1e7: 0 = none
  int leaders = 4;                // `leaders`, in [2, 1000]: per swarm
  int followers = 5;              // `followers`, in [0, 1000]: per swarm
  double spacing = 12.0;          // `spacing`, m, > 2 (formation_radius + 1), <= 1e6
  double formation_radius = 2.5;  // `formation_radius`, m, in (0, 1e6]: leaders' circumradius
  double obstacle_radius = 0.6;   // `obstacle_radius`, m, in [0, 1e6]: 0 = no obstacles
  double speed = 0.3;             // `speed`, m/s, in [0, 1e4]: the targets' speed along +x
  double amplitude = 1.0;         // `amplitude`, m, in [0, 1e6]: the targets' sinusoid
  double frequency = 0.05;        // `frequency`, Hz, in [0, 1e3]
  std::string kind;               // `kind`: kind of leaders and followers ("" = defaults)
};

// Formation scaling (10)-(11), measured (SPEC "Resilience"): each reference agent of a formation
// (its leader) that has an obstacle sensor looks ahead along its heading, measures the free width
// of the passage and sends the factor that makes the formation fit; followers pass it on; it
// returns to 1 after the passage. The factor scales the offsets across the heading:
// h^ = R S R^T h with S = diag(1, s) in the heading frame R. YAML `scaling:`.
struct ScalingSpec {
  bool enabled = false;     // `enabled`
  double look_ahead = 3.0;  // `look_ahead`, m, in (0, 1e6]: how far ahead the leader measures
  int stations = 7;         // `stations`, in [1, 1000]: measuring points along the look-ahead
  double margin = 0.1;      // `margin`, m, in [0, 1e6]: clearance kept beyond radius + d_safe
  double min_factor = 0.2;  // `min_factor`, in (0, 1]: the formation never shrinks below it
  double rate = 0.5;        // `rate`, 1/s, in (0, 1e4]: the factor changes at most this fast
};

enum class FaultMode : std::uint8_t {
  kStop,   // the agent stops sending and stops moving
  kDrift,  // the agent stops sending and drifts at `drift_velocity`
};

// A fault the scenario injects; the other agents are not told, they must notice the silence.
// YAML `faults: [{agent, at, mode, drift_velocity}]`.
struct FaultSpec {
  std::string agent;                  // `agent`: an agent id
  double at = 0.0;                    // `at`, s, in [0, 1e7]
  FaultMode mode = FaultMode::kStop;  // `mode`: stop | drift
  Vec3 drift_velocity;                // `drift_velocity`, m/s, each in [-1e4, 1e4] (drift)
  SourceLocation where;
};

// Heartbeats, reconfiguration and leader election (Algorithm 1, report §4.2). YAML `resilience:`.
struct ResilienceSpec {
  double heartbeat_timeout = 0.5;  // `heartbeat_timeout`, s, in (0, 1e7]: a member not heard of
                                   // (directly or through others) for this long is taken as failed
  bool reconfigure = false;        // `reconfigure`: adopt the redundancy formation for the count
                                   // that remains, slots by minimum total travel
  bool elect_leader = false;       // `elect_leader`: when a formation's leader fails, its lowest-
                                   // index live member takes over its motion
  // `formations`: the redundancy set H_r; entry k holds the k + 1 offsets h_sub(k+1) (m) of the
  // formation for k + 1 followers.
  std::vector<std::vector<Vec3>> formations;
  SourceLocation where;  // of `formations` (for compile errors)
};

// The rescue mission (report §4): explorers (virtual targets, the ground projections of UAVs)
// lead swarms of rescuers; lost robots are found by the explorers' own sensors and brought into
// the rescuers' hull and back to the safe zone. YAML `mission:`.
struct MissionSpec {
  std::vector<std::string> explorers;  // `explorers`: ids of agents with control mission
  std::vector<std::string> rescuers;   // `rescuers`: ids of the rescuer leaders (any order)
  std::vector<std::string> lost;       // `lost`: ids of the lost robots (containment followers)
  // `allocation`: auto = rescuers to explorers by minimum total distance (Hungarian), equal
  // swarms; fixed = in the order listed, the first rescuers.size()/explorers.size() to the first.
  bool automatic_allocation = true;
  double formation_radius =
      2.5;  // `formation_radius`, m, in (0, 1e6]: rescuers' polygon around each explorer
  // `search`: sweep = each explorer sweeps its share of `area` in lanes until its sensor sees a
  // lost robot; known = the lost robots' positions are given (the report's run).
  bool sweep = true;
  RegionSpec area;  // `area` {min, max}, m: the field to search (x-y)
  double lane_spacing =
      8.0;         // `lane_spacing`, m, in (0, 1e6]: between sweep lanes (about 2 x footprint)
  Vec3 safe_zone;  // `safe_zone`, m, each in [-1e6, 1e6]: where everyone returns
  double safe_radius = 4.0;  // `safe_radius`, m, in (0, 1e6]
  double settle_error =
      0.5;  // `settle_error`, m, in (0, 1e6]: rescuers' mean slot error before searching
  double rescued_hold = 2.0;  // `rescued_hold`, s, in [0, 1e7]: inside the hull this long = rescued
  SourceLocation where;
};

// One link cut for a while: `to` hears nothing from `from` in [start, end). YAML `network.outages`.
struct OutageSpec {
  std::string from;    // `from`: the sender's id
  std::string to;      // `to`: the receiver's id
  double start = 0.0;  // `start`, s, in [0, 1e7]
  double end = 0.0;    // `end`, s, in (start, 1e7]
  SourceLocation where;
};

// What the network does to messages (SPEC "Beyond the report"; report §4.2 item 1). A message a
// sender publishes at t arrives at t + delay; each one is lost with probability `drop`, and every
// link in an outage is silent; a receiver that gets nothing from a neighbour keeps steering on the
// last message it had from it. YAML `network:`.
struct NetworkSpec {
  double delay = 0.0;               // `delay`, s, in [0, 1e7], delay / dt <= 1e5: whole steps
  double drop = 0.0;                // `drop`, in [0, 1): independent loss per message
  std::vector<OutageSpec> outages;  // `outages`
};

// What free-running does to when agents decide and how old their view is (docs/network.md,
// "Asynchrony"). Agent i decides at its own control ticks, every `period` steps from a clock
// offset, each tick up to `jitter` steps late; the command a tick decides acts from a few steps
// later and until the next one acts, so the command applied at a step was decided from a view
// at most max_delay old. Without the section (all defaults) every agent decides every step from
// the current view. YAML `asynchrony:`.
struct AsynchronySpec {
  int period = 1;      // `period`, steps, in [1, 1e4]: the control period (or the range's low end)
  int period_max = 1;  // `period: [lo, hi]`: each agent's period drawn in [period, period_max]
  int offset = 0;  // `offset`, steps, in [0, 1e4]: each agent's clock offset drawn in [0, offset]
  int jitter = 0;  // `jitter`, steps, in [0, period): each tick up to this many steps late
  double max_delay = 0.0;  // `max_delay`, s, whole steps >= period_max + jitter - 1, <= 1e4 steps
};

struct ScenarioSpec {
  std::string name;         // `name`: [A-Za-z0-9_-]+, names the output folder
  std::string description;  // `description`: one line for `cohort list`
  std::uint64_t seed = 1;   // `seed`: random starts (start_region) draw from it
  double dt = 0.01;         // `dt`, s, in (0, 1]
  double duration = 10.0;   // `duration`, s, in (0, 1e7]; duration / dt in [1, 1e8] steps
  // `allow_initial_overlap`: accept bodies that overlap at t = 0 (a start inside an obstacle, two
  // agents' bodies); default false = a load error, since the run would count a collision at t = 0.
  bool allow_initial_overlap = false;
  StopSpec stop;
  ControllerSpec controller;
  ApfSpec apf;
  SafetySpec safety;
  std::vector<KindSpec> kinds;
  std::vector<AgentSpec> agents;
  std::vector<ObstacleSpec> obstacles;
  GenerateSpec generate;
  ScalingSpec scaling;
  std::vector<FaultSpec> faults;
  ResilienceSpec resilience;
  std::optional<MissionSpec> mission;
  NetworkSpec network;
  AsynchronySpec asynchrony;
  GraphSpec graph;
  MetricsSpec metrics;
  OutputSpec output;
  std::vector<ExpectCheck> expect;
  std::string source;  // the file (or built-in path) it was read from
};

// Names used in YAML and in outputs.
COHORT_API const char* to_string(Role role);
COHORT_API const char* to_string(ControlLaw law);
COHORT_API const char* to_string(Switching switching);
COHORT_API const char* to_string(DynamicsType type);
COHORT_API const char* to_string(PathType type);
COHORT_API const char* to_string(ObstacleShape shape);
COHORT_API const char* to_string(FaultMode mode);
COHORT_API const char* to_string(SafetyFilter filter);
COHORT_API const char* to_string(SafetyInfeasible infeasible);

}  // namespace cohort
