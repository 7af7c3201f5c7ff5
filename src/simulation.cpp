#include "cohort/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "cohort/avoidance/apf.hpp"
#include "cohort/control/path.hpp"
#include "cohort/dynamics/dynamics.hpp"
#include "cohort/geometry/hull.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/network/simulated_network.hpp"
#include "cohort/resilience/corridor.hpp"

namespace cohort {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t ticks_now() { return Clock::now().time_since_epoch().count(); }

using Pairs = std::vector<std::pair<int, int>>;

// (6) for the pair (i, j > i) whose squared distance is d2, if it is near enough to lower the
// minimum margin or break (6): only then the square root. Says whether it was near enough. Inline
// at both sites on purpose: as a call it went out of line in the grid's loop and the large end
// lost 2.6% (docs/performance.md, "Third round").
[[gnu::always_inline]] inline bool tally_agent_pair(double& min_agent, Pairs& violations,
                                                    Pairs& collisions, int i, int j, double d2,
                                                    double r_i, double r_j, double d_safe) {
  const double reach = std::max(min_agent, 0.0) + r_i + r_j + 2.0 * d_safe;
  if (!(d2 < reach * reach)) return false;
  const double dist = std::sqrt(d2);
  const double margin = agent_effective_distance(dist, r_i, r_j, d_safe);
  min_agent = std::min(min_agent, margin);
  if (margin < 0.0) violations.emplace_back(i, j);
  if (dist < r_i + r_j) collisions.emplace_back(i, j);
  return true;
}

// Agents per block of measure(): partial sums are per block and added in block order, so the
// totals do not depend on how many threads there are.
constexpr int kChunk = 2048;

// Below this many agents a step is too short to share: the threads would mostly wait.
constexpr int kParallelAgents = 4096;

// Up to this many agents and obstacles, NeighbourSearch::kAuto visits all pairs: for the
// 17-agent rescue mission that costs less than the two grid rebuilds, their queries and the ring
// searches for the exact minimum margins (docs/performance.md).
constexpr int kAllPairsAgents = 32;
constexpr std::size_t kAllPairsObstacles = 32;

// Up to this many agents, decide_all() builds every agent's message once a step and communicate()
// copies it into each inbox, instead of building it again for every receiver.
constexpr int kOutboxAgents = 64;

// Up to this many agents a step takes a few microseconds, and reading the clock at each of its
// five phase boundaries (some 40 ns a read under kvm-clock) would be several percent of it: the
// phase profile times one step in kProfileEvery and counts it kProfileEvery times.
constexpr int kProfileSampledAgents = 64;
constexpr int kProfileEvery = 8;

// Safety pairs (violations, collisions) a thread's tally holds in a step before it grows (once
// per doubling).
constexpr std::size_t kSafetyPairs = 1024;

const DynamicsSpec& single_integrator() {
  static const DynamicsSpec kSingle{};
  return kSingle;
}

}  // namespace

// Aligned to a cache line: threads write their own entries, never a neighbour's line.
struct alignas(64) Simulation::Scratch {
  SafetyTally tally;
  std::vector<Message> inbox;
  std::vector<SensedObstacle> obstacles;
  std::vector<SensedAgent> agents;
  std::vector<int> candidates;
  std::vector<std::uint64_t> hits;  // sense_agents' slots within reach (grown, never shrunk)
  std::vector<int> queue;
  std::vector<Vec3> hull;
  AgentMemory memory;  // the deciding agent's memory at t
};

struct alignas(64) Simulation::ChunkTotals {
  double formation_sq = 0, xi_sq = 0, zeta_sq = 0, containment_sq = 0;
  double min_scale = 1.0;
  int followers_inside = 0, apf_clamped = 0;
  int filter_active = 0;
  int relaxed = 0;      // commands that fall short of their conditions by the least
  int infeasible = -1;  // the lowest agent the safety filter found no command for
};

