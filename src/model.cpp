#include "cohort/model.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "cohort/avoidance/apf.hpp"
#include "cohort/control/path.hpp"
#include "cohort/state.hpp"

namespace cohort {
namespace {

bool is_reference_law(ControlLaw law) {
  return law == ControlLaw::kPath || law == ControlLaw::kGoal || law == ControlLaw::kNone;
}

// A leader for containment: an agent with a body that does not itself seek containment.
bool is_hull_leader(const AgentParams& a) {
  return a.role != Role::kTarget && a.control != ControlLaw::kContainment;
}

AgentParams make_params(const ScenarioSpec& spec, const AgentSpec& a, int index) {
  AgentParams p;
  p.index = index;
  p.role = a.role;
  p.control = a.control;
  p.radius = a.radius;
  p.u_max = a.u_max;
  p.sensor_range = a.sensor_range;
  p.senses_obstacles = a.senses_obstacles;
  p.senses_agents = a.senses_agents;
  p.planar = a.planar;
  p.dynamics = a.dynamics;
  p.offset = a.offset;
  p.motion = a.motion;
  p.has_goal = a.goal.has_value();
  p.goal = a.goal.value_or(Vec3{});
  p.gains = spec.controller;
  p.apf = spec.apf;
  p.dt = spec.dt;
  return p;
}

// The graph restricted to edges whose sender passes `keep`.
Digraph filter_senders(const Digraph& g, const std::vector<AgentParams>& agents, auto keep) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < g.nodes; ++i) {
    for (int j : g.in_neighbours(i)) {
      if (keep(agents[static_cast<std::size_t>(j)])) edges.emplace_back(i, j);
    }
  }
  return make_digraph(g.nodes, edges);
}

std::string join_ids(const std::vector<std::string>& ids, const std::vector<int>& which) {
  std::string out;
  for (int i : which) out += (out.empty() ? "" : ", ") + ids[static_cast<std::size_t>(i)];
  return out;
}

// Nearest upstream reference of formation agent i through formation agents (BFS over
// in-neighbours, lowest index first at equal depth); -1 when none.
int find_reference(const Digraph& g, const std::vector<AgentParams>& agents, int i) {
  std::vector<bool> seen(static_cast<std::size_t>(g.nodes), false);
  std::deque<int> queue{i};
  seen[static_cast<std::size_t>(i)] = true;
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    for (int j : g.in_neighbours(v)) {
      const auto uj = static_cast<std::size_t>(j);
      if (seen[uj]) continue;
      seen[uj] = true;
      if (is_reference_law(agents[uj].control)) return j;
      if (agents[uj].control == ControlLaw::kFormation) queue.push_back(j);
    }
  }
  return -1;
}

