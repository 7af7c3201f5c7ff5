#include "cohort/metrics/metrics.hpp"

#include <algorithm>

#include "cohort/geometry/hull.hpp"
#include "cohort/model.hpp"

namespace cohort {

void leaders_reaching(const Model& model, const Digraph& graph, int follower, std::vector<int>& out,
                      std::vector<int>& queue) {
  out.clear();
  queue.clear();
  queue.push_back(follower);
  // `queue` doubles as the visited list: range-link scenarios are small.
  const auto seen = [&](int j) {
    return std::find(queue.begin(), queue.end(), j) != queue.end() ||
           std::find(out.begin(), out.end(), j) != out.end();
  };
  for (std::size_t head = 0; head < queue.size(); ++head) {
    for (int j : graph.in_neighbours(queue[head])) {
      const AgentParams& a = model.agents[static_cast<std::size_t>(j)];
      if (a.role == Role::kTarget || seen(j)) continue;
      if (a.control == ControlLaw::kContainment) {
        queue.push_back(j);
      } else {
        out.push_back(j);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

std::vector<FollowerContainment> measure_containment(const Model& model, const State& state,
                                                     const Digraph& graph) {
  std::vector<FollowerContainment> out;
  std::vector<Vec3> hull;
  std::vector<int> queue;
  for (const AgentParams& f : model.agents) {
    if (f.control != ControlLaw::kContainment) continue;
    FollowerContainment c;
    c.index = f.index;
    if (model.has_range_links) {
      leaders_reaching(model, graph, f.index, c.leaders, queue);
    } else {
      const auto up = model.upstream(f.index);
      c.leaders.assign(up.begin(), up.end());
    }
    c.linked = !c.leaders.empty();
    if (c.linked) {
      hull.clear();
      for (int k : c.leaders) hull.push_back(state.position[static_cast<std::size_t>(k)]);
      const Vec3& p = state.position[static_cast<std::size_t>(f.index)];
      c.hull_distance = distance_to_hull(p, hull);
      c.inside = c.hull_distance <= kInsideTolerance;
      Vec3 centroid;
      for (const Vec3& v : hull) centroid += v;
      centroid = centroid / static_cast<double>(hull.size());
      c.centroid_distance = norm(p - centroid);
    }
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace cohort