Simulation::Simulation(const Model& model, SimulationOptions options)
    : model_(model), options_(options), state_(initial_state(model)) {
  threads_ = options.threads > 0 ? options.threads : omp_get_num_procs();
  parallel_ = threads_ > 1 && model.agent_count >= kParallelAgents;
  brute_ = options.search == NeighbourSearch::kBrute ||
           (options.search == NeighbourSearch::kAuto && model.agent_count <= kAllPairsAgents &&
            model.obstacle_geometry.size() <= kAllPairsObstacles);
  const auto n = static_cast<std::size_t>(model.agent_count);
  decisions_.resize(n);
  bad_state_.assign(n, 0);
  heartbeat_next_ = state_.heartbeat;
  published_.resize(n);
  if (model.agent_count <= kOutboxAgents) outbox_.resize(n);
  if (model.agent_count <= kProfileSampledAgents) profile_every_ = kProfileEvery;
  if (brute_ && model.agent_count <= kAllPairsAgents) bodies_.resize(3 * model.physical.size());
  for (std::size_t i = 0; i < n; ++i) publish_memory(i);
  network_ = SimulatedNetwork(model);
  if (network_.enabled()) network_.record(state_);
  async_ = Asynchrony(model);
  if (async_.enabled())
    held_ = CommandHold<Commitment>(model.agent_count, async_.max_delay_steps());
  scratch_.resize(static_cast<std::size_t>(threads_));
  // Capacities up front, so the step does not grow them later on: what a sensor or an inbox can
  // hold, capped for large scenarios (a crowd denser than the cap grows its buffer once).
  std::size_t max_in = 0;
  for (int i = 0; i < model.agent_count; ++i) {
    max_in = std::max(max_in, model.fixed_graph.in_neighbours(i).size());
  }
  const std::size_t cap = 1024;
  const std::size_t bodies = std::min(model.physical.size(), cap);
  const std::size_t obstacles = std::min(model.obstacle_geometry.size(), cap);
  for (Scratch& s : scratch_) {
    s.inbox.resize(model.has_range_links ? std::min(n, cap) : max_in);
    s.agents.reserve(bodies);
    s.obstacles.reserve(obstacles);
    s.candidates.reserve(std::max(obstacles, bodies));
    s.hits.resize(std::min(n, cap));
    s.queue.reserve(std::min(n, cap));
    s.hull.reserve(std::min(n, cap));
    s.tally.agent_violations.reserve(kSafetyPairs);
    s.tally.obstacle_violations.reserve(kSafetyPairs);
    s.tally.collisions.reserve(kSafetyPairs);
  }
  record_.reserve(model);
  chunks_.resize((n + kChunk - 1) / kChunk);
  // One cell covers the widest query: a sensor range, or a pair that can break (6).
  cell_ = std::max(
      {model.max_sensor_range, 2.0 * model.max_radius + 2.0 * model.spec.apf.d_safe, 1e-3});
  obstacle_grid_.build(model.obstacle_geometry, state_.obstacle_center, cell_, cell_);
  mark_ = ticks_now();
  decide_and_measure();  // the decisions at t = 0, which the first step() applies
  stop_if_infeasible();
}

Simulation::~Simulation() = default;

const Digraph& Simulation::links() const {
  return model_.has_range_links ? range_links_ : model_.fixed_graph;
}

Observation Simulation::observe_agent(int i, std::vector<Message>& inbox,
                                      std::vector<SensedObstacle>& obstacles,
                                      std::vector<SensedAgent>& agents) const {
  std::vector<int> candidates;
  std::vector<std::uint64_t> hits;
  return observe_into(i, inbox, obstacles, agents, candidates, hits, nullptr);
}

void Simulation::sense_obstacles(int i, std::vector<SensedObstacle>& obstacles,
                                 std::vector<int>& candidates, SafetyTally* safety) const {
  // The signed surface distance and normal of the obstacles within range; with a tally, the (5)
  // margins of those near enough to matter.
  const Model& m = model_;
  const auto ui = static_cast<std::size_t>(i);
  const AgentParams& a = m.agents[ui];
  const Vec3& p = state_.position[ui];
  const double range = a.sensor_range();
  const double d_safe = m.spec.apf.d_safe;
  obstacles.clear();
  if ((!a.senses_obstacles && safety == nullptr) || m.obstacle_geometry.empty()) return;
  // Beyond this, an obstacle is neither sensed nor near enough to set the tally's minimum. The
  // all-pairs search has no cell: it skips an obstacle that is out of sensor range and can
  // neither lower the minimum so far nor break (5) (so the minimum stays exact).
  const double sensed = a.senses_obstacles ? range : -1.0;
  const auto reach = [&] {
    if (safety == nullptr) return sensed;
    return std::max(sensed, std::max(safety->min_obstacle, 0.0) + a.radius() + d_safe);
  };
  // Obstacle q once it has passed the bound test: its surface distance, the sensor's reading and
  // the tally's margins.
  const auto near = [&](int q) {
    const auto uq = static_cast<std::size_t>(q);
    const SurfacePoint s = surface_distance(m.obstacle_geometry[uq], state_.obstacle_center[uq], p);
    if (a.senses_obstacles && s.distance <= range)
      obstacles.push_back({q, s.distance, s.normal, m.obstacle_speed[uq]});
    if (safety != nullptr) {
      const double margin = obstacle_effective_distance(s.distance, a.radius(), d_safe);  // (5)
      safety->min_obstacle = std::min(safety->min_obstacle, margin);
      if (margin < 0.0) safety->obstacle_violations.emplace_back(i, q);
      if (s.distance < a.radius()) safety->collisions.emplace_back(i, -1 - q);
    }
  };
  if (brute_) {
    // A cheap lower bound first: the x-y distance to the centre less the shape's x-y extent.
    // The reach is worked out again only after an obstacle that may have lowered the minimum.
    double r = reach();
    const Vec3* centres = state_.obstacle_center.data();
    const double* extents = m.obstacle_xy_extent.data();
    const int count = static_cast<int>(m.obstacle_geometry.size());
    for (int q = 0; q < count; ++q) {
      const auto uq = static_cast<std::size_t>(q);
      const double dx = p.x - centres[uq].x, dy = p.y - centres[uq].y, bound = r + extents[uq];
      if (dx * dx + dy * dy > bound * bound) continue;
      near(q);
      r = reach();
    }
    return;
  }
  const auto visit = [&](int q) {
    const auto uq = static_cast<std::size_t>(q);
    const Vec3& c = state_.obstacle_center[uq];
    // The same bound test as above; the grid's reach is one cell.
    const double dx = p.x - c.x, dy = p.y - c.y, bound = cell_ + m.obstacle_xy_extent[uq];
    if (dx * dx + dy * dy > bound * bound) return;
    near(q);
  };
  if (obstacle_grid_.sorted()) {
    // The grid's reach (one cell) covers the sensor range and the tally's horizon.
    obstacle_grid_.for_each_candidate(p, visit);
  } else {
    candidates.clear();
    obstacle_grid_.for_each_candidate(p, [&](int q) { candidates.push_back(q); });
    std::sort(candidates.begin(), candidates.end());
    for (int q : candidates) visit(q);
  }
}

