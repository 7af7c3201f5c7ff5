#include "cohort/mission/explorer.hpp"

#include <algorithm>
#include <array>

#include "cohort/avoidance/apf.hpp"
#include "cohort/geometry/hull.hpp"

namespace cohort {
namespace {

bool listed(const std::vector<int>& ids, int index) {
  return std::find(ids.begin(), ids.end(), index) != ids.end();
}

// The lost robot (index into plan.lost) to go for with known positions: the nearest left.
int nearest_known(const MissionPlan& plan, const Vec3& p, std::uint64_t rescued) {
  int best = -1;
  double best_d = 0.0;
  for (std::size_t k = 0; k < plan.lost.size(); ++k) {
    if ((rescued >> k & 1u) != 0 || (plan.assigned >> k & 1u) == 0) continue;
    const double d = norm(plan.lost_known[k] - p);
    if (best < 0 || d < best_d) {
      best = static_cast<int>(k);
      best_d = d;
    }
  }
  return best;
}

// What comes after the formation has settled or a robot is in: the sweep, or with known positions
// the nearest lost robot left, or home.
void go_on(const MissionPlan& plan, const Vec3& p, std::uint64_t rescued, AgentMemory& next) {
  if (plan.sweep) {
    next.phase = MissionPhase::kSearch;
    return;
  }
  next.chasing = nearest_known(plan, p, rescued);
  next.phase = next.chasing >= 0 ? MissionPhase::kRescue : MissionPhase::kReturn;
  if (next.chasing >= 0)
    next.rescue.target = plan.lost_known[static_cast<std::size_t>(next.chasing)];
}

// Whether the lost robot k (index into plan.lost) is one this explorer carries: brought in, or
// the one it goes for once that is inside the hull.
bool carries(const AgentMemory& memory, int k) {
  return (memory.rescued >> k & 1u) != 0 || (k == memory.chasing && memory.rescue.hold > 0.0);
}

// The mean offset from p, in the ground plane, of the carried robots it sees (brought in: the
// `rescued` bits; not the one it goes for), and how many.
int carried_offset(const MissionPlan& plan, std::uint64_t rescued, int chasing,
                   const Observation& obs, Vec3& mean) {
  int count = 0;
  mean = Vec3{};
  for (const SensedAgent& a : obs.agents) {
    const auto it = std::find(plan.lost.begin(), plan.lost.end(), a.index);
    if (it == plan.lost.end()) continue;
    const auto k = static_cast<int>(it - plan.lost.begin());
    if (k == chasing || (rescued >> k & 1u) == 0) continue;
    mean += Vec3{a.position.x - obs.position.x, a.position.y - obs.position.y, 0.0};
    ++count;
  }
  if (count > 0) mean = mean / static_cast<double>(count);
  return count;
}

// Where to put the swarm's centre to take in the robot at q: q itself when it carries nobody;
// otherwise standoff short of q, so that q enters the hull on the side away from the carried
// robots (opposite their mean offset; along the approach when they sit at the centre). Their
// resting points are then never on the line the new robot is drawn in along.
Vec3 intake_point(const MissionPlan& plan, std::uint64_t rescued, int chasing,
                  const Observation& obs, const Vec3& q) {
  Vec3 mean;
  if (carried_offset(plan, rescued, chasing, obs, mean) == 0) return q;
  const Vec3& p = obs.position;
  Vec3 away = mean * -1.0;
  if (norm(away) < 0.25 * plan.standoff) away = Vec3{q.x - p.x, q.y - p.y, 0.0};
  const double length = norm(away);
  if (length < 1e-9) return q;
  const Vec3 at = q - away * (plan.standoff / length);
  return {at.x, at.y, q.z};
}

}  // namespace

Vec3 carried_clearance(const AgentParams& self, const AgentMemory& memory, const Observation& obs) {
  Vec3 total;
  const ApfSpec& apf = self.profile->apf;
  if (self.mission == nullptr || !apf.enabled) return total;
  const MissionPlan& plan = *self.mission;
  for (const SensedAgent& a : obs.agents) {
    const auto it = std::find(plan.lost.begin(), plan.lost.end(), a.index);
    if (it == plan.lost.end() || !carries(memory, static_cast<int>(it - plan.lost.begin())))
      continue;
    const Vec3 offset{a.position.x - obs.position.x, a.position.y - obs.position.y, 0.0};
    for (const SensedObstacle& o : obs.obstacles) {
      // Convexity: the robot's surface distance is at least the explorer's plus n . offset;
      // then (19) with the robot's radius.
      const double bound = o.distance + dot(o.normal, offset);
      const double d = obstacle_effective_distance(bound, a.radius, apf.d_safe);
      if (d > apf.d_max) continue;
      total += apf_force(d, Vec3{o.normal.x, o.normal.y, 0.0}, apf).force;
    }
  }
  return total;
}

const char* to_string(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::kFormation:
      return "formation";
    case MissionPhase::kSearch:
      return "search";
    case MissionPhase::kRescue:
      return "rescue";
    case MissionPhase::kReturn:
      return "return";
    case MissionPhase::kDone:
      return "done";
  }
  return "?";
}

