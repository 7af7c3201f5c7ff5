#pragma once
// The per-agent decision (SPEC "Distributed means distributed"). `decide` computes agent i's
// command from agent i's inputs alone: its own parameters, its own memory, what it received from
// its in-neighbours this step and what its own sensor sees. It never reads global arrays, so the
// simulator's batch loop, a DDS node and the Python binding all run this same function.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/resilience/corridor.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Gains and field shared by a group of agents (today: the whole scenario). One table in the
// Model; each agent points at its entry, so the per-agent record stays small.
struct ControlProfile {
  ControllerSpec gains;       // k_f, gamma, k_c, mu, switching, adaptive gains
  ApfSpec apf;                // (19)-(27)
  double dt = 0.01;           // control period, s
  SafetySpec safety;          // the safety filter after the controller
  ResilienceSpec resilience;  // heartbeats, reconfiguration, election (formations point here)
  ScalingSpec scaling;        // formation scaling (10)-(11)
};

// The profile a default-constructed AgentParams points at (the scenario defaults).
COHORT_API const ControlProfile& default_profile();

struct AgentParams;
struct LawBinding;  // control/law.hpp

// One explorer's part of the rescue mission (report §4), fixed at t = 0 by the allocation: its
// rescuers, the lanes it sweeps, the lost robots it may meet, where to bring them.
struct MissionPlan {
  std::vector<int> rescuers;     // agent indices allocated to this explorer
  std::vector<Vec3> lanes;       // sweep waypoints in order (empty with search known)
  std::vector<int> lost;         // every lost robot's agent index (what its sensor looks for)
  std::vector<Vec3> lost_known;  // [lost] their positions, with search known
  std::uint64_t assigned = 0;    // with search known: the lost robots this explorer goes for
  bool sweep = true;
  Vec3 safe_zone;
  double safe_radius = 4.0;
  double settle_error = 0.5;  // m
  double rescued_hold = 2.0;  // s
};

// The mission phases an explorer goes through (its memory's `phase`).
enum class MissionPhase : std::uint8_t { kFormation, kSearch, kRescue, kReturn, kDone };
COHORT_API const char* to_string(MissionPhase phase);

// A formation: its reference agent (leader or virtual target) and the agents holding slots
// around it. The group's make-up is configuration every member knows; which members are alive
// each one learns from the heartbeats it hears (Algorithm 1, SPEC "Reconfiguration").
struct COHORT_API FormationGroup {
  std::vector<int> members;    // agent indices: [0] the reference, then the slot holders ascending
  std::vector<Vec3> original;  // [members] their offsets h as configured (reference: 0), m
  const AgentParams* reference = nullptr;  // the reference's own record (its motion, for election)
  const ResilienceSpec* resilience = nullptr;
  const ScalingSpec* scaling = nullptr;
  bool heartbeats = false;  // members gossip heartbeat tables
  double radius = 0.0;      // m: the largest |h| of its slots (how far it reaches behind)
  // The member index of agent `index`, or -1.
  int member_of(int index) const;
};

// What agent i knows about itself; fixed for a run (built by compile() from the scenario).
// Hot data of the step: 160 bytes; shared parts live behind the pointers.
struct AgentParams {
  // The fields the act and measure phases read come first, so they share a cache line.
  std::int32_t index = 0;  // position in the Model's agent arrays (also the message sender id)
  Role role = Role::kFollower;
  ControlLaw control = ControlLaw::kContainment;
  bool senses_obstacles = true;
  bool senses_agents = true;
  bool planar = true;
  bool has_goal = false;
  bool barrier = false;  // runs the safety filter (safety.filter: cbf) on its command
  double u_max = 1.0;    // (1), m/s
  const DynamicsSpec* dynamics = nullptr;              // null = single integrator (1)
  Vec3 offset;                                         // h_i (2), m
  double radius = 0.2;                                 // r_i, m
  double sensor_range = 2.0;                           // m
  Vec3 origin;                                         // start position (origin of `motion`), m
  Vec3 goal;                                           // control goal, m
  const ControlProfile* profile = &default_profile();  // never null
  const PathSpec* motion = nullptr;                    // control path (18); null otherwise
  const FormationGroup* group = nullptr;               // the formation it belongs to, if any
  const MissionPlan* mission = nullptr;                // control mission: its plan
  std::int32_t member = -1;                            // its index in group->members
  const LawBinding* law = nullptr;  // control kCustom: the registered law and its parameters
};

// What agent j sends each step (and what agent i receives from it).
struct Message {
  int sender = 0;
  Role role = Role::kFollower;
  ControlLaw control = ControlLaw::kContainment;
  Vec3 position;       // p_j, m
  Vec3 velocity;       // m/s
  Vec3 offset;         // h_j as the sender currently uses it; 0 for references, m
  double stamp = 0.0;  // time the state was measured, s
  // The scaling command it holds (10)-(11), relayed: factor, heading it applies across, and when
  // the leader issued it (newest wins; < 0 = none yet).
  double scale = 1.0;
  double scale_heading = 0.0;
  double scale_stamp = -1.0;
  // Its heartbeat table: for each member of its formation, the latest time it knows that member
  // was alive, s. Empty when the formation does not gossip heartbeats.
  std::span<const double> heartbeats;
};