void Simulation::sense_agents(int i, std::vector<SensedAgent>& agents,
                              std::vector<std::uint64_t>& hits, SafetyTally* safety) const {
  // Other agents with a body within range, in ascending index; with a tally, the (6) margins of
  // each pair (i, j > i) near enough to matter.
  const Model& m = model_;
  const auto ui = static_cast<std::size_t>(i);
  const AgentParams& a = m.agents[ui];
  const Vec3& p = state_.position[ui];
  const double range = a.sensor_range();
  const double r2 = range * range;
  const double d_safe = m.spec.apf.d_safe;
  agents.clear();
  if (!a.senses_agents && safety == nullptr) return;
  const auto visit = [&](int j, const Vec3& q, double d2) {
    const auto uj = static_cast<std::size_t>(j);
    const double r_j = m.body_radius[uj];
    if (j == i || r_j < 0.0) return;
    if (a.senses_agents && d2 <= r2)
      agents.push_back({j, q, r_j, m.max_speed[uj], m.barrier_shares[uj] != 0});
    if (safety != nullptr && j > i) {  // each pair once, (6)
      tally_agent_pair(safety->min_agent, safety->agent_violations, safety->collisions, i, j, d2,
                       a.radius(), r_j, d_safe);
    }
  };
  if (brute_) {
    // A bound first, inline: beyond the sensor range and beyond the widest reach of (6) (the
    // largest body, the same sums in the same order as visit's, so it is never below it) a body
    // is neither sensed nor near enough to lower the minimum or break (6). Pairs (i, j <= i) are
    // not tallied here, so for them only the sensor range counts. The reach is worked out again
    // only after a pair that may have lowered the minimum.
    const double sensed2 = a.senses_agents ? r2 : -1.0;
    const auto widest = [&] {
      if (safety == nullptr) return sensed2;
      const double reach =
          std::max(safety->min_agent, 0.0) + a.radius() + m.max_radius + 2.0 * d_safe;
      return std::max(sensed2, reach * reach);
    };
    double later2 = widest();
    const Vec3* positions = state_.position.data();
    const int* bodies = m.physical.data();
    const std::size_t count = m.physical.size();
    // The squared distances first: in a small scene over index()'s three streams (no branch, so
    // the compiler does them two at a time), else in the loop from the positions.
    std::array<double, kAllPairsAgents> streamed;
    if (bodies_ready_) {
      const double* xs = bodies_.data();
      const double* ys = xs + count;
      const double* zs = ys + count;
      for (std::size_t k = 0; k < count; ++k) {
        const double dx = xs[k] - p.x, dy = ys[k] - p.y, dz = zs[k] - p.z;
        streamed[k] = dx * dx + dy * dy + dz * dz;
      }
    }
    // What visit does, written out: as a call it cost more than the test itself (and a second
    // call of visit would take it out of line for the grid's loop too); the (6) tally is the one
    // inline helper both share. One loop for each source of the distances, so the small scene's
    // has no branch on it.
    const auto scan = [&](auto from_streams) {
      for (std::size_t k = 0; k < count; ++k) {
        const int j = bodies[k];
        const auto uj = static_cast<std::size_t>(j);
        double dd = 0.0;
        if constexpr (decltype(from_streams)::value) {
          dd = streamed[k];
        } else {
          dd = norm_squared(positions[uj] - p);
        }
        if (dd > (j > i ? later2 : sensed2) || j == i) continue;
        const double r_j = m.body_radius[uj];
        if (r_j < 0.0) continue;
        if (a.senses_agents && dd <= r2)
          agents.push_back({j, positions[uj], r_j, m.max_speed[uj], m.barrier_shares[uj] != 0});
        if (safety != nullptr && j > i &&  // each pair once, (6)
            tally_agent_pair(safety->min_agent, safety->agent_violations, safety->collisions, i, j,
                             dd, a.radius(), r_j, d_safe)) {
          later2 = widest();
        }
      }
    };
    if (bodies_ready_) {
      scan(std::true_type{});
    } else {
      scan(std::false_type{});
    }
    return;
  }
  // First the distance test over each run of the grid's slots (three coordinate streams, no
  // branch: every slot is written and only those within reach are kept), then the hits in
  // ascending agent index (each packed as index << 32 | slot, so sorting the integers sorts
  // them), which is the order decide sees its neighbours in.
  const double reach = safety != nullptr ? std::max(range, cell_) : range;
  const double reach2 = reach * reach;
  const double* xs = agent_grid_.xs();
  const double* ys = agent_grid_.ys();
  const double* zs = agent_grid_.zs();
  const std::uint32_t* items = agent_grid_.items();
  std::size_t found = 0;
  agent_grid_.for_each_run(p, reach, [&](std::uint32_t begin, std::uint32_t end) {
    if (hits.size() < found + (end - begin)) hits.resize(2 * (found + (end - begin)));
    std::uint64_t* out = hits.data();
    for (std::uint32_t s = begin; s < end; ++s) {
      const double dx = xs[s] - p.x, dy = ys[s] - p.y, dz = zs[s] - p.z;
      out[found] = (std::uint64_t{items[s]} << 32) | s;
      found += dx * dx + dy * dy + dz * dz <= reach2 ? 1 : 0;
    }
  });
  std::uint64_t* sorted = hits.data();
  for (std::size_t k = 1; k < found; ++k) {  // insertion sort: a handful, nearly in order
    const std::uint64_t x = sorted[k];
    std::size_t j = k;
    for (; j > 0 && sorted[j - 1] > x; --j) sorted[j] = sorted[j - 1];
    sorted[j] = x;
  }
  for (std::size_t k = 0; k < found; ++k) {
    const auto s = static_cast<std::uint32_t>(sorted[k]);
    const Vec3 q{xs[s], ys[s], zs[s]};
    visit(static_cast<int>(sorted[k] >> 32), q, norm_squared(q - p));
  }
}

