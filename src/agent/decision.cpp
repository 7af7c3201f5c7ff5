#include "cohort/agent/decision.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "cohort/avoidance/apf.hpp"
#include "cohort/avoidance/escape.hpp"
#include "cohort/control/law.hpp"
#include "cohort/mission/mission_plan.hpp"
#include "cohort/resilience/formation_group.hpp"
#include "cohort/safety/barrier.hpp"

namespace cohort {
namespace {

// A direction for two agents at the same point: opposite for the two, fixed by their indices.
Vec3 coincident_direction(int self, int other) {
  return self < other ? Vec3{-1.0, 0.0, 0.0} : Vec3{1.0, 0.0, 0.0};
}

}  // namespace

AgentMemory initial_memory(const AgentParams& self) {
  AgentMemory m;
  m.k_f = self.profile->gains.k_f;
  m.k_c = self.profile->gains.k_c;
  m.slot = self.offset;
  m.offset = self.offset;
  m.acting = self.control;
  const LawBinding* law = self.profile->law;
  if (self.control == ControlLaw::kCustom && law != nullptr && law->law->initial) {
    law->law->initial(self, law->values(), m);
  }
  if (self.group != nullptr) {
    const std::size_t n = self.group->members.size();
    m.leader = 0;
    m.alive = n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
    m.assigned = m.alive;
  }
  return m;
}

namespace {

// The slots for (alive, leader) in a buffer on the caller's stack: the step does not allocate
// when a fault changes the live set. Only a group that gossips heartbeats (at most
// kMaxGossipMembers members) ever sees its live set change; the slots of a larger one are never
// recomputed.
std::span<const Vec3> live_slots(const FormationGroup& group, std::uint64_t alive, int leader,
                                 std::array<Vec3, kMaxGossipMembers>& buffer) {
  const std::size_t n = group.members.size();
  if (n > buffer.size()) {
    throw std::logic_error("live_slots: a group of more than 64 members has no heartbeats");
  }
  const std::span<Vec3> slots(buffer.data(), n);
  assign_slots(group, alive, leader, slots);
  return slots;
}

Vec3 slot_of(const FormationGroup& group, std::uint64_t alive, int leader, std::size_t member) {
  std::array<Vec3, kMaxGossipMembers> buffer;
  return live_slots(group, alive, leader, buffer)[member];
}

// Heartbeats, election, slot and scaling for a member of a formation group; returns the offset
// to hold (the formation vector h_i of (7)/(15) in use) and sets the law in use.
Vec3 group_step(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                std::span<double> table, AgentMemory& next) {
  const FormationGroup& group = *self.group;
  const ResilienceSpec& res = *group.resilience;
  const auto me = static_cast<std::size_t>(self.member);
  const bool scaling = group.scaling != nullptr && group.scaling->enabled;
  // Nothing to work out without heartbeats or scaling: the slot stays as configured.
  if (!group.heartbeats && !scaling) return self.member == 0 ? Vec3{} : memory.slot;

  // Heartbeats: the newest of what it knew and what each member it heard knew; itself now.
  std::uint64_t alive = memory.alive;
  if (group.heartbeats && table.size() == group.members.size()) {
    for (std::size_t k = 0; k < table.size(); ++k) {
      table[k] = k < obs.heartbeats.size() ? obs.heartbeats[k] : -1e300;
    }
    for (const Message& m : obs.inbox) {
      if (m.heartbeats.size() != table.size()) continue;
      for (std::size_t k = 0; k < table.size(); ++k) table[k] = std::max(table[k], m.heartbeats[k]);
    }
    table[me] = obs.t;
    alive = alive_members(table, obs.t, res.heartbeat_timeout);
  }
  next.alive = alive;
  const int leader = acting_leader(alive, res.elect_leader);
  next.leader = leader;

  // The law: an elected leader takes over its reference's motion; the others hold slots.
  const bool leads = leader == self.member;
  if (leads && self.member != 0) next.acting = group.reference->control;
  if (leads) return Vec3{};

  // The slot, recomputed only when the live set changes.
  Vec3 slot = memory.slot;
  if (alive != memory.assigned || memory.leader != leader) {
    slot = slot_of(group, alive, leader, me);
    next.assigned = alive;
  }
  next.slot = slot;

  // Scaling (10)-(11): the newest command heard from the group, applied across its heading.
  if (scaling) {
    for (const Message& m : obs.inbox) {
      if (m.scale_stamp > next.scale_stamp && group.member_of(m.sender) >= 0) {
        next.scale = m.scale;
        next.scale_heading = m.scale_heading;
        next.scale_stamp = m.scale_stamp;
      }
    }
    return scale_across(slot, next.scale, next.scale_heading);
  }
  return slot;
}

// The leader's scaling command from its look-ahead sensor: the factor that fits the formation's
// half-width across the heading into the free space it measured, changed at most `rate` per s.
void lead_scaling(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                  AgentMemory& next) {
  const FormationGroup& group = *self.group;
  const ScalingSpec& sc = *group.scaling;
  const double dt = self.profile->dt;
  const double speed = std::hypot(obs.velocity.x, obs.velocity.y);
  const double heading =
      speed > 1e-3 ? std::atan2(obs.velocity.y, obs.velocity.x) : memory.scale_heading;
  // Half-width of the slots in use: the configured ones while nobody is lost (no allocation in
  // the step), the reconfigured ones otherwise.
  const std::size_t n = group.members.size();
  const std::uint64_t everyone = n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  double width = 0.0;
  if (next.alive == everyone && next.leader == 0) {
    width = half_width_across(group.original, heading);
  } else {
    std::array<Vec3, kMaxGossipMembers> slots;
    width = half_width_across(live_slots(group, next.alive, next.leader, slots), heading);
  }
  double target = 1.0;
  if (obs.corridor.constrained && width > 0.0) {
    const double free = std::min(obs.corridor.left, obs.corridor.right) - self.radius() -
                        self.profile->apf.d_safe - sc.margin;
    target = std::clamp(free / width, sc.min_factor, 1.0);
  }
  const double step = sc.rate * dt;
  next.scale = std::clamp(target, memory.scale - step, memory.scale + step);
  next.scale_heading = heading;
  next.scale_stamp = obs.t;
}

}  // namespace

Command decide_into(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                    AgentMemory& next, std::span<double> heartbeats_out) {
  next = memory;
  return decide_onto(self, memory, obs, next, heartbeats_out);
}

Command decide_onto(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                    AgentMemory& next, std::span<double> heartbeats_out) {
  // Locals, assembled into the Command at the end (zero-filling the result first showed up in
  // the profile); the memory is written where the caller keeps it, not copied there afterwards
  // (a store-forwarding stall, docs/performance.md). `next` starts as a copy of `memory`.

  // A formation member works out who is alive, who leads, its slot and its scale.
  Vec3 offset = self.offset;
  const PathSpec* motion = self.motion;
  Vec3 origin = self.origin;
  Vec3 goal = self.goal != nullptr ? *self.goal : Vec3{};
  bool has_goal = self.goal != nullptr;
  Vec3 shift;  // an elected leader's track: its old leader's, moved by its own slot
  if (self.group != nullptr) {
    offset = group_step(self, memory, obs, heartbeats_out, next);
    if (next.leader == self.member && self.member != 0) {
      // Elected: follow the failed leader's prescription, on a track shifted by this agent's own
      // slot (it does not drive onto the spot where the failed leader stopped).
      const AgentParams& ref = *self.group->reference;
      shift = self.group->original[static_cast<std::size_t>(self.member)];
      motion = ref.motion;
      origin = ref.origin;
      goal = (ref.goal != nullptr ? *ref.goal : Vec3{}) + shift;
      has_goal = ref.goal != nullptr;
    }
    if (next.leader == self.member && self.group->scaling != nullptr &&
        self.group->scaling->enabled && self.senses_obstacles) {
      lead_scaling(self, memory, obs, next);
    }
  }
  next.offset = offset;

  // Nominal command by the law in use, through the registry like any user's law
  // (control/law.hpp): the built-ins (7)(9), (13)(14), (15)-(17), path, goal, none, mission and
  // every registered law see the same inputs.
  const LawBinding* binding = next.acting == ControlLaw::kCustom ? self.profile->law : nullptr;
  const Law& law = binding != nullptr
                       ? *binding->law
                       : law_registry().builtin(
                             next.acting == ControlLaw::kCustom ? ControlLaw::kNone : next.acting);
  const LawInput input{self,   obs,
                       memory, binding != nullptr ? binding->values() : std::span<const double>{},
                       offset, LawTrack{motion, origin, goal, has_goal, shift}};
  const LawOutput out = law.decide(input, next);
  return after_law(self, memory, obs, law, out, next);
}

Command after_law(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                  const Law& law, const LawOutput& out, AgentMemory& next) {
  Vec3 avoidance;
  std::int32_t clamped = 0;
  const ApfSpec& apf = self.profile->apf;
  const Vec3& p = obs.position;
  Vec3 nominal = out.u;

  // (26)-(27): repulsion from what the agent's own sensor sees. Path-driven agents follow their
  // prescription exactly and agents told to hold still hold still: neither avoids.
  if (apf.enabled && law.apf) {
    Vec3 total;
    for (const SensedObstacle& o : obs.obstacles) {
      // (19) effective distance; grad d is the surface normal.
      const double d = obstacle_effective_distance(o.distance, self.radius(), apf.d_safe);
      const ApfForce f = apf_force(d, o.normal, apf);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    // A virtual target has no body: it steers clear of obstacles for its group, not of agents.
    const std::span<const SensedAgent> bodies =
        self.role == Role::kTarget ? std::span<const SensedAgent>{} : obs.agents;
    for (const SensedAgent& a : bodies) {
      // (23) effective distance; grad d points from j to i. Bodies beyond d_max exert nothing:
      // skip them before the division.
      const Vec3 diff = p - a.position;
      const double dist = norm(diff);
      const double d = agent_effective_distance(dist, self.radius(), a.radius, apf.d_safe);
      if (d > apf.d_max) continue;
      const Vec3 grad = dist > 0.0 ? diff / dist : coincident_direction(self.index, a.index);
      const ApfForce f = apf_force(d, grad, apf);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    avoidance = total;
    const Vec3 pull = nominal;
    nominal += total;
    if (apf.escape) {
      nominal += escape_term(self, obs, pull, total, memory, next);
    }
  }

  // (28) then the bound of (1).
  if (self.planar) nominal.z = 0.0;
  Vec3 u = clamp_norm(nominal, self.u_max());

  // The safety filter: the closest command that keeps (5)-(6) at t + dt (safety/barrier.hpp).
  FilterOutcome filter = FilterOutcome::kUnchanged;
  // Most steps no condition can bind: a first count into no room says so, without filling (and
  // zeroing) the 96-condition buffer, which cost more than the conditions themselves.
  if (self.barrier && law.filter && barrier_conditions(self, obs, {}).overflow) {
    std::array<HalfSpace, kMaxHalfSpaces> conditions;
    const BarrierConditions bc = barrier_conditions(self, obs, conditions);
    const Projection safe =
        bc.overflow ? Projection{u, false, true}
                    : project_command(u, std::span(conditions.data(), bc.count), self.u_max());
    if (!safe.feasible && !bc.overflow &&
        self.profile->safety.infeasible == SafetyInfeasible::kRelax) {
      // A robot cannot stop the world: it takes the command that breaks its conditions least.
      u = relax_command(u, std::span(conditions.data(), bc.count), self.u_max()).u;
      filter = FilterOutcome::kRelaxed;
    } else if (!safe.feasible) {
      filter = FilterOutcome::kInfeasible;
    } else if (safe.changed) {
      filter = FilterOutcome::kProjected;
      u = safe.u;
    }
  }
  return {u, out.xi, out.zeta, avoidance, clamped, filter};
}

Decision decide(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                std::span<double> heartbeats_out) {
  Decision d;
  const Command c = decide_into(self, memory, obs, d.memory, heartbeats_out);
  d.u = c.u;
  d.xi = c.xi;
  d.zeta = c.zeta;
  d.avoidance = c.avoidance;
  d.apf_clamped = c.apf_clamped;
  d.filter = c.filter;
  return d;
}

}  // namespace cohort
