#pragma once
// What changes during a run, owned by the Simulation and kept apart from the immutable Model.

#include <cstdint>
#include <random>
#include <vector>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

struct Model;

struct State {
  double t = 0.0;                     // s
  std::int64_t step = 0;              // steps taken
  std::vector<Vec3> position;         // [agents] m (unicycle: the controlled point)
  std::vector<Vec3> velocity;         // [agents] m/s
  std::vector<double> heading;        // [agents] rad
  std::vector<AgentMemory> memory;    // [agents] each controller's own state
  std::vector<Vec3> obstacle_center;  // [obstacles] m
  std::vector<double> heartbeat;      // [agents * model.heartbeat_width] each member's table
  std::vector<std::uint8_t> failed;   // [agents] 1 once its scheduled fault has struck
  std::mt19937_64 rng;                // seeded from the scenario; the only randomness in a run
};

// Uniform double in [0, 1) from 53 random bits: the same on every standard library, unlike
// std::uniform_real_distribution.
COHORT_API double uniform01(std::mt19937_64& rng);

// The state at t = 0: starts as given, or drawn from each start region in agent order from
// `seed`.
COHORT_API State initial_state(const Model& model);

}  // namespace cohort