std::size_t Simulation::communicate(int i, std::vector<Message>& inbox) const {
  // The state each in-neighbour published at t, or what the simulated network delivered. The
  // buffer only grows: every field is written, so no element needs initialising first.
  const std::span<const int> senders = links().in_neighbours(i);
  if (inbox.size() < senders.size()) inbox.resize(senders.size());
  if (network_.enabled()) return network_.receive(i, senders, state_, inbox);
  std::size_t received = 0;
  if (outbox_ready_) {  // the messages of this t, built once (decide_all)
    for (int j : senders) {
      const auto uj = static_cast<std::size_t>(j);
      if (state_.failed[uj] != 0) continue;  // a failed agent is silent
      inbox[received++] = outbox_[uj];
    }
    return received;
  }
  for (int j : senders) {
    if (state_.failed[static_cast<std::size_t>(j)] != 0) continue;  // a failed agent is silent
    // Agent j's message from the State and its published memory, in place (make_message, the
    // one a DDS agent publishes through too).
    const auto uj = static_cast<std::size_t>(j);
    make_message(model_.agents[uj], published_[uj], state_.position[uj], state_.velocity[uj],
                 state_.t, heartbeat_table(model_, std::span<const double>(state_.heartbeat), j),
                 inbox[received++]);
  }
  return received;
}

CorridorReading Simulation::sense_corridor(int i, std::span<const SensedObstacle> obstacles) const {
  // The look-ahead sensor of a formation's acting leader when scaling is on (10)-(11).
  const Model& m = model_;
  const auto ui = static_cast<std::size_t>(i);
  const AgentParams& a = m.agents[ui];
  const AgentMemory& memory = state_.memory[ui];
  if (a.group == nullptr || !a.group->scaling->enabled || !a.senses_obstacles ||
      memory.leader != a.member) {
    return {};
  }
  const Vec3& velocity = state_.velocity[ui];
  const double speed = std::hypot(velocity.x, velocity.y);
  const double heading = speed > 1e-3 ? std::atan2(velocity.y, velocity.x) : memory.scale_heading;
  std::array<ObstacleView, 64> views;
  std::size_t count = 0;
  for (const SensedObstacle& o : obstacles) {
    if (count == views.size()) break;
    const auto uq = static_cast<std::size_t>(o.obstacle);
    views[count++] = {&m.obstacle_geometry[uq], state_.obstacle_center[uq]};
  }
  const ScalingSpec& sc = *a.group->scaling;
  // From behind the formation's last slot to `look_ahead` in front: the factor holds until the
  // whole formation is through, not only its leader.
  const Vec3 along{std::cos(heading), std::sin(heading), 0.0};
  const double behind = a.group->radius;
  return measure_corridor(state_.position[ui] - along * behind, along, sc.look_ahead + behind,
                          a.sensor_range(), sc.stations, std::span(views.data(), count));
}

