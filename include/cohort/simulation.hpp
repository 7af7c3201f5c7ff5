#pragma once
// The simulator: one step is sense -> communicate -> decide -> act. Every agent decides from the
// snapshot at t (its observation built from the state at t), then all commands are applied, so
// the result cannot depend on the order agents are visited in.

#include <cstdint>
#include <string>
#include <vector>

#include "cohort/agent.hpp"
#include "cohort/graph/digraph.hpp"
#include "cohort/metrics/metrics.hpp"
#include "cohort/model.hpp"
#include "cohort/state.hpp"

namespace cohort {

// Wall time spent in each phase, summed over steps, s.
struct StepProfile {
  double sense = 0, communicate = 0, decide = 0, act = 0, measure = 0;
  std::int64_t steps = 0;
};

// What the run has seen so far, beyond the current row.
struct RunRecord {
  double max_formation_error = 0.0;
  double last_unsettled_t = -1.0;  // last time formation_error exceeded the settling tolerance
  std::int64_t apf_clamped = 0;    // singular APF terms, summed over steps
  SafetyRecord safety;
};

class Simulation {
 public:
  // The model must outlive the simulation.
  explicit Simulation(const Model& model);

  // Advances one dt: applies the decisions taken at t, then observes, decides and measures at
  // t + dt. Does nothing once finished().
  void step();

  // Runs until the duration is reached, the stop condition holds, or the state turns non-finite.
  void run();

  bool finished() const;
  // True when the run stopped because a state became non-finite; error() says where.
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  const std::vector<Decision>& decisions() const { return decisions_; }  // taken at state().t
  const StepMetrics& metrics() const { return metrics_; }                // measured at state().t
  const RunRecord& record() const { return record_; }
  const StepProfile& profile() const { return profile_; }
  const Digraph& links() const { return links_; }  // the links in use at state().t
  bool goals_reached() const;

 private:
  void observe();  // sense, communicate, decide and measure at state_.t

  const Model& model_;
  State state_;
  std::vector<Decision> decisions_;  // [agents]
  StepMetrics metrics_;
  RunRecord record_;
  StepProfile profile_;
  std::string error_;
  Digraph links_;

  // Per-step scratch: observation buffers in CSR form, reused every step.
  std::vector<Message> inbox_;                  // [sum of in-degrees]
  std::vector<int> inbox_offsets_;              // [agents + 1]
  std::vector<SensedObstacle> seen_obstacles_;  // [sum of sensed obstacles]
  std::vector<int> obstacle_offsets_;           // [agents + 1]
  std::vector<SensedAgent> seen_agents_;        // [sum of sensed agents]
  std::vector<int> agent_offsets_;              // [agents + 1]
};

}  // namespace cohort
