#pragma once
// What agent i knows about itself, fixed for a run (the bottom of the agent's vocabulary, with
// agent/vocabulary.hpp). Built by compile(); read by every layer of the decision. The formation
// and the mission it takes part in are only named here (resilience/formation_group.hpp,
// mission/mission_plan.hpp), so this header depends on nothing above the spec.

#include <cstdint>

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

struct FormationGroup;  // resilience/formation_group.hpp
struct MissionPlan;     // mission/mission_plan.hpp

struct LawBinding;  // control/law.hpp

// What a kind of agent shares: its gains and field, and its body's bounds. One table in the
// Model (an entry per distinct kind of body: a generated field has two, its targets and the rest);
// each agent points at its entry, so the per-agent record stays small.
struct ControlProfile {
  ControllerSpec gains;       // k_f, gamma, k_c, mu, switching, adaptive gains
  ApfSpec apf;                // (19)-(27)
  double dt = 0.01;           // control period, s
  SafetySpec safety;          // the safety filter after the controller
  double delay = 0.0;         // s: the staleness its margins allow for (safety/barrier.hpp)
  ResilienceSpec resilience;  // heartbeats, reconfiguration, election (formations point here)
  ScalingSpec scaling;        // formation scaling (10)-(11)
  // control kCustom: the registered law and its parameters (control/law.hpp). Here rather than
  // in AgentParams so the hot record keeps its size: each such agent gets a profile of its own.
  const LawBinding* law = nullptr;
  // The body: read through AgentParams' accessors of the same names.
  double u_max = 1.0;                      // (1), m/s
  double radius = 0.2;                     // r_i, m
  double sensor_range = 2.0;               // m
  const DynamicsSpec* dynamics = nullptr;  // null = single integrator (1)
};

// The profile a default-constructed AgentParams points at (the scenario defaults).
COHORT_API const ControlProfile& default_profile();

// What agent i knows about itself; fixed for a run (built by compile() from the scenario).
// Hot data of the step: 104 bytes (asserted below); shared parts live behind the pointers, the
// body's bounds in its profile.
struct AgentParams {
  // The fields the act and measure phases read come first, so they share a cache line.
  std::int32_t index = 0;  // position in the Model's agent arrays (also the message sender id)
  Role role = Role::kFollower;
  ControlLaw control = ControlLaw::kContainment;
  bool senses_obstacles = true;
  bool senses_agents = true;
  bool planar = true;
  bool barrier = false;        // runs the safety filter (safety.filter: cbf) on its command
  std::int32_t member = -1;    // its index in group->members
  Vec3 offset;                 // h_i (2), m
  Vec3 origin;                 // start position (origin of `motion`), m
  const Vec3* goal = nullptr;  // control goal, m (in the Model's table); null = none
  const ControlProfile* profile = &default_profile();  // never null
  const PathSpec* motion = nullptr;                    // control path (18); null otherwise
  const FormationGroup* group = nullptr;               // the formation it belongs to, if any
  const MissionPlan* mission = nullptr;                // control mission: its plan

  double u_max() const { return profile->u_max; }                     // (1), m/s
  double radius() const { return profile->radius; }                   // r_i, m
  double sensor_range() const { return profile->sensor_range; }       // m
  const DynamicsSpec* dynamics() const { return profile->dynamics; }  // null = (1)
};

// The size docs/ARCHITECTURE.md quotes ("Memory"), on the 64-bit targets the docs measure.
static_assert(sizeof(void*) != 8 || sizeof(AgentParams) == 104,
              "AgentParams changed size: update docs/ARCHITECTURE.md (Memory) and this check");

}  // namespace cohort