Observation Simulation::observe_into(int i, std::vector<Message>& inbox,
                                     std::vector<SensedObstacle>& obstacles,
                                     std::vector<SensedAgent>& agents, std::vector<int>& candidates,
                                     std::vector<std::uint64_t>& hits, SafetyTally* tally) const {
  const auto ui = static_cast<std::size_t>(i);
  // The same neighbour query also tallies (5)-(6) for the metrics, when asked to: one pass over
  // the neighbourhood serves the agent's sensor and the safety measurement.
  SafetyTally* const safety = model_.agents[ui].role != Role::kTarget ? tally : nullptr;
  sense_obstacles(i, obstacles, candidates, safety);
  sense_agents(i, agents, hits, safety);
  const std::size_t received = communicate(i, inbox);

  Observation obs;
  obs.t = state_.t;
  obs.position = state_.position[ui];
  obs.velocity = state_.velocity[ui];
  obs.inbox = std::span<const Message>(inbox.data(), received);
  obs.corridor = sense_corridor(i, obstacles);
  obs.heartbeats = heartbeat_table(model_, std::span<const double>(state_.heartbeat), i);
  obs.obstacles = obstacles;
  obs.agents = agents;
  return obs;
}

void Simulation::decide_and_measure() {
  index();
  decide_all();
  if (options_.external_decisions) return;  // commit_supplied() measures
  measure();
  lap(profile_.measure);
}

void Simulation::lap(double& phase) {
  // The phase that ends now began at the last boundary: one clock read per boundary, none on a
  // step the profile does not time.
  if (lap_weight_ == 0.0) return;
  const std::int64_t now = ticks_now();
  phase += lap_weight_ * std::chrono::duration<double>(Clock::duration(now - mark_)).count();
  mark_ = now;
}

void Simulation::index() {
  // The grids the neighbour queries read, and the range links.
  const Model& m = model_;
  if (!brute_) {
    agent_grid_.build(state_.position, cell_, parallel_ ? threads_ : 1);
    if (m.obstacles_move) {
      obstacle_grid_.build(m.obstacle_geometry, state_.obstacle_center, cell_, cell_);
    }
  }
  if (!bodies_.empty()) {
    // A small scene's body positions as three streams for sense_agents.
    const std::size_t count = m.physical.size();
    for (std::size_t k = 0; k < count; ++k) {
      const Vec3& q = state_.position[static_cast<std::size_t>(m.physical[k])];
      bodies_[k] = q.x;
      bodies_[count + k] = q.y;
      bodies_[2 * count + k] = q.z;
    }
    bodies_ready_ = true;
  }
  if (m.has_range_links) {
    communication_graph(m, state_.position, brute_ ? nullptr : &agent_grid_, range_links_);
  }
  lap(profile_.index);
}

void Simulation::decide_all() {
  // Sense, communicate and decide, agent by agent from the snapshot at t.
  const Model& m = model_;
  const int n = m.agent_count;
  for (Scratch& s : scratch_) s.tally.clear();
  if (!outbox_.empty() && !network_.enabled()) {
    // Every agent's message at t, as communicate() would build it for each receiver.
    for (std::size_t j = 0; j < outbox_.size(); ++j) {
      make_message(
          m.agents[j], published_[j], state_.position[j], state_.velocity[j], state_.t,
          heartbeat_table(m, std::span<const double>(state_.heartbeat), static_cast<int>(j)),
          outbox_[j]);
    }
    outbox_ready_ = true;
  }
  const auto decide_agent = [&](int i, Scratch& s) {
    const auto ui = static_cast<std::size_t>(i);
    if (state_.failed[ui] != 0) {
      // A failed agent decides nothing; what it does is its fault's (act).
      decisions_[ui] = {Vec3{}, 0.0, 0.0, 0, FilterOutcome::kUnchanged};
      return;  // its memory stays as it was
    }
    // What the simulated network lets through to i this step (only i's entries change).
    if (network_.enabled()) network_.deliver(i, links().in_neighbours(i), state_);
    const Observation obs =
        observe_into(i, s.inbox, s.obstacles, s.agents, s.candidates, s.hits, &s.tally);
    if (options_.external_decisions) return;  // supply() brings the decision
    const auto decide = [&]() -> Commitment {
      // The next memory is written in place over the one at t, which decide reads from a copy
      // (the others hear the published snapshot, not this): it already holds what decide_into
      // would copy into it first.
      s.memory = state_.memory[ui];
      const Command d = decide_onto(m.agents[ui], s.memory, obs, state_.memory[ui],
                                    heartbeat_table(m, std::span<double>(heartbeat_next_), i));
      return {d.u, norm_squared(d.xi), norm_squared(d.zeta), d.apf_clamped, d.filter};
    };
    if (!async_.enabled()) {
      decisions_[ui] = decide();
      return;
    }
    // Free-running (network/asynchrony.hpp): i decides only at its own ticks, and what acts now
    // is the newest command whose delay has passed; between ticks its memory (in place) and its
    // heartbeat table hold.
    std::int64_t tick = 0;
    if (async_.ticks(i, state_.step, &tick)) {
      held_.push(i, state_.step, state_.step + async_.latency(i, tick), decide());
    } else {
      const auto table = heartbeat_table(m, std::span<const double>(state_.heartbeat), i);
      std::copy(table.begin(), table.end(),
                heartbeat_table(m, std::span<double>(heartbeat_next_), i).begin());
    }
    decisions_[ui] = held_.acting(i, state_.step);
  };
  // A parallel region costs microseconds to open even with `if (false)` (libgomp builds a team
  // and allocates it): a small step runs the plain loop instead.
  if (parallel_) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < n; ++i) {
      decide_agent(i, scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
    }
  } else {
    for (int i = 0; i < n; ++i) decide_agent(i, scratch_.front());
  }
  lap(profile_.decide);
}

