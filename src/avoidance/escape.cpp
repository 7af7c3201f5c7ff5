#include "cohort/avoidance/escape.hpp"

#include <cmath>

#include "cohort/avoidance/apf.hpp"

namespace cohort {
namespace {

constexpr double kProgress = 0.95;  // the pull must shrink below this share of its stall size

// The unit horizontal normal (pointing at the agent) of what is nearest by effective distance
// (19)/(23) among what repels it; false when nothing within d_max has a horizontal normal.
bool nearest_normal(const AgentParams& self, const Observation& obs, Vec3& normal) {
  const ApfSpec& apf = self.profile->apf;
  double best = apf.d_max;
  bool found = false;
  const auto consider = [&](double d, const Vec3& n) {
    const double xy = std::hypot(n.x, n.y);
    if (d > best || !(xy > 0.0)) return;
    best = d;
    normal = Vec3{n.x / xy, n.y / xy, 0.0};
    found = true;
  };
  if (self.senses_obstacles) {
    for (const SensedObstacle& o : obs.obstacles) {
      consider(obstacle_effective_distance(o.distance, self.radius(), apf.d_safe), o.normal);
    }
  }
  if (self.senses_agents && self.role != Role::kTarget) {
    for (const SensedAgent& a : obs.agents) {
      const Vec3 diff = obs.position - a.position;
      consider(agent_effective_distance(norm(diff), self.radius(), a.radius, apf.d_safe), diff);
    }
  }
  return found;
}

// The boundary walk's command in place of the pull: towards the nearest thing and along it.
Vec3 boundary_walk(const ApfSpec& apf, const Vec3& pull, const Vec3& normal) {
  const Vec3 along{-normal.y, normal.x, 0.0};  // z x n
  return (along * apf.escape_gain - normal) * norm(pull);
}

}  // namespace

Vec3 escape_term(const AgentParams& self, const Observation& obs, const Vec3& pull,
                 const Vec3& repulsion, const AgentMemory& memory, AgentMemory& next) {
  const ApfSpec& apf = self.profile->apf;
  const double dt = self.profile->dt;
  // The midpoint of the last step: an agent chattering between two points keeps it in place.
  const Vec3 p = obs.position - obs.velocity * (0.5 * dt);
  Vec3 normal;
  if (memory.stall < 0.0F) {
    // Escaping: walk the boundary until closer and the way ahead is clear of what blocked it.
    if (!nearest_normal(self, obs, normal) ||
        (norm(pull) < kProgress * static_cast<double>(memory.stall_pull) &&
         dot(pull, normal) >= 0.0)) {
      next.stall = 0.0F;
      return {};
    }
    return boundary_walk(apf, pull, normal) - pull;
  }
  // Watching: a window opens when the field acts on an agent that wants to move.
  if (!(norm_squared(repulsion) > 0.0 && norm(pull) > apf.stall_pull)) {
    next.stall = 0.0F;
    return {};
  }
  if (memory.stall == 0.0F) {
    next.stall_x = static_cast<float>(p.x);
    next.stall_y = static_cast<float>(p.y);
  }
  next.stall = memory.stall + static_cast<float>(dt);
  if (next.stall < static_cast<float>(apf.stall_time)) return {};
  const double moved =
      std::hypot(p.x - static_cast<double>(next.stall_x), p.y - static_cast<double>(next.stall_y));
  if (moved >= apf.stall_speed * apf.stall_time || !nearest_normal(self, obs, normal)) {
    next.stall = 0.0F;  // it got somewhere (or nothing is there to walk round): watch afresh
    return {};
  }
  next.stall = -1.0F;
  next.stall_pull = static_cast<float>(norm(pull));
  return boundary_walk(apf, pull, normal) - pull;
}

}  // namespace cohort
