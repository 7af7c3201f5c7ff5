#include "cohort/resilience/formation_group.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "cohort/resilience/assignment.hpp"

namespace cohort {

int FormationGroup::member_of(int index) const {
  const auto it = std::find(members.begin(), members.end(), index);
  return it == members.end() ? -1 : static_cast<int>(it - members.begin());
}

std::uint64_t alive_members(std::span<const double> table, double t, double timeout) {
  std::uint64_t alive = 0;
  for (std::size_t k = 0; k < table.size() && k < 64; ++k) {
    if (t - table[k] <= timeout) alive |= std::uint64_t{1} << k;
  }
  return alive;
}

int acting_leader(std::uint64_t alive, bool elect) {
  if ((alive & 1u) != 0 || !elect || alive == 0) return 0;
  return std::countr_zero(alive);  // lowest live member: the election rule
}

bool assign_slots(const FormationGroup& group, std::uint64_t alive, int leader,
                  std::vector<Vec3>& slots) {
  slots.assign(group.members.size(), Vec3{});
  return assign_slots(group, alive, leader, std::span<Vec3>(slots));
}

bool assign_slots(const FormationGroup& group, std::uint64_t alive, int leader,
                  std::span<Vec3> slots) {
  const std::size_t n = group.members.size();
  if (slots.size() < n) throw std::invalid_argument("assign_slots: fewer slots than members");
  // The live followers (rows); beyond 64 members there are no heartbeats, so all are live.
  std::array<int, kMaxGossipMembers> row_buffer{};
  std::vector<int> row_heap;  // only for a group larger than the buffer (never in the step)
  std::span<int> rows;
  std::size_t live = 0;
  if (n > row_buffer.size()) {
    row_heap.resize(n);
    rows = row_heap;
  } else {
    rows = row_buffer;
  }
  for (std::size_t k = 0; k < n; ++k) {
    slots[k] = Vec3{};
    const bool up = k >= 64 || (alive >> k & 1u) != 0;
    if (static_cast<int>(k) != leader && up) rows[live++] = static_cast<int>(k);
  }
  const Vec3 origin = group.original[static_cast<std::size_t>(leader)];
  const std::size_t configured = n - 1;  // followers as configured
  const auto& formations = group.resilience->formations;
  const bool reconfigure =
      group.resilience->reconfigure && live > 0 && live < configured && live <= formations.size();
  if (!reconfigure) {
    for (std::size_t r = 0; r < live; ++r) {
      const auto k = static_cast<std::size_t>(rows[r]);
      slots[k] = group.original[k] - origin;
    }
    return false;
  }
  // Algorithm 1 with SPEC's change: h_sub(n) for the n that remain, each slot to the follower
  // whose configured slot is nearest in total (no crossings), not by index. Entry n - 1 of the
  // redundancy set holds n slots (the loader checks), so the cost matrix is n x n.
  const std::vector<Vec3>& target = formations[live - 1];
  const std::size_t cols = target.size();
  const auto fill_cost = [&](std::span<double> cost) {
    for (std::size_t r = 0; r < live; ++r) {
      const Vec3 from = group.original[static_cast<std::size_t>(rows[r])] - origin;
      for (std::size_t c = 0; c < cols; ++c) cost[r * cols + c] = norm(target[c] - from);
    }
  };
  if (cols <= static_cast<std::size_t>(kMaxFixedAssignment)) {
    std::array<double, static_cast<std::size_t>(kMaxFixedAssignment) * kMaxFixedAssignment> cost;
    std::array<int, kMaxFixedAssignment> column{};
    AssignmentScratch scratch;
    const std::span<double> c(cost.data(), live * cols);
    fill_cost(c);
    min_cost_assignment(c, static_cast<int>(live), static_cast<int>(cols), scratch, column);
    for (std::size_t r = 0; r < live; ++r) {
      slots[static_cast<std::size_t>(rows[r])] = target[static_cast<std::size_t>(column[r])];
    }
  } else {
    std::vector<double> cost(live * cols);
    fill_cost(cost);
    const std::vector<int> column =
        min_cost_assignment(cost, static_cast<int>(live), static_cast<int>(cols));
    for (std::size_t r = 0; r < live; ++r) {
      slots[static_cast<std::size_t>(rows[r])] = target[static_cast<std::size_t>(column[r])];
    }
  }
  return true;
}

Vec3 scale_across(const Vec3& h, double s, double heading) {
  const double c = std::cos(heading);
  const double sn = std::sin(heading);
  const double along = c * h.x + sn * h.y;
  const double across = (-sn * h.x + c * h.y) * s;
  return {c * along - sn * across, sn * along + c * across, h.z};
}

double half_width_across(std::span<const Vec3> offsets, double heading) {
  const double c = std::cos(heading);
  const double sn = std::sin(heading);
  double w = 0.0;
  for (const Vec3& h : offsets) w = std::max(w, std::abs(-sn * h.x + c * h.y));
  return w;
}

}  // namespace cohort
