#include "cohort/agent.hpp"

#include <algorithm>

#include "cohort/avoidance/apf.hpp"
#include "cohort/control/consensus.hpp"
#include "cohort/control/path.hpp"

namespace cohort {
namespace {

// Adaptive gain law (report §4.1 names it as the fix for its steady tracking error):
// k' = rate |e|^2 - leak (k - k0), kept in [k0, k_max].
double adapt(double k, double k0, const Vec3& error, const ControllerSpec& g, double dt) {
  if (!g.adaptive) return k;
  const double rate = g.adaptation_rate * norm_squared(error) - g.adaptation_leak * (k - k0);
  return std::clamp(k + rate * dt, k0, g.k_max);
}

// A direction for two agents at the same point: opposite for the two, fixed by their indices.
Vec3 coincident_direction(int self, int other) {
  return self < other ? Vec3{-1.0, 0.0, 0.0} : Vec3{1.0, 0.0, 0.0};
}

}  // namespace

const ControlProfile& default_profile() {
  static const ControlProfile kDefault{};
  return kDefault;
}

AgentMemory initial_memory(const AgentParams& self) {
  return {self.profile->gains.k_f, self.profile->gains.k_c};
}

Decision decide(const AgentParams& self, const AgentMemory& memory, const Observation& obs) {
  // Locals, assembled into the Decision at the end: zero-filling the 120-byte result first
  // showed up in the profile (docs/performance.md).
  AgentMemory next = memory;
  Vec3 xi, zeta, avoidance;
  std::int32_t clamped = 0;
  const ControllerSpec& g = self.profile->gains;
  const ApfSpec& apf = self.profile->apf;
  const double dt = self.profile->dt;
  const Vec3& p = obs.position;

  // Nominal command by control law.
  Vec3 nominal;
  switch (self.control) {
    case ControlLaw::kFormation:
      // (7)/(15) then (9)
      xi = formation_error(p, self.offset, obs.inbox);
      nominal = consensus_control(xi, memory.k_f, g.gamma, g.switching, g.boundary_layer);
      next.k_f = adapt(memory.k_f, g.k_f, xi, g, dt);
      break;
    case ControlLaw::kContainment:
      // (13)/(16) then (14)
      zeta = containment_error(p, obs.inbox);
      nominal = consensus_control(zeta, memory.k_c, g.mu, g.switching, g.boundary_layer);
      next.k_c = adapt(memory.k_c, g.k_c, zeta, g, dt);
      break;
    case ControlLaw::kPath:
      // (18): the velocity that lands on the prescribed path at t + dt.
      nominal = self.motion == nullptr
                    ? (self.origin - p) / dt
                    : (path_position(*self.motion, self.origin, obs.t + dt) - p) / dt;
      break;
    case ControlLaw::kGoal:
      nominal = self.has_goal ? (self.goal - p) * g.k_att : Vec3{};
      break;
    case ControlLaw::kNone:
      break;
  }

  // (26)-(27): repulsion from what the agent's own sensor sees. Path-driven agents follow their
  // prescription exactly and agents told to hold still hold still: neither avoids.
  if (apf.enabled && self.control != ControlLaw::kPath && self.control != ControlLaw::kNone) {
    Vec3 total;
    for (const SensedObstacle& o : obs.obstacles) {
      // (19) effective distance; grad d is the surface normal.
      const double d = obstacle_effective_distance(o.distance, self.radius, apf.d_safe);
      const ApfForce f = apf_force(d, o.normal, apf);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    for (const SensedAgent& a : obs.agents) {
      // (23) effective distance; grad d points from j to i. Bodies beyond d_max exert nothing:
      // skip them before the division.
      const Vec3 diff = p - a.position;
      const double dist = norm(diff);
      const double d = agent_effective_distance(dist, self.radius, a.radius, apf.d_safe);
      if (d > apf.d_max) continue;
      const Vec3 grad = dist > 0.0 ? diff / dist : coincident_direction(self.index, a.index);
      const ApfForce f = apf_force(d, grad, apf);
      total += f.force;
      clamped += f.clamped ? 1 : 0;
    }
    avoidance = total;
    nominal += total;
  }

  // (28) then the bound of (1).
  if (self.planar) nominal.z = 0.0;
  return {clamp_norm(nominal, self.u_max), next, xi, zeta, avoidance, clamped};
}

}  // namespace cohort
