#include "mission/plan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cohort/resilience/assignment.hpp"

namespace cohort {
namespace {

std::vector<int> indices(const std::vector<std::string>& ids,
                         const std::map<std::string, int>& index) {
  std::vector<int> out;
  out.reserve(ids.size());
  for (const std::string& id : ids) out.push_back(index.at(id));
  return out;
}

// Boustrophedon lanes across a strip, `spacing` apart, each the strip's full height.
std::vector<Vec3> lanes_of(double x0, double x1, double y0, double y1, double spacing, double z) {
  std::vector<Vec3> lanes;
  bool up = true;
  for (double x = x0 + 0.5 * spacing; x <= x1 - 0.25 * spacing || lanes.empty(); x += spacing) {
    lanes.push_back({x, up ? y0 : y1, z});
    lanes.push_back({x, up ? y1 : y0, z});
    up = !up;
  }
  return lanes;
}

}  // namespace

void plan_mission(Model& m, const std::map<std::string, int>& index,
                  std::vector<std::pair<int, int>>& edges) {
  const MissionSpec& ms = *m.spec.mission;
  const std::vector<int> explorers = indices(ms.explorers, index);
  const std::vector<int> rescuers = indices(ms.rescuers, index);
  const std::vector<int> lost = indices(ms.lost, index);
  const std::size_t e_count = explorers.size();
  const std::size_t per = rescuers.size() / e_count;
  const auto start = [&](int i) { return m.start(i); };

  // The slots of a regular polygon around an explorer, the first one ahead (+x).
  std::vector<Vec3> slot(per);
  for (std::size_t k = 0; k < per; ++k) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(per);
    slot[k] = {ms.formation_radius * std::cos(a), ms.formation_radius * std::sin(a), 0.0};
  }

  // Task allocation: rescuer -> (explorer, slot).
  std::vector<int> column(rescuers.size());
  if (ms.automatic_allocation) {
    const std::size_t cols = e_count * per;
    std::vector<double> cost(rescuers.size() * cols);
    for (std::size_t r = 0; r < rescuers.size(); ++r) {
      for (std::size_t e = 0; e < e_count; ++e) {
        for (std::size_t k = 0; k < per; ++k) {
          cost[r * cols + e * per + k] = norm(start(rescuers[r]) - (start(explorers[e]) + slot[k]));
        }
      }
    }
    column = min_cost_assignment(cost, static_cast<int>(rescuers.size()), static_cast<int>(cols));
  } else {
    for (std::size_t r = 0; r < rescuers.size(); ++r) column[r] = static_cast<int>(r);
  }
  std::vector<std::vector<int>> swarm(e_count, std::vector<int>(per, -1));
  for (std::size_t r = 0; r < rescuers.size(); ++r) {
    const auto c = static_cast<std::size_t>(column[r]);
    swarm[c / per][c % per] = rescuers[r];
  }

  // Slots and links of each swarm.
  for (std::size_t e = 0; e < e_count; ++e) {
    for (std::size_t k = 0; k < per; ++k) {
      const int r = swarm[e][k];
      AgentParams& a = m.agents[static_cast<std::size_t>(r)];
      a.offset = slot[k];
      a.control = ControlLaw::kFormation;
      edges.emplace_back(r, explorers[e]);
      edges.emplace_back(r, swarm[e][(k + per - 1) % per]);
      edges.emplace_back(r, swarm[e][(k + 1) % per]);
      edges.emplace_back(explorers[e], r);
    }
  }

  // Search strips: the area split along x, one strip per explorer (auto: nearest, Hungarian).
  const double width = (ms.area.max.x - ms.area.min.x) / static_cast<double>(e_count);
  std::vector<int> strip(e_count);
  if (ms.automatic_allocation) {
    std::vector<double> cost(e_count * e_count);
    for (std::size_t e = 0; e < e_count; ++e) {
      for (std::size_t k = 0; k < e_count; ++k) {
        const Vec3 centre{ms.area.min.x + (static_cast<double>(k) + 0.5) * width,
                          0.5 * (ms.area.min.y + ms.area.max.y), 0.0};
        const Vec3 d = start(explorers[e]) - centre;
        cost[e * e_count + k] = std::hypot(d.x, d.y);
      }
    }
    strip = min_cost_assignment(cost, static_cast<int>(e_count), static_cast<int>(e_count));
  } else {
    for (std::size_t e = 0; e < e_count; ++e) strip[e] = static_cast<int>(e);
  }

  // With known positions the lost robots are shared out too: each to the explorer whose strip
  // holds it (or, without an area, the nearest explorer), so no two swarms chase the same one.
  std::vector<std::uint64_t> assigned(e_count, 0);
  for (std::size_t k = 0; k < lost.size() && k < 64; ++k) {
    const Vec3 at = start(lost[k]);
    std::size_t owner = 0;
    if (width > 0.0) {
      const auto s = static_cast<std::size_t>(std::clamp(std::floor((at.x - ms.area.min.x) / width),
                                                         0.0, static_cast<double>(e_count - 1)));
      for (std::size_t e = 0; e < e_count; ++e) {
        if (static_cast<std::size_t>(strip[e]) == s) owner = e;
      }
    } else {
      for (std::size_t e = 1; e < e_count; ++e) {
        if (norm(start(explorers[e]) - at) < norm(start(explorers[owner]) - at)) owner = e;
      }
    }
    assigned[owner] |= std::uint64_t{1} << k;
  }

  double lost_reach = 0.0;  // the longest radio among the lost robots, m
  for (int l : lost) lost_reach = std::max(lost_reach, m.comm_range[static_cast<std::size_t>(l)]);

  m.missions.assign(e_count, MissionPlan{});  // agents point into it: sized once, here
  for (std::size_t e = 0; e < e_count; ++e) {
    MissionPlan& plan = m.missions[e];
    plan.rescuers = swarm[e];
    plan.lost = lost;
    for (int l : lost) plan.lost_known.push_back(start(l));
    plan.sweep = ms.sweep;
    plan.assigned = assigned[e];
    if (ms.sweep) {
      const double x0 = ms.area.min.x + static_cast<double>(strip[e]) * width;
      plan.lanes = lanes_of(x0, x0 + width, ms.area.min.y, ms.area.max.y, ms.lane_spacing,
                            start(explorers[e]).z);
    }
    // Home for each swarm: side by side across the safe zone, so the swarms do not meet there,
    // and far enough apart that no lost robot at one centre hears a rescuer of the other (a
    // rescuer is at most formation_radius from its centre): its own swarm alone holds it.
    const double spread =
        std::max(2.0 * ms.formation_radius + 2.0, ms.formation_radius + lost_reach + 1.0);
    plan.safe_zone =
        ms.safe_zone +
        Vec3{0.0, (static_cast<double>(e) - 0.5 * static_cast<double>(e_count - 1)) * spread, 0.0};
    plan.safe_radius = ms.safe_radius;
    plan.settle_error = ms.settle_error;
    plan.rescued_hold = ms.rescued_hold;
    plan.standoff = 0.5 * ms.formation_radius;
    m.agents[static_cast<std::size_t>(explorers[e])].mission = &plan;
  }
}

}  // namespace cohort