void Simulation::measure_block(int c, Scratch& s) {
  // One block of kChunk agents: its partial sums, in agent order.
  const Model& m = model_;
  ChunkTotals& t = chunks_[static_cast<std::size_t>(c)];
  t.formation_sq = t.xi_sq = t.zeta_sq = t.containment_sq = 0.0;
  t.min_scale = 1.0;
  t.followers_inside = t.apf_clamped = t.filter_active = t.relaxed = 0;
  t.infeasible = -1;
  const int end = std::min(m.agent_count, (c + 1) * kChunk);
  for (int i = c * kChunk; i < end; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const AgentParams& a = m.agents[ui];
    const Vec3& p = state_.position[ui];
    const Commitment& d = decisions_[ui];
    t.xi_sq += d.xi_sq;
    t.zeta_sq += d.zeta_sq;
    t.apf_clamped += d.apf_clamped;
    t.filter_active +=
        d.filter == FilterOutcome::kProjected || d.filter == FilterOutcome::kRelaxed ? 1 : 0;
    t.relaxed += d.filter == FilterOutcome::kRelaxed ? 1 : 0;
    if (d.filter == FilterOutcome::kInfeasible && t.infeasible < 0) t.infeasible = i;

    // (2): formation error against the reference each slot is defined from: the acting
    // leader in this agent's view and the offset it holds now (reconfigured, scaled). Failed
    // agents and elected leaders hold no slot.
    const int ref = slot_reference(m, state_, memory_next_, i);
    if (ref >= 0) {
      t.formation_sq += norm_squared(p - state_.position[static_cast<std::size_t>(ref)] -
                                     memory_next_[ui].offset);
    }
    if (a.group != nullptr && state_.failed[ui] == 0)
      t.min_scale = std::min(t.min_scale, memory_next_[ui].scale);

    // (4)/(12): distance to the hull of the leaders that reach the follower.
    if (a.control == ControlLaw::kContainment) {
      containment_hull(m, state_, links(), i, s.hull, s.candidates, s.queue);
      if (!s.hull.empty()) {
        const double h = distance_to_hull(p, s.hull);
        t.containment_sq += h * h;
        t.followers_inside += h <= kInsideTolerance ? 1 : 0;
      }
    }
  }
}

StepMetrics Simulation::sum_blocks() {
  // The blocks added up in block order, so the sums do not depend on the thread count.
  StepMetrics row;
  row.t = state_.t;
  double formation_sq = 0, xi_sq = 0, zeta_sq = 0, containment_sq = 0;
  for (const ChunkTotals& t : chunks_) {
    formation_sq += t.formation_sq;
    xi_sq += t.xi_sq;
    zeta_sq += t.zeta_sq;
    containment_sq += t.containment_sq;
    row.followers_inside += t.followers_inside;
    row.scale = std::min(row.scale, t.min_scale);
    row.apf_clamped += t.apf_clamped;
    row.filter_active += t.filter_active;
    record_.filter_relaxed += t.relaxed;
    if (t.infeasible >= 0) record_.note_infeasible(t.infeasible, state_.t);
  }
  row.formation_error = std::sqrt(formation_sq);
  row.xi_norm = std::sqrt(xi_sq);
  row.zeta_norm = std::sqrt(zeta_sq);
  row.containment_error = std::sqrt(containment_sq);
  return row;
}

void Simulation::measure_margins(StepMetrics& row) {
  // The safety tallies of the decide pass: a minimum and sets, so thread order cannot matter.
  const Model& m = model_;
  const double d_safe = m.spec.apf.d_safe;
  double min_agent = std::numeric_limits<double>::infinity();
  double min_obstacle = min_agent;
  for (Scratch& sc : scratch_) {
    SafetyTally& t = sc.tally;
    min_agent = std::min(min_agent, t.min_agent);
    min_obstacle = std::min(min_obstacle, t.min_obstacle);
    record_.add_safety_pairs(t.obstacle_violations, t.agent_violations, t.collisions);
  }
  // The minima over all pairs. A pair outside one cell of each other has a margin above
  // cell - (r_i + r_j + 2 d_safe); when nothing closer was found, search wider.
  if (m.physical.size() >= 2) {
    const double horizon = cell_ - 2.0 * m.max_radius - 2.0 * d_safe;
    if (brute_ || min_agent <= horizon) {
      row.min_agent_margin = min_agent;
    } else {
      row.min_agent_margin = exact_min_agent_margin(min_agent);
    }
  }
  if (!m.obstacle_geometry.empty() && !m.physical.empty()) {
    // Obstacles whose box is farther than a cell from a body are farther than a cell from it.
    const double horizon = cell_ - m.max_radius - d_safe;
    row.min_obstacle_margin =
        brute_ || min_obstacle <= horizon ? min_obstacle : exact_min_obstacle_margin(min_obstacle);
  }
}

