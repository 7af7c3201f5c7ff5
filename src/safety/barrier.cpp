#include "cohort/safety/barrier.hpp"

#include <algorithm>

#include "cohort/avoidance/apf.hpp"

namespace cohort {

BarrierConditions barrier_conditions(const AgentParams& self, const Observation& obs,
                                     std::span<HalfSpace> out) {
  BarrierConditions result;
  const ControlProfile& profile = *self.profile;
  const double rate = profile.safety.gamma / profile.dt;  // gamma / dt, 1/s
  const double d_safe = profile.apf.d_safe;
  // s: the view's largest age when the command acts: the declared bound, or the age a stamped
  // view is known to reach when that is longer.
  const double tau = std::max(profile.delay, obs.delay);
  // Under a delay h is the worst case when the command acts; below zero the agent may only not
  // close in (barrier.hpp): the margin is then possibly, not surely, short, and pushing away at
  // gamma |h| / dt would ask for more than u_max.
  const auto held = [tau](double h) { return tau > 0.0 ? std::max(h, 0.0) : h; };
  const auto add = [&](Vec3 n, double b) {
    if (self.planar) n.z = 0.0;                // the step cannot move a ground robot vertically
    if (b <= -self.u_max() * norm(n)) return;  // holds for every |u| <= u_max
    if (result.count == out.size()) {
      result.overflow = true;
      return;
    }
    out[result.count++] = {n, b};
  };
  if (self.senses_obstacles) {
    for (const SensedObstacle& o : obs.obstacles) {
      // (5): h = signed surface distance - (r_i + d_safe).
      const double h = obstacle_effective_distance(o.distance, self.radius(), d_safe) -
                       kBarrierMargin - delay_margin(self.u_max(), o.speed, tau);
      add(o.normal, -rate * held(h) + o.speed);
    }
  }
  if (self.senses_agents && self.role != Role::kTarget) {
    // add() drops a condition with b <= -u_max |n|. The n of a pair is a unit vector as rounded
    // (|n| within a few ulps of 1, less when planar), so a b at or below -u_max (1 + 1e-9) is
    // dropped whatever n is: such a pair skips the divisions and the norm that n takes. (A pair
    // so close that rounding bends |n|, below ~1e-150 m apart, has b > -u_max: never skipped.)
    const double drop = -self.u_max() * (1.0 + 1e-9);
    for (const SensedAgent& a : obs.agents) {
      // (6): h = |p_i - p_j| - (r_i + r_j + 2 d_safe).
      const Vec3 diff = obs.position - a.position;
      const double dist = norm(diff);
      const double h = agent_effective_distance(dist, self.radius(), a.radius, d_safe) -
                       kBarrierMargin - delay_margin(self.u_max(), a.speed, tau);
      const double b = a.shares_barrier ? -0.5 * rate * held(h) : -rate * held(h) + a.speed;
      if (b <= drop) continue;
      const Vec3 n = dist > 0.0 ? diff / dist : Vec3{a.index < self.index ? 1.0 : -1.0, 0, 0};
      add(n, b);
    }
  }
  return result;
}

}  // namespace cohort
