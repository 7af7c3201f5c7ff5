#pragma once
// The compiled scenario: validated once, immutable for the run, and everything derived from the
// spec precomputed (per-agent parameters, the fixed graph in CSR, formation references, obstacle
// geometry, the report's assumption checks). Every step takes `const Model&`.

#include <string>
#include <vector>

#include "cohort/agent.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/graph/digraph.hpp"
#include "cohort/spec.hpp"

namespace cohort {

// One of the report's assumptions as checked on the graph at t = 0.
struct AssumptionCheck {
  std::string name;       // spanning_tree | leader_reachable | hull (the `graph.allow` names)
  std::string statement;  // "Assumption 2: ..." in words
  bool applies = false;   // false when the scenario has no agent the assumption is about
  bool holds = true;
  bool allowed = false;        // the scenario lists it in graph.allow
  std::string detail;          // which agents break it, or what was found
  std::vector<int> offenders;  // the agents that break it
};

struct Model {
  ScenarioSpec spec;  // as loaded (the source of scenario.resolved.yaml)

  int agent_count = 0;
  std::vector<AgentParams> agents;   // [agent_count], everything agent i's decision needs
  std::vector<std::string> ids;      // [agent_count] cold: names for output
  std::vector<Vec3> start_position;  // [agent_count] m: as given, or drawn from start_region
  std::vector<double> comm_range;    // [agent_count] m; 0 = fixed links only
  bool has_range_links = false;      // some agent hears by range
  Digraph fixed_graph;               // the `hears` edges: a_ij = 1

  // For agents with control formation: the index of p_k in (2) (their leader or target), else -1.
  std::vector<int> reference;  // [agent_count]
  std::vector<int> physical;   // indices of agents that have a body (role != target)
  int leaders = 0, followers = 0, targets = 0;

  std::vector<ObstacleGeometry> obstacle_geometry;  // [obstacles]
  std::vector<std::string> obstacle_ids;            // [obstacles]

  std::vector<AssumptionCheck> assumptions;

  int steps = 0;  // duration / dt, rounded to nearest
};

// Validates the scenario as a whole and builds the Model. Throws ScenarioError (naming the
// offending agent's location) when a formation agent has no reference, a path asks for more than
// u_max, or a report assumption fails that the scenario does not allow in graph.allow.
Model compile(ScenarioSpec spec);

// The graph of the links present when agents are at `positions`: the fixed edges plus, for every
// agent i with comm_range > 0, every agent j within that range (receiver's range).
// Draws the starts: given ones as they are; start regions uniformly, in agent order, from the
// scenario's seed, redrawing a sample that overlaps an earlier agent (with 2 d_safe) or an
// obstacle (with d_safe). Throws ScenarioError when a region has no room after 1000 draws.
std::vector<Vec3> draw_starts(const ScenarioSpec& spec);

Digraph communication_graph(const Model& model, const std::vector<Vec3>& positions);

}  // namespace cohort
