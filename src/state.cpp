#include "cohort/state.hpp"

#include "cohort/agent/decision.hpp"
#include "cohort/model.hpp"

namespace cohort {

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

State initial_state(const Model& model) {
  State s;
  // A stream of its own, so drawing the starts and later randomness never share draws.
  s.rng.seed(model.spec.seed ^ 0x9e3779b97f4a7c15ULL);
  const auto n = static_cast<std::size_t>(model.agent_count);
  s.position = model.start_positions();
  s.velocity.assign(n, Vec3{});
  s.heading.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.heading[i] = model.start_heading[i];
  s.memory.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.memory[i] = initial_memory(model.agents[i]);
  s.obstacle_center = model.obstacle_start;
  // Every member starts having heard of every other at t = 0.
  s.heartbeat.assign(n * static_cast<std::size_t>(model.heartbeat_width), 0.0);
  s.failed.assign(n, 0);
  return s;
}

}  // namespace cohort
