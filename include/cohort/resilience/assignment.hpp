#pragma once
// Minimum-cost assignment of agents to formation slots (SPEC "Reconfiguration": slots by minimum
// total distance instead of the report's index order, so agents do not cross). The Hungarian
// method (Kuhn-Munkres with potentials), O(n^3) for n agents and m >= n slots.

#include <span>
#include <vector>

#include "cohort/export.hpp"

namespace cohort {

// cost is row-major [rows * cols], rows <= cols, every entry finite. Returns, for each row, the
// column assigned to it (distinct columns) minimising the total cost. Ties are broken the same
// way on every machine (the result depends only on the costs). Throws std::invalid_argument when
// rows > cols or a cost is not finite.
COHORT_API std::vector<int> min_cost_assignment(std::span<const double> cost, int rows, int cols);

}  // namespace cohort