void Simulation::measure() {
  // The objectives on the true state at t, per block of agents in parallel, then the margins and
  // the run's record.
  const int chunk_count = static_cast<int>(chunks_.size());
  if (parallel_) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int c = 0; c < chunk_count; ++c) {
      measure_block(c, scratch_[static_cast<std::size_t>(omp_get_thread_num())]);
    }
  } else {
    for (int c = 0; c < chunk_count; ++c) measure_block(c, scratch_.front());
  }
  StepMetrics row = sum_blocks();
  measure_margins(row);
  metrics_ = row;
  const Model& m = model_;
  record_.add_row(m, row);
  if (m.heartbeat_width > 0) record_.measure_resilience(m, state_, memory_next_);
  if (!m.missions.empty()) record_.measure_mission(m, memory_next_, state_.t);
}

void Simulation::stop_if_infeasible() {
  // Stop rather than take a step that breaks (5)-(6): the commands at t are not applied.
  if (record_.filter_infeasible_agent < 0 || !error_.empty()) return;
  error_ = "safety filter: no command within u_max keeps (5)-(6) for agent ";
  error_.append(model_.ids[static_cast<std::size_t>(record_.filter_infeasible_agent)])
      .append(" at t = ")
      .append(std::to_string(state_.t))
      .append(" s");
}

double Simulation::exact_min_agent_margin(double at_most) const {
  // Nearest body of each body by rings of cells, stopping once a ring cannot hold anything
  // closer than the best so far. Only runs when no two bodies are within one cell.
  const Model& m = model_;
  const double d_safe = m.spec.apf.d_safe;
  double best = at_most;
  for (int i : m.physical) {
    const auto ui = static_cast<std::size_t>(i);
    const Vec3& p = state_.position[ui];
    const double r_i = m.agents[ui].radius();
    for (int ring = 0;; ++ring) {
      // Anything in ring k is at least (k - 1) cells away.
      const double nearest = std::max(0.0, (ring - 1) * agent_grid_.cell_size());
      if (agent_effective_distance(nearest, r_i, m.max_radius, d_safe) >= best) break;
      const bool inside = agent_grid_.for_each_in_ring(p, ring, [&](int j) {
        const auto uj = static_cast<std::size_t>(j);
        const double r_j = m.body_radius[uj];
        if (j == i || r_j < 0.0) return;
        best = std::min(best,
                        agent_effective_distance(norm(p - state_.position[uj]), r_i, r_j, d_safe));
      });
      if (!inside) break;
    }
  }
  return best;
}

double Simulation::exact_min_obstacle_margin(double at_most) const {
  // For each obstacle, search the agent grid outward from its box for the nearest body, until a
  // ring cannot hold anything closer than the best so far: exact, and O(obstacles) at constant
  // density.
  const Model& m = model_;
  const double d_safe = m.spec.apf.d_safe;
  const int count = static_cast<int>(m.obstacle_geometry.size());
  const auto nearest_body = [&](int qi, double& best) {
    const auto q = static_cast<std::size_t>(qi);
    double box[4];
    obstacle_xy_bounds(m.obstacle_geometry[q], state_.obstacle_center[q], box);
    const Vec3 center{0.5 * (box[0] + box[1]), 0.5 * (box[2] + box[3]), 0.0};
    const double reach = 0.5 * std::hypot(box[1] - box[0], box[3] - box[2]);
    for (int ring = 0;; ++ring) {
      const double nearest = std::max(0.0, (ring - 1) * agent_grid_.cell_size() - reach);
      if (obstacle_effective_distance(nearest, m.max_radius, d_safe) >= best) break;
      const bool inside = agent_grid_.for_each_in_ring(center, ring, [&](int j) {
        const auto uj = static_cast<std::size_t>(j);
        const double r_j = m.body_radius[uj];
        if (r_j < 0.0) return;
        // A cheap lower bound first: the body is no closer than its distance to the box centre
        // minus the box's half diagonal.
        const Vec3 d = state_.position[uj] - center;
        const double xy = std::sqrt(d.x * d.x + d.y * d.y);
        if (obstacle_effective_distance(xy - reach, r_j, d_safe) >= best) return;
        const double sd =
            surface_distance(m.obstacle_geometry[q], state_.obstacle_center[q], state_.position[uj])
                .distance;
        best = std::min(best, obstacle_effective_distance(sd, r_j, d_safe));
      });
      if (!inside) break;
    }
  };
  double overall = at_most;
  if (!parallel_) {
    for (int qi = 0; qi < count; ++qi) nearest_body(qi, overall);
    return overall;
  }
  // Each thread prunes with its own best: the minimum is exact either way.
#pragma omp parallel num_threads(threads_) reduction(min : overall)
  {
    double best = at_most;
#pragma omp for schedule(static)
    for (int qi = 0; qi < count; ++qi) nearest_body(qi, best);
    overall = std::min(overall, best);
  }
  return overall;
}

