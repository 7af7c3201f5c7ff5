#pragma once
// The compiled scenario: validated once, immutable for the run, and everything derived from the
// spec precomputed (per-agent parameters, the fixed graph in CSR, formation references, obstacle
// geometry, the report's assumption checks). Every step takes `const Model&`.

#include <algorithm>
#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

#include "cohort/agent/params.hpp"
#include "cohort/agent/vocabulary.hpp"
#include "cohort/control/law.hpp"
#include "cohort/export.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/graph/digraph.hpp"
#include "cohort/mission/mission_plan.hpp"
#include "cohort/resilience/formation_group.hpp"
#include "cohort/spatial/point_grid.hpp"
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

// A per-agent column whose agents past a prefix all share one value: the generated agents of
// `generate:` (one kind, one set of values for every swarm) or the many agents no fault names
// (and the same for the generated obstacles, which all stand still).
// It holds the prefix's own values and one shared value, so a million generated agents cost
// nothing per agent in it, and reads like a vector of size() values (docs/performance.md, "The
// large end").
template <class T>
class AgentColumn {
 public:
  // size() agents, every one `shared`.
  void assign(std::size_t count, const T& shared) {
    own_.clear();
    shared_ = shared;
    count_ = count;
  }
  // Appends an agent with a value of its own (the prefix grows with it).
  void push_back(const T& value) {
    own_.resize(count_, shared_);
    own_.push_back(value);
    ++count_;
  }
  // size() becomes `count`; the agents added share the shared value, which becomes `shared`.
  // Call it only with no agent past the prefix yet, or with the value they already share.
  void resize(std::size_t count, const T& shared) {
    own_.resize(std::min(own_.size(), count));
    shared_ = shared;
    count_ = count;
  }
  // Agent i's value becomes `value` (i < size()).
  void set(std::size_t i, const T& value) {
    if (i >= own_.size()) own_.resize(i + 1, shared_);
    own_[i] = value;
  }
  const T& operator[](std::size_t i) const { return i < own_.size() ? own_[i] : shared_; }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }

  class const_iterator {
   public:
    const_iterator(const AgentColumn* column, std::size_t i) : column_(column), i_(i) {}
    const T& operator*() const { return (*column_)[i_]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator==(const const_iterator& other) const { return i_ == other.i_; }
    bool operator!=(const const_iterator& other) const { return i_ != other.i_; }

   private:
    const AgentColumn* column_;
    std::size_t i_;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, count_}; }

 private:
  std::vector<T> own_;  // agents [0, own_.size()) with their own values
  T shared_{};          // everyone else's
  std::size_t count_ = 0;
};

// The agents' ids: the listed agents' own, then the generated swarms' made from their place in
// the lattice when asked for ("s12.T", "s12.L3", "s12.F0": swarm, role, index in the role), so a
// million generated agents cost nothing per agent here. Reads like a vector of size() strings;
// operator[] returns the id by value.
class COHORT_API IdColumn {
 public:
  // Appends a listed agent's id (before any generated swarm).
  void push_back(std::string id) {
    own_.push_back(std::move(id));
    ++count_;
  }
  // Appends `swarms` generated swarms of one target, `leaders` leaders and `followers` followers.
  void generate(int swarms, int leaders, int followers) {
    leaders_ = leaders;
    per_swarm_ = 1 + leaders + followers;
    count_ += static_cast<std::size_t>(swarms) * static_cast<std::size_t>(per_swarm_);
  }
  std::string operator[](std::size_t i) const;
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  // Every id, in agent order.
  std::vector<std::string> to_vector() const;
  // The index of `id`, or -1.
  int find(const std::string& id) const;

 private:
  std::vector<std::string> own_;  // the listed agents'
  int leaders_ = 0;               // per generated swarm
  int per_swarm_ = 1;             // agents per generated swarm
  std::size_t count_ = 0;
};