void check_assumptions(Model& m) {
  const Digraph g = communication_graph(m, m.start_position);
  const auto allowed = [&](const std::string& name) {
    const auto& allow = m.spec.graph.allow;
    return std::find(allow.begin(), allow.end(), name) != allow.end();
  };

  std::vector<int> formation, containment, roots, leaders;
  for (const AgentParams& a : m.agents) {
    if (a.control == ControlLaw::kFormation) formation.push_back(a.index);
    if (a.control == ControlLaw::kContainment) containment.push_back(a.index);
    if (is_reference_law(a.control)) roots.push_back(a.index);
    if (is_hull_leader(a)) leaders.push_back(a.index);
  }

  // Assumption 2: information from a reference reaches every formation agent, through agents
  // whose messages enter (7)/(15).
  AssumptionCheck tree{"spanning_tree",
                       "Assumption 2: a directed spanning tree rooted at the leader or virtual "
                       "target reaches every formation agent",
                       !formation.empty(),
                       true,
                       false,
                       "",
                       {}};
  {
    const Digraph fg = filter_senders(
        g, m.agents, [](const AgentParams& a) { return a.control != ControlLaw::kContainment; });
    const std::vector<bool> reached = reachable_from(fg, roots);
    std::vector<int> unreached;
    for (int i : formation) {
      if (!reached[static_cast<std::size_t>(i)]) unreached.push_back(i);
    }
    tree.holds = unreached.empty();
    tree.offenders = unreached;
    tree.detail = tree.holds ? std::to_string(formation.size()) +
                                   " formation agents reached from " + join_ids(m.ids, roots)
                             : "no path from a leader or target to " + join_ids(m.ids, unreached);
  }

  // Assumption 4 (as SPEC reads it): every containment follower is reached from a leader.
  AssumptionCheck reach{"leader_reachable",
                        "Assumption 4: every follower receives, directly or through other "
                        "followers, the state of at least one leader",
                        !containment.empty(),
                        true,
                        false,
                        "",
                        {}};
  // Assumption 3: at least two leaders span each follower's hull.
  AssumptionCheck hull{"hull",
                       "Assumption 3: at least two leaders span each follower's hull",
                       !containment.empty(),
                       true,
                       false,
                       "",
                       {}};
  {
    const Digraph cg =
        filter_senders(g, m.agents, [](const AgentParams& a) { return a.role != Role::kTarget; });
    std::vector<int> unreached, thin;
    for (int f : containment) {
      // Leaders upstream of f: BFS over in-neighbours through followers.
      int upstream = 0;
      std::vector<bool> seen(static_cast<std::size_t>(cg.nodes), false);
      std::deque<int> queue{f};
      seen[static_cast<std::size_t>(f)] = true;
      while (!queue.empty()) {
        const int v = queue.front();
        queue.pop_front();
        for (int j : cg.in_neighbours(v)) {
          const auto uj = static_cast<std::size_t>(j);
          if (seen[uj]) continue;
          seen[uj] = true;
          if (is_hull_leader(m.agents[uj])) {
            ++upstream;
          } else {
            queue.push_back(j);
          }
        }
      }
      if (upstream == 0) unreached.push_back(f);
      if (upstream < 2) thin.push_back(f);
    }
    reach.holds = unreached.empty();
    reach.offenders = unreached;
    hull.offenders = thin;
    reach.detail = reach.holds ? std::to_string(containment.size()) + " followers reach a leader"
                               : "no leader reaches " + join_ids(m.ids, unreached);
    hull.holds = thin.empty();
    hull.detail = hull.holds ? "every follower hears two or more leaders"
                             : "fewer than two leaders reach " + join_ids(m.ids, thin);
    (void)leaders;
  }

  for (AssumptionCheck* c : {&tree, &reach, &hull}) {
    c->allowed = allowed(c->name);
    if (!c->applies) c->detail = "no agent it applies to";
    m.assumptions.push_back(*c);
  }
  for (const AssumptionCheck& c : m.assumptions) {
    if (c.applies && !c.holds && !c.allowed) {
      // Point at the first agent that breaks it: that is where a `hears` link is missing.
      SourceLocation where = m.spec.agents[static_cast<std::size_t>(c.offenders.front())].where;
      where.key += ".hears";
      throw ScenarioError(where, c.statement + " fails: " + c.detail +
                                     ". Add `hears` links, or list '" + c.name +
                                     "' in graph.allow if this is intended");
    }
  }
}

}  // namespace

std::vector<Vec3> draw_starts(const ScenarioSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::vector<Vec3> starts;
  starts.reserve(spec.agents.size());
  std::vector<ObstacleGeometry> geometry;
  for (const ObstacleSpec& o : spec.obstacles) geometry.push_back(make_geometry(o));

  const auto fits = [&](std::size_t i, const Vec3& p) {
    const AgentSpec& a = spec.agents[i];
    if (a.role == Role::kTarget) return true;  // a virtual target has no body
    for (std::size_t j = 0; j < i; ++j) {
      const AgentSpec& b = spec.agents[j];
      if (b.role == Role::kTarget) continue;
      if (agent_effective_distance(norm(p - starts[j]), a.radius, b.radius, spec.apf.d_safe) < 0)
        return false;
    }
    for (std::size_t k = 0; k < geometry.size(); ++k) {
      const double s = surface_distance(geometry[k], spec.obstacles[k].center, p).distance;
      if (obstacle_effective_distance(s, a.radius, spec.apf.d_safe) < 0) return false;
    }
    return true;
  };

  for (std::size_t i = 0; i < spec.agents.size(); ++i) {
    const AgentSpec& a = spec.agents[i];
    if (a.start) {
      starts.push_back(*a.start);
      continue;
    }
    const RegionSpec& r = *a.start_region;
    Vec3 p;
    bool ok = false;
    for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
      const double ux = uniform01(rng);
      const double uy = uniform01(rng);
      const double uz = uniform01(rng);
      p = {r.min.x + ux * (r.max.x - r.min.x), r.min.y + uy * (r.max.y - r.min.y),
           r.min.z + uz * (r.max.z - r.min.z)};
      ok = fits(i, p);
    }
    if (!ok) {
      SourceLocation where = a.where;
      where.key += ".start_region";
      throw ScenarioError(where,
                          "no start inside the region keeps clear of the other agents and "
                          "obstacles after 1000 draws; make the region larger");
    }
    starts.push_back(p);
  }
  return starts;
}

