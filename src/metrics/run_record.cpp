#include "cohort/metrics/run_record.hpp"

#include <algorithm>
#include <cmath>

#include "cohort/model.hpp"

namespace cohort {
namespace {

// Safety pairs (violations, collisions) the run's record holds before it grows (once per
// doubling).
constexpr std::size_t kSafetyPairs = 1024;

// Adds the entries of `fresh` (scratch, sorted here) that `set` (sorted, distinct) lacks, by a
// merge from the back: no allocation while `set` has the capacity, O(|set| + |fresh| log) only
// in a step that brings something new.
template <class T>
void merge_into(std::vector<T>& set, std::vector<T>& fresh) {
  if (fresh.empty()) return;
  std::sort(fresh.begin(), fresh.end());
  std::size_t kept = 0;
  for (std::size_t k = 0; k < fresh.size(); ++k) {
    if (kept > 0 && fresh[kept - 1] == fresh[k]) continue;
    if (std::binary_search(set.begin(), set.end(), fresh[k])) continue;
    fresh[kept++] = fresh[k];
  }
  if (kept == 0) return;
  std::size_t i = set.size();
  std::size_t j = kept;
  set.resize(i + kept);
  for (std::size_t out = set.size(); j > 0;) {
    set[--out] = i > 0 && fresh[j - 1] < set[i - 1] ? set[--i] : fresh[--j];
  }
}

}  // namespace

void RunRecord::reserve(const Model& model) {
  safety.obstacle_violations.reserve(kSafetyPairs);
  safety.agent_violations.reserve(kSafetyPairs);
  safety.collisions.reserve(kSafetyPairs);
  // Every live member of a group may see each of its faults at its own moment.
  std::size_t alive_sets = 0;
  for (const FormationGroup& g : model.groups) {
    if (!g.heartbeats) continue;
    std::size_t faults = 0;
    for (int i : g.members)
      faults += std::isfinite(model.fault_at[static_cast<std::size_t>(i)]) ? 1 : 0;
    alive_sets += g.members.size() * (faults + 1);
  }
  reconfigurations.reserve(alive_sets);
}

void RunRecord::add_safety_pairs(std::vector<std::pair<int, int>>& obstacle_violations,
                                 std::vector<std::pair<int, int>>& agent_violations,
                                 std::vector<std::pair<int, int>>& collisions) {
  // Sets: the order the threads found them in cannot matter.
  merge_into(safety.obstacle_violations, obstacle_violations);
  merge_into(safety.agent_violations, agent_violations);
  merge_into(safety.collisions, collisions);
}

void RunRecord::note_infeasible(int agent, double t) {
  if (filter_infeasible_agent >= 0) return;
  filter_infeasible_agent = agent;
  filter_infeasible_t = t;
}

void RunRecord::add_row(const Model& model, const StepMetrics& row) {
  // (5)-(6): the run's minima.
  if (row.min_obstacle_margin) {
    if (!safety.min_obstacle_margin || *row.min_obstacle_margin < *safety.min_obstacle_margin)
      safety.min_obstacle_margin = row.min_obstacle_margin;
  }
  if (row.min_agent_margin) {
    if (!safety.min_agent_margin || *row.min_agent_margin < *safety.min_agent_margin)
      safety.min_agent_margin = row.min_agent_margin;
  }
  // Scaling events: a formation starting to shrink.
  const bool now_scaled = row.scale < 1.0 - 1e-9;
  if (now_scaled && !scaled) ++scale_events;
  scaled = now_scaled;
  min_scale = std::min(min_scale, row.scale);
  // Settling and the sums.
  max_formation_error = std::max(max_formation_error, row.formation_error);
  if (row.formation_error > model.spec.metrics.settling_tolerance) last_unsettled_t = row.t;
  apf_clamped += row.apf_clamped;
  filter_active += row.filter_active;
}

void RunRecord::measure_resilience(const Model& m, const State& state,
                                   std::span<const AgentMemory> decided) {
  if (detected_at.empty()) detected_at.assign(static_cast<std::size_t>(m.agent_count), -1.0);
  double last_fault = 0.0;
  for (double at : m.fault_at) {
    if (std::isfinite(at)) last_fault = std::max(last_fault, at);
  }
  const bool settled = state.t >= last_fault + 3.0 * m.spec.resilience.heartbeat_timeout + 1.0;
  for (std::size_t g = 0; g < m.groups.size(); ++g) {
    const FormationGroup& group = m.groups[g];
    if (!group.heartbeats) continue;
    const std::size_t size = group.members.size();
    const std::uint64_t everyone = size >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << size) - 1;
    int leaders = 0;
    for (std::size_t k = 0; k < size; ++k) {
      const auto i = static_cast<std::size_t>(group.members[k]);
      if (state.failed[i] != 0) continue;
      const AgentMemory& view = decided[i];
      if (view.leader == static_cast<int>(k)) ++leaders;
      if (view.assigned != everyone) {
        // A set kept flat (reserved): a lookup, and an insert only when new.
        const std::pair<int, std::uint64_t> entry{static_cast<int>(g), view.assigned};
        const auto at = std::lower_bound(reconfigurations.begin(), reconfigurations.end(), entry);
        if (at == reconfigurations.end() || *at != entry) reconfigurations.insert(at, entry);
      }
      for (std::size_t j = 0; j < size; ++j) {
        const auto other = static_cast<std::size_t>(group.members[j]);
        if ((view.alive >> j & 1u) != 0) continue;
        if (state.failed[other] != 0) {
          if (detected_at[other] < 0.0) detected_at[other] = state.t;
        } else {
          ++false_alarms;
        }
      }
    }
    if (settled) max_leaders_after_settle = std::max(max_leaders_after_settle, leaders);
  }
}

void RunRecord::measure_mission(const Model& model, std::span<const AgentMemory> decided,
                                double t) {
  bool all_done = true;
  for (const AgentParams& a : model.agents) {
    if (a.mission == nullptr) continue;
    const MissionPhase phase = decided[static_cast<std::size_t>(a.index)].phase;
    double& first = phase_at[static_cast<std::size_t>(phase)];
    if (first < 0.0) first = t;
    all_done = all_done && phase == MissionPhase::kDone;
  }
  if (all_done && done_at < 0.0) done_at = t;
}

}  // namespace cohort
