#include "cohort/simulation.hpp"

#include <chrono>

#include "cohort/control/path.hpp"
#include "cohort/dynamics/dynamics.hpp"
#include "cohort/geometry/shapes.hpp"

namespace cohort {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Message message_of(const Model& model, const State& state, int j) {
  const auto uj = static_cast<std::size_t>(j);
  const AgentParams& a = model.agents[uj];
  Message m;
  m.sender = j;
  m.role = a.role;
  m.control = a.control;
  m.position = state.position[uj];
  m.velocity = state.velocity[uj];
  // A reference sends h = 0: (7) and (15) use p_k itself for it.
  m.offset = a.control == ControlLaw::kFormation ? a.offset : Vec3{};
  m.stamp = state.t;
  return m;
}

}  // namespace

Simulation::Simulation(const Model& model) : model_(model), state_(initial_state(model)) {
  const auto n = static_cast<std::size_t>(model.agent_count);
  decisions_.resize(n);
  inbox_offsets_.resize(n + 1);
  obstacle_offsets_.resize(n + 1);
  agent_offsets_.resize(n + 1);
  observe();
}

void Simulation::observe() {
  const Model& m = model_;
  const auto n = static_cast<std::size_t>(m.agent_count);

  // Sense: each agent's own sensor, obstacles and bodies within its range.
  auto t0 = Clock::now();
  seen_obstacles_.clear();
  seen_agents_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const AgentParams& a = m.agents[i];
    const Vec3& p = state_.position[i];
    obstacle_offsets_[i] = static_cast<int>(seen_obstacles_.size());
    agent_offsets_[i] = static_cast<int>(seen_agents_.size());
    if (a.senses_obstacles) {
      for (std::size_t q = 0; q < m.obstacle_geometry.size(); ++q) {
        const SurfacePoint s =
            surface_distance(m.obstacle_geometry[q], state_.obstacle_center[q], p);
        if (s.distance <= a.sensor_range) {
          seen_obstacles_.push_back({static_cast<int>(q), s.distance, s.normal});
        }
      }
    }
    if (a.senses_agents) {
      for (int j : m.physical) {
        const auto uj = static_cast<std::size_t>(j);
        if (uj == i) continue;
        if (norm(state_.position[uj] - p) <= a.sensor_range) {
          seen_agents_.push_back({j, state_.position[uj], m.agents[uj].radius});
        }
      }
    }
  }
  obstacle_offsets_[n] = static_cast<int>(seen_obstacles_.size());
  agent_offsets_[n] = static_cast<int>(seen_agents_.size());
  profile_.sense += seconds_since(t0);

  // Communicate: every agent publishes its state at t; i receives from its in-neighbours.
  t0 = Clock::now();
  links_ = m.has_range_links ? communication_graph(m, state_.position) : m.fixed_graph;
  inbox_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    inbox_offsets_[i] = static_cast<int>(inbox_.size());
    for (int j : links_.in_neighbours(static_cast<int>(i)))
      inbox_.push_back(message_of(m, state_, j));
  }
  inbox_offsets_[n] = static_cast<int>(inbox_.size());
  profile_.communicate += seconds_since(t0);

  // Decide: every agent from its own observation of the snapshot at t.
  t0 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    Observation obs;
    obs.t = state_.t;
    obs.position = state_.position[i];
    obs.velocity = state_.velocity[i];
    const auto span_of = [](const auto& buffer, const std::vector<int>& offsets, std::size_t k) {
      return std::span(buffer.data() + offsets[k], buffer.data() + offsets[k + 1]);
    };
    obs.inbox = span_of(inbox_, inbox_offsets_, i);
    obs.obstacles = span_of(seen_obstacles_, obstacle_offsets_, i);
    obs.agents = span_of(seen_agents_, agent_offsets_, i);
    decisions_[i] = decide(m.agents[i], state_.memory[i], obs);
  }
  profile_.decide += seconds_since(t0);

  // Measure the objectives on the true state at t.
  t0 = Clock::now();
  metrics_ = measure_step(m, state_, decisions_, links_, record_.safety);
  record_.max_formation_error = std::max(record_.max_formation_error, metrics_.formation_error);
  if (metrics_.formation_error > m.spec.metrics.settling_tolerance) {
    record_.last_unsettled_t = state_.t;
  }
  record_.apf_clamped += metrics_.apf_clamped;
  profile_.measure += seconds_since(t0);
}

void Simulation::step() {
  if (finished()) return;
  const Model& m = model_;
  const auto n = static_cast<std::size_t>(m.agent_count);

  // Act: apply every decision taken at t, move obstacles, advance time.
  const auto t0 = Clock::now();
  const double dt = m.spec.dt;
  for (std::size_t i = 0; i < n; ++i) {
    const AgentParams& a = m.agents[i];
    const BodyState next =
        integrate(a.dynamics, a.u_max, a.planar,
                  {state_.position[i], state_.velocity[i], state_.heading[i]}, decisions_[i].u, dt);
    if (!is_finite(next.position) || !is_finite(next.velocity)) {
      error_ = "agent " + m.ids[i] +
               " reached a non-finite state at t = " + std::to_string(state_.t + dt) + " s";
      return;
    }
    state_.position[i] = next.position;
    state_.velocity[i] = next.velocity;
    state_.heading[i] = next.heading;
    state_.memory[i] = decisions_[i].memory;
  }
  for (std::size_t q = 0; q < state_.obstacle_center.size(); ++q) {
    const ObstacleSpec& o = m.spec.obstacles[q];
    state_.obstacle_center[q] = path_position(o.motion, o.center, state_.t + dt);
  }
  ++state_.step;
  state_.t = static_cast<double>(state_.step) * dt;  // no drift from summing dt
  profile_.act += seconds_since(t0);
  ++profile_.steps;

  observe();
}

bool Simulation::goals_reached() const {
  bool any = false;
  for (const AgentParams& a : model_.agents) {
    if (!a.has_goal || a.control != ControlLaw::kGoal) continue;
    any = true;
    const double d = norm(state_.position[static_cast<std::size_t>(a.index)] - a.goal);
    if (d > model_.spec.agents[static_cast<std::size_t>(a.index)].goal_tolerance) return false;
  }
  return any;
}

bool Simulation::finished() const {
  if (failed() || state_.step >= model_.steps) return true;
  return model_.spec.stop.goals_reached && goals_reached();
}

void Simulation::run() {
  while (!finished()) step();
}

}  // namespace cohort
