#include "cohort/metrics/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "cohort/avoidance/apf.hpp"
#include "cohort/geometry/hull.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/model.hpp"

namespace cohort {
namespace {

void fold_min(std::optional<double>& into, double value) {
  if (!into || value < *into) into = value;
}

}  // namespace

std::vector<FollowerContainment> measure_containment(const Model& model, const State& state,
                                                     const Digraph& graph) {
  std::vector<FollowerContainment> out;
  std::vector<Vec3> hull;
  std::vector<bool> seen(static_cast<std::size_t>(model.agent_count), false);
  for (const AgentParams& f : model.agents) {
    if (f.control != ControlLaw::kContainment) continue;
    FollowerContainment c;
    c.index = f.index;
    // The leaders whose state reaches f through the current links, through other followers: the
    // hull (4)/(12) that containment drives it into.
    std::fill(seen.begin(), seen.end(), false);
    std::deque<int> queue{f.index};
    seen[static_cast<std::size_t>(f.index)] = true;
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop_front();
      for (int j : graph.in_neighbours(v)) {
        const auto uj = static_cast<std::size_t>(j);
        if (seen[uj] || model.agents[uj].role == Role::kTarget) continue;
        seen[uj] = true;
        if (model.agents[uj].control == ControlLaw::kContainment) {
          queue.push_back(j);
        } else {
          c.leaders.push_back(j);
        }
      }
    }
    std::sort(c.leaders.begin(), c.leaders.end());
    c.linked = !c.leaders.empty();
    if (c.linked) {
      hull.clear();
      for (int k : c.leaders) hull.push_back(state.position[static_cast<std::size_t>(k)]);
      c.hull_distance = distance_to_hull(state.position[static_cast<std::size_t>(f.index)], hull);
      c.inside = c.hull_distance <= kInsideTolerance;
      Vec3 centroid;
      for (const Vec3& v : hull) centroid += v;
      centroid = centroid / static_cast<double>(hull.size());
      c.centroid_distance = norm(state.position[static_cast<std::size_t>(f.index)] - centroid);
    }
    out.push_back(std::move(c));
  }
  return out;
}

StepMetrics measure_step(const Model& model, const State& state, std::span<const Decision> decided,
                         const Digraph& graph, SafetyRecord& safety) {
  StepMetrics row;
  row.t = state.t;
  const double d_safe = model.spec.apf.d_safe;

  // (2): formation error against the reference each slot is defined from.
  double formation_sq = 0.0;
  double xi_sq = 0.0;
  double zeta_sq = 0.0;
  for (const AgentParams& a : model.agents) {
    const auto i = static_cast<std::size_t>(a.index);
    xi_sq += norm_squared(decided[i].xi);
    zeta_sq += norm_squared(decided[i].zeta);
    row.apf_clamped += decided[i].apf_clamped;
    const int ref = model.reference[i];
    if (ref < 0) continue;
    formation_sq +=
        norm_squared(state.position[i] - state.position[static_cast<std::size_t>(ref)] - a.offset);
  }
  row.formation_error = std::sqrt(formation_sq);
  row.xi_norm = std::sqrt(xi_sq);
  row.zeta_norm = std::sqrt(zeta_sq);

  // (4)/(12): distance to the hull of the linked leaders.
  double containment_sq = 0.0;
  for (const FollowerContainment& c : measure_containment(model, state, graph)) {
    if (!c.linked) continue;
    containment_sq += c.hull_distance * c.hull_distance;
    row.followers_inside += c.inside ? 1 : 0;
  }
  row.containment_error = std::sqrt(containment_sq);

  // (5)-(6) on the true geometry, for every body (the agents' sensors play no part here).
  for (std::size_t pi = 0; pi < model.physical.size(); ++pi) {
    const int i = model.physical[pi];
    const auto ui = static_cast<std::size_t>(i);
    const double r_i = model.agents[ui].radius;
    for (std::size_t q = 0; q < model.obstacle_geometry.size(); ++q) {
      const double s =
          surface_distance(model.obstacle_geometry[q], state.obstacle_center[q], state.position[ui])
              .distance;
      const double margin = obstacle_effective_distance(s, r_i, d_safe);  // (5)
      fold_min(row.min_obstacle_margin, margin);
      if (margin < 0.0) safety.obstacle_violations.emplace(i, static_cast<int>(q));
      if (s < r_i) safety.collisions.emplace(i, -1 - static_cast<int>(q));
    }
    for (std::size_t pj = pi + 1; pj < model.physical.size(); ++pj) {
      const int j = model.physical[pj];
      const auto uj = static_cast<std::size_t>(j);
      const double r_j = model.agents[uj].radius;
      const double dist = norm(state.position[ui] - state.position[uj]);
      const double margin = agent_effective_distance(dist, r_i, r_j, d_safe);  // (6)
      fold_min(row.min_agent_margin, margin);
      if (margin < 0.0) safety.agent_violations.emplace(i, j);
      if (dist < r_i + r_j) safety.collisions.emplace(i, j);
    }
  }
  if (row.min_obstacle_margin) fold_min(safety.min_obstacle_margin, *row.min_obstacle_margin);
  if (row.min_agent_margin) fold_min(safety.min_agent_margin, *row.min_agent_margin);
  return row;
}

}  // namespace cohort
