#pragma once
// The report's objectives (§2.3) measured on the true state: formation error (2), containment
// error (4)/(12) as the distance to the leaders' hull, and the safety margins (5)-(6). The step
// measures them in Simulation::measure(); the functions here serve the summary and tests.

#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/graph/digraph.hpp"
#include "cohort/state.hpp"

namespace cohort {

struct Model;

// One row of metrics.csv, measured at time t.
struct StepMetrics {
  double t = 0.0;
  double formation_error = 0.0;    // sqrt(sum_i |p_i - p_ref(i) - h_i|^2) over formation slots, m
  double containment_error = 0.0;  // sqrt(sum_f hull_distance_f^2) over linked followers, m
  std::optional<double> min_obstacle_margin;  // (5) min over agents and obstacles, m
  std::optional<double> min_agent_margin;     // (6) min over agent pairs, m
  double xi_norm = 0.0;    // sqrt(sum |xi_i|^2), the distributed error (7)/(15), m
  double zeta_norm = 0.0;  // sqrt(sum |zeta_i|^2), (13)/(16), m
  int followers_inside = 0;
  int apf_clamped = 0;    // APF terms at d <= d_min this step (singular cases, SPEC)
  double scale = 1.0;     // smallest scaling factor (10)-(11) in use by a formation member
  int filter_active = 0;  // agents whose command the safety filter changed this step
};

// Containment of one follower at one moment.
struct FollowerContainment {
  int index = 0;
  bool linked = false;             // some leader reaches it through the current links
  bool inside = false;             // hull_distance <= kInsideTolerance
  double hull_distance = 0.0;      // m, 0 inside
  double centroid_distance = 0.0;  // m, to the mean of its leaders (the equilibrium of (14) when
                                   // it hears only leaders, report Sim 2)
  std::vector<int> leaders;        // leaders upstream of it, ascending
};

inline constexpr double kInsideTolerance = 1e-6;  // m

// Pairs that ever broke (5)/(6), and pairs whose bodies ever overlapped. Each list is sorted and
// holds every pair once (a set kept flat: a new pair enters without the heap while the capacity
// the simulation reserved lasts, where a node-based set would allocate for it).
struct SafetyRecord {
  std::vector<std::pair<int, int>> obstacle_violations;  // (agent, obstacle)
  std::vector<std::pair<int, int>> agent_violations;     // (i, j), i < j
  std::vector<std::pair<int, int>> collisions;           // agent pairs and (agent, -1 - obstacle)
  std::optional<double> min_obstacle_margin;
  std::optional<double> min_agent_margin;
};

// The leaders whose state reaches `follower` over `graph` through other followers (targets do
// not count, (16)), ascending, into `out`; `queue` is scratch. Small graphs: cost grows with the
// square of what it visits.
COHORT_API void leaders_reaching(const Model& model, const Digraph& graph, int follower,
                                 std::vector<int>& out, std::vector<int>& queue);

// (4)/(12): the positions of the leaders whose state reaches `follower` over `graph`, into
// `hull`; their indices end up in `leaders` (`queue` is scratch). With fixed links the Model's
// precomputed upstream lists, with range links a search of `graph`.
COHORT_API void containment_hull(const Model& model, const State& state, const Digraph& graph,
                                 int follower, std::vector<Vec3>& hull, std::vector<int>& leaders,
                                 std::vector<int>& queue);

// (2): the agent whose position agent i's slot is measured from, given the memories decided at
// this step: its reference, or in a formation group the leader acting in its own view; -1 when
// it holds no slot (failed, itself the acting leader, not in a formation).
COHORT_API int slot_reference(const Model& model, const State& state,
                              std::span<const AgentMemory> memory, int i);

// Containment of every follower with control containment, over the links `graph`.
COHORT_API std::vector<FollowerContainment> measure_containment(const Model& model,
                                                                const State& state,
                                                                const Digraph& graph);

}  // namespace cohort