Vec3 explorer_goal(const AgentParams& self, const AgentMemory& memory, const Observation& obs,
                   AgentMemory& next) {
  const MissionPlan& plan = *self.mission;
  const Vec3& p = obs.position;
  const double dt = self.profile->dt;
  constexpr double kWaypointReached = 0.5;  // m

  switch (memory.phase) {
    case MissionPhase::kFormation: {
      // Wait for the pentagon: the mean slot error its rescuers report.
      double sum = 0.0;
      int count = 0;
      for (const Message& m : obs.inbox) {
        if (!listed(plan.rescuers, m.sender)) continue;
        sum += norm(m.position - m.offset - p);
        ++count;
      }
      if (count > 0 && sum / count < plan.settle_error) go_on(plan, p, memory.rescued, next);
      return p;
    }
    case MissionPhase::kSearch: {
      // A lost robot in the sensor's footprint that is not in yet: go and get it.
      for (const SensedAgent& a : obs.agents) {
        const auto it = std::find(plan.lost.begin(), plan.lost.end(), a.index);
        if (it == plan.lost.end()) continue;
        const auto k = static_cast<int>(it - plan.lost.begin());
        if ((memory.rescued >> k & 1u) != 0) continue;
        next.phase = MissionPhase::kRescue;
        next.chasing = k;
        next.rescue.target = a.position;
        next.rescue.hold = 0.0;
        return intake_point(plan, memory.rescued, k, obs, a.position);
      }
      if (memory.lane >= static_cast<int>(plan.lanes.size())) {
        next.phase = MissionPhase::kReturn;
        return plan.safe_zone;
      }
      const Vec3& w = plan.lanes[static_cast<std::size_t>(memory.lane)];
      if (norm(Vec3{w.x - p.x, w.y - p.y, 0.0}) < kWaypointReached)
        next.lane = static_cast<std::int16_t>(memory.lane + 1);
      return w;
    }
    case MissionPhase::kRescue: {
      const int lost_index = plan.lost[static_cast<std::size_t>(memory.chasing)];
      // Where the lost robot is, if the sensor sees it; the hull of the rescuers it sees.
      std::array<Vec3, 32> hull;
      std::size_t corners = 0;
      bool seen = false;
      for (const SensedAgent& a : obs.agents) {
        if (a.index == lost_index) {
          next.rescue.target = a.position;
          seen = true;
        } else if (corners < hull.size() && listed(plan.rescuers, a.index)) {
          hull[corners++] = a.position;
        }
      }
      const bool inside =
          seen && corners >= 2 &&
          distance_to_hull(next.rescue.target, std::span(hull.data(), corners)) <= 1e-6;
      next.rescue.hold = inside ? memory.rescue.hold + dt : 0.0;
      if (next.rescue.hold >= plan.rescued_hold) {
        next.rescued = memory.rescued | (std::uint64_t{1} << memory.chasing);
        next.chasing = -1;
        next.rescue.hold = 0.0;
        go_on(plan, p, next.rescued, next);
        return next.phase == MissionPhase::kRescue
                   ? intake_point(plan, next.rescued, next.chasing, obs, next.rescue.target)
                   : next.rescue.target;
      }
      return intake_point(plan, next.rescued, next.chasing, obs, next.rescue.target);
    }
    case MissionPhase::kReturn:
      if (norm(Vec3{plan.safe_zone.x - p.x, plan.safe_zone.y - p.y, 0.0}) <
          0.5 * plan.safe_radius) {
        next.phase = MissionPhase::kDone;
      }
      return plan.safe_zone;
    case MissionPhase::kDone:
      return plan.safe_zone;
  }
  return p;
}

}  // namespace cohort