// Move-only: the per-agent records point into the Model's own tables (profiles, motions,
// dynamics), whose buffers a move keeps in place.
struct COHORT_API Model {
  Model() = default;
  Model(Model&&) = default;
  Model& operator=(Model&&) = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  ScenarioSpec spec;  // as loaded (the source of scenario.resolved.yaml); its `agents` are the
                      // listed ones only, the generated ones exist in the arrays below

  int agent_count = 0;
  int listed_count = 0;  // agents [0, listed_count) come from spec.agents, the rest from generate

  // Shared tables the per-agent records point into.
  // [0] the scenario's gains, field and dt with the default body; then one per distinct body
  // (u_max, radius, sensor range, dynamics) and one per registered law's binding.
  std::deque<ControlProfile> profiles;
  std::vector<PathSpec> motions;       // prescribed motions of path agents
  std::deque<LawBinding> laws;         // control kCustom: each such agent's law and parameters
  std::vector<DynamicsSpec> dynamics;  // one per listed agent + one for generated agents
  std::vector<Vec3> goals;             // the listed agents' control goals that are given

  // Hot: everything agent i's decision needs about itself.
  std::vector<AgentParams> agents;  // [agent_count]

  // Cold, per agent: names and set-up values for output and state initialisation.
  IdColumn ids;                         // [agent_count]
  std::vector<std::uint16_t> kind;      // [agent_count] index into kind_names
  std::vector<std::string> kind_names;  // [kinds + 1]; entry 0 is "" (no kind)
  AgentColumn<double> start_heading;    // [agent_count] rad
  AgentColumn<double> goal_tolerance;   // [agent_count] m
  AgentColumn<double> comm_range;       // [agent_count] m; 0 = fixed links only
  bool has_range_links = false;         // some agent hears by range
  Digraph fixed_graph;                  // the `hears` edges: a_ij = 1
  // hears_only_listed edges: a_ij = 1 only within comm range; no nodes (empty offsets) when
  // there is no such edge.
  Digraph gated_graph;
  AgentColumn<int> nearest_leaders;   // [agent_count] comm_nearest_leaders (0 = all in range)
  std::vector<MissionPlan> missions;  // [explorers] the rescue mission's plans
  struct Outage {
    int from = 0, to = 0;
    double start = 0.0, end = 0.0;
  };
  std::vector<Outage> outages;  // network.outages by agent index

  // For agents with control formation: the index of p_k in (2) (their leader or target), else -1.
  std::vector<int> reference;  // [agent_count]
  // Leaders whose state reaches each containment follower over the fixed graph, ascending (the
  // hull of (4)/(12)); valid when !has_range_links (range links change it every step).
  std::vector<int> upstream_offsets;  // [agent_count + 1]
  std::vector<int> upstream_leaders;
  std::vector<int> physical;        // indices of agents that have a body (role != target)
  std::vector<double> body_radius;  // [agent_count] r_i, m; -1 for targets (no body): the one
                                    // value the neighbour loops read per candidate
  int leaders = 0, followers = 0, targets = 0;
  double max_sensor_range = 0.0;  // m, over all agents
  double max_radius = 0.0;        // m, over bodies

  std::vector<ObstacleGeometry> obstacle_geometry;  // [obstacles]
  std::vector<std::string> obstacle_ids;            // [obstacles]
  std::vector<Vec3> obstacle_start;                 // [obstacles] m
  AgentColumn<PathSpec> obstacle_motion;            // [obstacles] (generated ones: static)
  std::vector<double> obstacle_xy_extent;           // [obstacles] m: farthest x-y reach of the
                                                    // shape from its centre (radius, box corner)
  bool obstacles_move = false;
  std::vector<double> obstacle_speed;  // [obstacles] m/s: the most its motion ever asks

  // The safety filter (safety.filter: cbf): how fast each agent can move and whether it shares
  // the condition (6) of its pairs (it runs the filter and senses agents); what its sensor
  // reports of a body to the others' filters.
  std::vector<double> max_speed;             // [agent_count] m/s
  std::vector<std::uint8_t> barrier_shares;  // [agent_count]

  std::vector<AssumptionCheck> assumptions;