void Simulation::step() {
  if (finished()) return;
  const Model& m = model_;
  const int n = m.agent_count;
  // The messages and the body streams are of the state at t, which act changes.
  outbox_ready_ = bodies_ready_ = false;

  // Act: apply every decision taken at t, move obstacles, advance time. The phase profile reads
  // the clock once per boundary: here, then after act, index, decide and measure (in a small
  // scene on one step in kProfileEvery, which then counts for them all).
  const bool timed = state_.step % profile_every_ == 0;
  lap_weight_ = timed ? static_cast<double>(profile_every_) : 0.0;
  if (timed) mark_ = ticks_now();
  const double dt = m.spec.dt;
  const auto act_agent = [&](int i) {  // true when agent i's state turned non-finite
    const auto ui = static_cast<std::size_t>(i);
    const AgentParams& a = m.agents[ui];
    publish_memory(ui);  // the memory decided at t is the one at t + dt
    if (state_.failed[ui] == 0 && state_.t >= m.fault_at[ui]) state_.failed[ui] = 1;
    if (state_.failed[ui] != 0) {
      // The scheduled fault: silent from now on, and stopped or drifting.
      const Vec3 v = m.fault_mode[ui] == FaultMode::kDrift ? m.fault_drift[ui] : Vec3{};
      state_.position[ui] += v * dt;
      state_.velocity[ui] = v;
      bad_state_[ui] = 0;
      return false;
    }
    const DynamicsSpec& dynamics = a.dynamics() != nullptr ? *a.dynamics() : single_integrator();
    const BodyState next = integrate(dynamics, a.u_max(), a.planar,
                                     {state_.position[ui], state_.velocity[ui], state_.heading[ui]},
                                     decisions_[ui].u, dt);
    const bool bad = !is_finite(next.position) || !is_finite(next.velocity);
    bad_state_[ui] = bad ? 1 : 0;
    if (bad) return true;
    state_.position[ui] = next.position;
    state_.velocity[ui] = next.velocity;
    state_.heading[ui] = next.heading;
    return false;
  };
  bool any_bad = false;
  if (parallel_) {
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(|| : any_bad)
    for (int i = 0; i < n; ++i) any_bad = act_agent(i) || any_bad;
  } else {
    for (int i = 0; i < n; ++i) any_bad = act_agent(i) || any_bad;
  }
  if (any_bad) {
    const auto first = std::find(bad_state_.begin(), bad_state_.end(), 1) - bad_state_.begin();
    error_ = "agent " + m.ids[static_cast<std::size_t>(first)] +
             " reached a non-finite state at t = " + std::to_string(state_.t + dt) + " s";
    return;
  }
  for (std::size_t q = 0; q < state_.obstacle_center.size(); ++q) {
    state_.obstacle_center[q] =
        path_position(m.obstacle_motion[q], m.obstacle_start[q], state_.t + dt);
  }
  // The heartbeat tables decided at t become the state (a failed agent's table is never read
  // again); the memories were decided in place.
  state_.heartbeat.swap(heartbeat_next_);
  ++state_.step;
  state_.t = static_cast<double>(state_.step) * dt;  // no drift from summing dt
  if (network_.enabled()) network_.record(state_);
  lap(profile_.act);
  ++profile_.steps;

  // Then at the new t: index, sense, communicate, decide, measure; a command the safety filter
  // could not make safe stops the run here, before anything applies it.
  decide_and_measure();
  stop_if_infeasible();
}

void Simulation::publish_memory(std::size_t i) {
  const AgentMemory& memory = state_.memory[i];
  Published& p = published_[i];
  p.offset = memory.offset;
  p.scale = memory.scale;
  p.scale_heading = memory.scale_heading;
  p.scale_stamp = memory.scale_stamp;
  p.acting = memory.acting;
}

void Simulation::supply(int i, const Commitment& decision, const AgentMemory& next) {
  const auto ui = static_cast<std::size_t>(i);
  decisions_[ui] = decision;
  memory_next_[ui] = next;
}

void Simulation::commit_supplied() {
  if (lap_weight_ != 0.0) mark_ = ticks_now();
  measure();
  lap(profile_.measure);
  stop_if_infeasible();
}

void Simulation::fail(int i) {
  const auto ui = static_cast<std::size_t>(i);
  if (state_.failed[ui] != 0) return;
  state_.failed[ui] = 1;
  decisions_[ui] = {Vec3{}, 0.0, 0.0, 0};
}

bool Simulation::goals_reached() const {
  bool any = false;
  for (const AgentParams& a : model_.agents) {
    if (a.goal == nullptr || a.control != ControlLaw::kGoal) continue;
    any = true;
    const auto ui = static_cast<std::size_t>(a.index);
    if (norm(state_.position[ui] - *a.goal) > model_.goal_tolerance[ui]) return false;
  }
  return any;
}

bool Simulation::finished() const {
  if (failed() || state_.step >= model_.steps) return true;
  if (model_.spec.stop.mission_done && record_.done_at >= 0.0) return true;
  return model_.spec.stop.goals_reached && goals_reached();
}

void Simulation::run() {
  while (!finished()) step();
}

}  // namespace cohort
