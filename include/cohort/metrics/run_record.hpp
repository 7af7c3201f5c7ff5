#pragma once
// What a run has seen so far, beyond the current metrics row: the extremes and sums of the rows,
// the safety pairs, the safety filter's verdicts, the scaling events, what the formations made of
// the faults (resilience) and when the rescue mission reached each phase. The step measures a
// row, then hands it and the memories it decided to this record; the summary reads it.

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/metrics/metrics.hpp"
#include "cohort/state.hpp"

namespace cohort {

struct Model;

struct COHORT_API RunRecord {
  double max_formation_error = 0.0;
  double last_unsettled_t = -1.0;  // last time formation_error exceeded the settling tolerance
  std::int64_t apf_clamped = 0;    // singular APF terms, summed over steps
  // The safety filter: agent-steps whose command it changed, and the first agent for which no
  // command kept (5)-(6) (the run stops there; -1 = never).
  std::int64_t filter_active = 0;
  // Agent-steps with no command that kept them, where (safety.infeasible: relax) the agent took
  // the one that falls short of its conditions by the least; (5)-(6) are measured as ever.
  std::int64_t filter_relaxed = 0;
  int filter_infeasible_agent = -1;
  double filter_infeasible_t = -1.0;
  SafetyRecord safety;
  // Scaling (10)-(11): the smallest factor in use, and how often a formation began to shrink.
  double min_scale = 1.0;
  int scale_events = 0;
  bool scaled = false;
  // Faults: when a live member first saw each failed agent as failed (-1 = not yet), live members
  // seen as failed (false alarms, agent-steps), the alive sets formations were rebuilt for, and
  // the most agents acting as one formation's leader at once after the elections settled.
  std::vector<double> detected_at;  // [agents]
  std::int64_t false_alarms = 0;
  // (group, alive set) pairs, sorted, each once; flat so that a new one needs no allocation
  // within the capacity reserved from the Model.
  std::vector<std::pair<int, std::uint64_t>> reconfigurations;
  int max_leaders_after_settle = 0;
  // The rescue mission: when the first explorer entered each phase (-1 = never), by MissionPhase.
  std::array<double, 5> phase_at{-1.0, -1.0, -1.0, -1.0, -1.0};
  double done_at = -1.0;  // when every explorer was done

  // Capacities from the Model, so that new entries (a first violation, a reconfiguration after a
  // fault) do not allocate inside the step: the safety pairs up to a fixed count, the alive sets
  // as many as the scheduled faults can produce.
  void reserve(const Model& model);

  // The safety pairs one thread found this step (scratch: sorted here), added to the sets.
  void add_safety_pairs(std::vector<std::pair<int, int>>& obstacle_violations,
                        std::vector<std::pair<int, int>>& agent_violations,
                        std::vector<std::pair<int, int>>& collisions);

  // The first agent the safety filter found no command for, at t (later ones are not kept).
  void note_infeasible(int agent, double t);

  // One measured row: the extremes and sums, the safety minima, scaling events, settling.
  void add_row(const Model& model, const StepMetrics& row);

  // What the members' views (`decided`, the memories decided at state.t) say about the faults:
  // first detection of each failed agent, live agents taken for failed, the alive sets
  // formations were rebuilt for, agents acting as leader once the elections have settled.
  void measure_resilience(const Model& model, const State& state,
                          std::span<const AgentMemory> decided);

  // The rescue mission's phases as the explorers' own memories (`decided`) have them at t.
  void measure_mission(const Model& model, std::span<const AgentMemory> decided, double t);
};

}  // namespace cohort