// One obstacle as agent i's sensor reports it.
struct SensedObstacle {
  int obstacle = 0;       // index, for tie-breaking and diagnostics only
  double distance = 0.0;  // signed distance from p_i to the obstacle's surface, m
  Vec3 normal;            // unit vector from the obstacle towards p_i (gradient of distance)
  double speed = 0.0;     // how fast the obstacle can move (0 = static), m/s
};

// Another agent as agent i's sensor reports it.
struct SensedAgent {
  int index = 0;        // for a deterministic direction when two agents coincide
  Vec3 position;        // m
  double radius = 0.0;  // m
  // What the safety filter needs of it: how fast it can move, and whether it runs the same
  // filter (then each of the pair takes half of their condition).
  double speed = 0.0;  // m/s
  bool shares_barrier = false;
};

// Everything agent i's decision may use at time t. Spans point into the caller's buffers and are
// valid for the duration of the call.
struct Observation {
  double t = 0.0;
  Vec3 position;                              // own p_i
  Vec3 velocity;                              // own velocity
  std::span<const Message> inbox;             // from in-neighbours, ascending sender
  std::span<const SensedObstacle> obstacles;  // inside own sensor range
  std::span<const SensedAgent> agents;        // inside own sensor range, targets excluded
  CorridorReading corridor;                   // look-ahead sensor (scaling leaders only)
  std::span<const double> heartbeats;         // own heartbeat table at t (see Message)
};

// What an agent carries from one step to the next (its controller's own state).
struct AgentMemory {
  // What its messages carry first (one cache line for the publisher to read).
  Vec3 offset;  // h_i in use (after reconfiguration and scaling), m
  // Scaling (10)-(11): the factor across the heading and where it came from.
  double scale = 1.0;
  double scale_heading = 0.0;             // rad
  double scale_stamp = -1.0;              // s; < 0 = no command yet
  ControlLaw acting = ControlLaw::kNone;  // the law in use (an elected leader takes its leader's)
  // Control mission: the explorer's phase and next lane waypoint (see below).
  MissionPhase phase = MissionPhase::kFormation;
  std::int16_t lane = 0;
  std::int32_t leader = -1;    // group member acting as reference in this agent's view; -1 = none
  double k_f = 1.0;            // current formation gain (changes only with adaptive gains)
  double k_c = 1.0;            // current containment gain
  Vec3 slot;                   // h_i after reconfiguration, before scaling, m
  std::uint64_t alive = 0;     // group members alive in this agent's view, one bit each
  std::uint64_t assigned = 0;  // the alive set the current slot was chosen for
  // Control mission: the lost robot it is bringing in (index into its plan's `lost`, -1 none),
  // those it has brought in (bit each), how long the current one has been inside the hull, and
  // where it last saw it.
  std::int32_t chasing = -1;
  // apf.escape (avoidance/escape.hpp): the stall watch's clock (< 0 while escaping), the size of
  // the controller's pull and where the agent was when the watch began. Floats: the watch only
  // compares them with tolerances of centimetres.
  float stall = 0.0F;                    // s
  float stall_pull = 0.0F;               // m/s
  float stall_x = 0.0F, stall_y = 0.0F;  // m
  std::uint64_t rescued = 0;
  double hold = 0.0;  // s
  Vec3 target;        // m
  // A registered law's own state (control/law.hpp), kept from step to step; zero at t = 0 unless
  // the law's `initial` sets it.
  std::array<double, 4> law{};
};

// What the safety filter did to a command.
enum class FilterOutcome : std::uint8_t {
  kUnchanged,   // the controller's command already kept (5)-(6) (or no filter)
  kProjected,   // replaced by the closest command that does
  kInfeasible,  // no command within u_max does: the step must not be taken
};

// What decide_into returns; the memory it writes in place.
struct Command {
  Vec3 u;                        // saturated velocity command (28), m/s
  Vec3 xi;                       // (7)/(15) formation error (0 unless control formation)
  Vec3 zeta;                     // (13)/(16) containment error (0 unless control containment)
  Vec3 avoidance;                // (26)-(27) total repulsive term before saturation
  std::int32_t apf_clamped = 0;  // APF terms that hit d <= d_min this step
  FilterOutcome filter = FilterOutcome::kUnchanged;
};

struct Decision {
  Vec3 u;                        // saturated velocity command (28), m/s
  AgentMemory memory;            // memory for the next step
  Vec3 xi;                       // (7)/(15) formation error (0 unless control formation)
  Vec3 zeta;                     // (13)/(16) containment error (0 unless control containment)
  Vec3 avoidance;                // (26)-(27) total repulsive term before saturation
  std::int32_t apf_clamped = 0;  // APF terms that hit d <= d_min this step
  FilterOutcome filter = FilterOutcome::kUnchanged;
};

// The initial memory of an agent (gains from the scenario).
COHORT_API AgentMemory initial_memory(const AgentParams& self);

// (28): nominal law by the law in use, plus the APF forces of what it senses, saturated to u_max.
// With a formation group it also merges the heartbeat tables it heard into `heartbeats_out` (its
// table for the next step, [group size]), and from them reconfigures, elects and scales.
// Pure: the same inputs give the same bits.
COHORT_API Decision decide(const AgentParams& self, const AgentMemory& memory,
                           const Observation& obs, std::span<double> heartbeats_out = {});

// The same decision with the next memory written into `next` (the step's own buffer; must not
// alias `memory`).
COHORT_API Command decide_into(const AgentParams& self, const AgentMemory& memory,
                               const Observation& obs, AgentMemory& next,
                               std::span<double> heartbeats_out = {});

}  // namespace cohort
