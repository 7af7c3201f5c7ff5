#pragma once
// Minimum-cost assignment of agents to formation slots (SPEC "Reconfiguration": slots by minimum
// total distance instead of the report's index order, so agents do not cross). The Hungarian
// method (Kuhn-Munkres with potentials), O(n^3) for n agents and m >= n slots.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "cohort/export.hpp"

namespace cohort {

// cost is row-major [rows * cols], rows <= cols, every entry finite. Returns, for each row, the
// column assigned to it (distinct columns) minimising the total cost. Ties are broken the same
// way on every machine (the result depends only on the costs). Throws std::invalid_argument when
// rows > cols or a cost is not finite.
COHORT_API std::vector<int> min_cost_assignment(std::span<const double> cost, int rows, int cols);

// The largest problem the heap-free form below solves: a formation group that gossips heartbeats
// has at most 64 members (compile), hence at most 63 followers and slots to match.
inline constexpr int kMaxFixedAssignment = 64;

// Working memory of the heap-free form (the potentials and the search state, ~3 KiB), for the
// caller's stack.
struct AssignmentScratch {
  static constexpr std::size_t kSize = kMaxFixedAssignment + 1;  // 1-based, column 0 virtual
  std::array<double, kSize> u, v, min_v;
  std::array<std::size_t, kSize> row_of, way;
  std::array<char, kSize> used;
};

// The same assignment, bit for bit (one implementation), without touching the heap: the column
// of each row into column_of[0, rows). For the step (a reconfiguration must not allocate).
// Throws std::invalid_argument as above, and when cols > kMaxFixedAssignment or column_of holds
// fewer than rows entries.
COHORT_API void min_cost_assignment(std::span<const double> cost, int rows, int cols,
                                    AssignmentScratch& scratch, std::span<int> column_of);

}  // namespace cohort