  // Formations (a reference and the agents with slots around it), heartbeats and faults.
  std::vector<FormationGroup> groups;  // agents point into it
  int heartbeat_width = 0;             // table width per agent (largest gossiping group), 0 = off
  AgentColumn<double> fault_at;        // [agent_count] s; +inf = never fails
  AgentColumn<FaultMode> fault_mode;   // [agent_count]
  AgentColumn<Vec3> fault_drift;       // [agent_count] m/s

  std::int64_t steps = 0;  // duration / dt, rounded to nearest, in [1, kMaxSteps]

  // Agent i's start, m: given, or drawn from the seed. It is the record's `origin` (where its
  // `motion` starts from), which the record keeps anyway, so it is not stored twice.
  const Vec3& start(int i) const { return agents[static_cast<std::size_t>(i)].origin; }
  std::vector<Vec3> start_positions() const;  // [agent_count] every agent's start, m

  // Where agent i was declared (its list entry, or the generate section).
  SourceLocation where(int i) const;
  std::span<const int> upstream(int follower) const {
    const auto f = static_cast<std::size_t>(follower);
    return {upstream_leaders.data() + upstream_offsets[f],
            upstream_leaders.data() + upstream_offsets[f + 1]};
  }
};

// What one run may need (docs/scenarios.md "Limits"). Checked at load (at the key that asks for
// it) and again by compile, before anything of that size is allocated.
inline constexpr std::int64_t kMaxSteps = 100'000'000;            // duration / dt
inline constexpr std::int64_t kMaxAgents = 10'000'000;            // listed + generated
inline constexpr std::int64_t kMaxDelaySteps = 100'000;           // network.delay / dt
inline constexpr double kMaxRunBytes = 8.0 * 1024 * 1024 * 1024;  // the memory estimate, 8 GiB
// Per agent, for the estimate: bench measures about 600 bytes per agent at 1M (performance.md).
inline constexpr double kBytesPerAgent = 1024.0;

// The size of a run as the spec asks for it, computed in doubles so that no product overflows.
struct RunSize {
  double steps = 0;        // duration / dt (before rounding)
  double agents = 0;       // listed + generated
  double delay_steps = 0;  // network.delay / dt (before rounding)
  double bytes = 0;        // estimated memory: agents, the delay ring, the replay's samples
  double ring_bytes = 0;   // of which the delay ring
};
COHORT_API RunSize estimate_run_size(const ScenarioSpec& spec);

// The first limit `spec` breaks: the YAML key to blame ("duration", "generate.swarms",
// "network.delay", "output.replay_samples", "agents") and a one-line message; key "" = none.
struct SizeProblem {
  std::string key;
  std::string message;
};
COHORT_API SizeProblem check_run_size(const ScenarioSpec& spec);

// Validates the scenario as a whole and builds the Model. Throws ScenarioError (naming the
// offending agent's location) when a formation agent has no reference, a path asks for more than
// u_max, a report assumption fails that the scenario does not allow in graph.allow, the run is
// larger than the limits above, or bodies overlap at t = 0 (an agent's start inside an obstacle,
// two agents' bodies) without `allow_initial_overlap`.
COHORT_API Model compile(ScenarioSpec spec);

// Draws the starts: given ones as they are; start regions uniformly, in agent order, from the
// scenario's seed, redrawing a sample that overlaps an earlier agent (with 2 d_safe) or an
// obstacle (with d_safe). Throws ScenarioError when a region has no room after 1000 draws.
COHORT_API std::vector<Vec3> draw_starts(const ScenarioSpec& spec);

// The graph of the links present when agents are at `positions`: the fixed edges plus, for every
// agent i with comm_range > 0, every agent j within that range (receiver's range). In-neighbours
// ascending.
COHORT_API Digraph communication_graph(const Model& model, const std::vector<Vec3>& positions);

// The same into `out`, reusing its buffers. With range links, `grid` must index `positions`
// (any cell size), or be null for the all-pairs search.
COHORT_API void communication_graph(const Model& model, std::span<const Vec3> positions,
                                    const PointGrid* grid, Digraph& out);

}  // namespace cohort