Digraph communication_graph(const Model& model, const std::vector<Vec3>& positions) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < model.agent_count; ++i) {
    for (int j : model.fixed_graph.in_neighbours(i)) edges.emplace_back(i, j);
    const double range = model.comm_range[static_cast<std::size_t>(i)];
    if (range <= 0.0) continue;
    for (int j = 0; j < model.agent_count; ++j) {
      if (j != i && norm(positions[static_cast<std::size_t>(j)] -
                         positions[static_cast<std::size_t>(i)]) <= range) {
        edges.emplace_back(i, j);
      }
    }
  }
  return make_digraph(model.agent_count, edges);
}

Model compile(ScenarioSpec spec) {
  Model m;
  m.agent_count = static_cast<int>(spec.agents.size());
  if (m.agent_count == 0) {
    throw ScenarioError({spec.source, 0, 0, "agents"},
                        "the scenario has no agents; add at least one");
  }
  std::map<std::string, int> index;
  for (int i = 0; i < m.agent_count; ++i) {
    const AgentSpec& a = spec.agents[static_cast<std::size_t>(i)];
    if (!index.emplace(a.id, i).second) {
      throw ScenarioError(a.where, "duplicate agent id '" + a.id + "'; ids must be unique");
    }
    m.ids.push_back(a.id);
    m.agents.push_back(make_params(spec, a, i));
    m.comm_range.push_back(a.comm_range);
    m.has_range_links = m.has_range_links || a.comm_range > 0.0;
    switch (a.role) {
      case Role::kTarget:
        ++m.targets;
        break;
      case Role::kLeader:
        ++m.leaders;
        break;
      case Role::kFollower:
        ++m.followers;
        break;
    }
    if (a.role != Role::kTarget) m.physical.push_back(i);
  }

  // Fixed links from `hears`.
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < m.agent_count; ++i) {
    const AgentSpec& a = spec.agents[static_cast<std::size_t>(i)];
    for (const std::string& j : a.hears) {
      const auto it = index.find(j);
      if (it == index.end() || it->second == i) {
        SourceLocation where = a.where;
        where.key += ".hears";
        throw ScenarioError(where, "'" + j + "' is not another agent's id");
      }
      edges.emplace_back(i, it->second);
    }
  }
  m.fixed_graph = make_digraph(m.agent_count, edges);

  // Paths must be within the agent's speed bound (1), or the agent cannot follow them.
  for (const AgentParams& a : m.agents) {
    if (a.control != ControlLaw::kPath) continue;
    const double needed = path_max_speed(a.motion);
    if (needed > a.u_max * (1.0 + 1e-12)) {
      SourceLocation where = spec.agents[static_cast<std::size_t>(a.index)].where;
      where.key += ".motion";
      throw ScenarioError(where, "the motion needs up to " + std::to_string(needed) +
                                     " m/s but u_max is " + std::to_string(a.u_max) +
                                     "; lower the speed or raise u_max");
    }
  }

  m.spec = std::move(spec);
  m.start_position = draw_starts(m.spec);
  for (AgentParams& a : m.agents) a.origin = m.start_position[static_cast<std::size_t>(a.index)];

  for (const ObstacleSpec& o : m.spec.obstacles) {
    m.obstacle_geometry.push_back(make_geometry(o));
    m.obstacle_ids.push_back(o.id);
  }

  check_assumptions(m);

  // Formation references p_k of (2): explicit, else the nearest upstream reference.
  m.reference.assign(static_cast<std::size_t>(m.agent_count), -1);
  const Digraph initial_graph = communication_graph(m, m.start_position);
  for (int i = 0; i < m.agent_count; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (m.agents[ui].control != ControlLaw::kFormation) continue;
    const AgentSpec& a = m.spec.agents[ui];
    if (!a.reference.empty()) {
      const auto it = index.find(a.reference);
      if (it == index.end()) {
        SourceLocation where = a.where;
        where.key += ".reference";
        throw ScenarioError(where, "'" + a.reference + "' is not an agent id");
      }
      m.reference[ui] = it->second;
    } else {
      m.reference[ui] = find_reference(initial_graph, m.agents, i);
    }
  }

  m.steps = static_cast<int>(std::llround(m.spec.duration / m.spec.dt));
  return m;
}

}  // namespace cohort
