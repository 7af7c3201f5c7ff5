#pragma once
// The words every layer of the per-agent decision speaks (SPEC "Distributed means
// distributed"): what an agent sends and receives, what its sensor reports, the observation it
// decides from, the memory it carries from step to step and the command it returns. The bottom
// of the agent's layers: control/, avoidance/, safety/, resilience/, mission/ and metrics/ build
// on it; the decision that joins them (agent/decision.hpp) sits on top.

#include <array>
#include <cstdint>
#include <span>

#include "cohort/agent/params.hpp"
#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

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

// What the look-ahead sensor of a scaling leader reports (resilience/corridor.hpp measures it).
struct CorridorReading {
  double left = 0.0;         // m: least free distance to the left of the heading over the stations
  double right = 0.0;        // m: the same to the right
  bool constrained = false;  // some ray hit an obstacle within `range`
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
  // s: how old this view may be when the command decided from it stops acting (its age now plus
  // the hold until the next command replaces it), as a runtime that stamps its views knows it.
  // The safety filter takes its margins max(this, the declared asynchrony.max_delay) short
  // (safety/barrier.hpp); 0 = only the declared bound (the simulator's own views).
  double delay = 0.0;
};

// The mission phases an explorer goes through (its memory's `phase`; mission/explorer.hpp).
enum class MissionPhase : std::uint8_t { kFormation, kSearch, kRescue, kReturn, kDone };
COHORT_API const char* to_string(MissionPhase phase);

// What an agent carries from one step to the next (its controller's own state). 176 bytes
// (asserted below): the step keeps one per agent, decided in place.
struct AgentMemory {
  // Every field as initialised below; the law's state (and so the mission's) zero.
  constexpr AgentMemory() : law{} {}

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
  // The last 32 bytes are either a registered law's state or the mission's (an agent runs one
  // law or the other: a mission agent has no registered law), zero at t = 0 in both readings.
  // Only a formation agent changes the law it acts by (an elected leader takes its reference's,
  // agent/decision.cpp), and a formation agent has no registered law of its own to take back.
  struct Rescue {
    double hold;  // s: how long the lost robot has been inside the hull
    Vec3 target;  // m: where the explorer last saw it
  };
  union {
    // A registered law's own state (control/law.hpp), kept from step to step; zero at t = 0
    // unless the law's `initial` sets it.
    std::array<double, 4> law;
    Rescue rescue;  // control mission
  };
};

static_assert(sizeof(void*) != 8 || sizeof(AgentMemory) == 176,
              "AgentMemory changed size: update docs/ARCHITECTURE.md (Memory) and this check");

// What the safety filter did to a command.
enum class FilterOutcome : std::uint8_t {
  kUnchanged,   // the controller's command already kept (5)-(6) (or no filter)
  kProjected,   // replaced by the closest command that does
  kInfeasible,  // no command within u_max does: the step must not be taken
  kRelaxed,     // none does, and (safety.infeasible: relax) the one that falls short by the least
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

// The message agent `self` publishes about its state at time t: position and velocity as
// measured, the law it uses, the offset it holds (a reference sends h = 0: (7) and (15) use p_k
// itself), the scaling command it relays and its heartbeat table (`heartbeats`, empty when its
// formation does not gossip). The simulator and a DDS agent both publish through this one
// function. Written in place: building a Message on the stack and copying it into the inbox
// stalled on store forwarding in the step (measured, docs/performance.md). `memory` is an
// AgentMemory or anything with its message fields (acting, offset, scale, scale_heading,
// scale_stamp): the simulator keeps a snapshot of just those.
template <class Memory>
inline void make_message(const AgentParams& self, const Memory& memory, const Vec3& position,
                         const Vec3& velocity, double t, std::span<const double> heartbeats,
                         Message& out) {
  out.sender = self.index;
  out.role = self.role;
  out.control = memory.acting;
  out.position = position;
  out.velocity = velocity;
  // h_j goes with (7)/(15) and with a registered law (a distance formation needs it).
  out.offset = memory.acting == ControlLaw::kFormation || memory.acting == ControlLaw::kCustom
                   ? memory.offset
                   : Vec3{};
  out.stamp = t;
  out.scale = memory.scale;
  out.scale_heading = memory.scale_heading;
  out.scale_stamp = memory.scale_stamp;
  out.heartbeats = heartbeats;
}

}  // namespace cohort
