#include "cohort/metrics/metrics.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "cohort/geometry/hull.hpp"
#include "cohort/model.hpp"

namespace cohort {

void leaders_reaching(const Model& model, const Digraph& graph, int follower, std::vector<int>& out,
                      std::vector<int>& queue) {
  out.clear();
  if (graph.nodes <= 64) {
    // A small scene (where this runs for each follower at every step): the agents still to
    // expand, those seen and the leaders found as bits; the set does not depend on the order of
    // the search, and reading the bits out gives it in ascending order without a sort.
    std::uint64_t todo = std::uint64_t{1} << follower;
    std::uint64_t seen = todo;
    std::uint64_t leaders = 0;
    while (todo != 0) {
      const int k = std::countr_zero(todo);
      todo &= todo - 1;
      for (int j : graph.in_neighbours(k)) {
        const std::uint64_t bit = std::uint64_t{1} << j;
        const AgentParams& a = model.agents[static_cast<std::size_t>(j)];
        if ((seen & bit) != 0 || a.role == Role::kTarget) continue;
        seen |= bit;
        (a.control == ControlLaw::kContainment ? todo : leaders) |= bit;
      }
    }
    for (; leaders != 0; leaders &= leaders - 1) out.push_back(std::countr_zero(leaders));
    return;
  }
  // Otherwise `queue` and `out` double as the visited list.
  queue.clear();
  queue.push_back(follower);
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

void containment_hull(const Model& model, const State& state, const Digraph& graph, int follower,
                      std::vector<Vec3>& hull, std::vector<int>& leaders, std::vector<int>& queue) {
  if (model.has_range_links) {
    leaders_reaching(model, graph, follower, leaders, queue);
  } else {
    const auto up = model.upstream(follower);
    leaders.assign(up.begin(), up.end());
  }
  hull.clear();
  for (int k : leaders) hull.push_back(state.position[static_cast<std::size_t>(k)]);
}

int slot_reference(const Model& model, const State& state, std::span<const AgentMemory> memory,
                   int i) {
  const auto ui = static_cast<std::size_t>(i);
  if (state.failed[ui] != 0) return -1;
  const int ref = model.reference[ui];
  const AgentParams& a = model.agents[ui];
  if (a.group == nullptr || ref < 0) return ref;
  const int leader = memory[ui].leader;
  return leader == a.member || leader < 0 ? -1 : a.group->members[static_cast<std::size_t>(leader)];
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
    containment_hull(model, state, graph, f.index, hull, c.leaders, queue);
    c.linked = !c.leaders.empty();
    if (c.linked) {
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
