#include "cohort/resilience/assignment.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace cohort {
namespace {

// Checks the problem and returns the power-of-two factor the costs are scaled by.
double checked_scale(std::span<const double> cost, int rows, int cols) {
  if (rows < 0 || cols < 0) {
    throw std::invalid_argument("min_cost_assignment: negative matrix size");
  }
  if (rows > cols) {
    throw std::invalid_argument("min_cost_assignment: more rows (" + std::to_string(rows) +
                                ") than columns (" + std::to_string(cols) + ")");
  }
  const auto n = static_cast<std::size_t>(rows);
  const auto m = static_cast<std::size_t>(cols);
  if (cost.size() != n * m) {
    throw std::invalid_argument("min_cost_assignment: cost has " + std::to_string(cost.size()) +
                                " entries, expected rows * cols = " + std::to_string(n * m));
  }
  double max_abs = 0.0;
  for (const double c : cost) {
    if (!std::isfinite(c)) throw std::invalid_argument("min_cost_assignment: cost not finite");
    max_abs = std::max(max_abs, std::abs(c));
  }
  // Reduced costs subtract potentials that can reach a few times the largest cost; for costs near
  // DBL_MAX that would overflow. Scaling by a power of two is exact (barring underflow of entries
  // negligible next to the largest), so the optimum, and the tie-breaking, are unchanged.
  return max_abs > 0x1p500 ? std::ldexp(1.0, -std::ilogb(max_abs) - 1) : 1.0;
}

// Reconfiguration (Algorithm 1, SPEC "Resilience"): the M - n surviving followers take the slots
// of h_sub(M-n). The report pairs them by index, which can make their paths cross; here each row
// (agent) gets a column (slot) so that the summed cost (e.g. travel distance) is least.
//
// Shortest augmenting paths with row potentials u and column potentials v (Kuhn-Munkres in the
// O(n^2 m) form): rows are added one at a time, each by a Dijkstra-like search over reduced costs
// c(i, j) - u(i) - v(j) >= 0, and the potentials are updated so the matched edges stay tight.
// The working arrays come from the caller ([n + 1] for u, [m + 1] for the rest), so the same code
// serves the heap and the stack.
void solve(std::span<const double> cost, std::size_t n, std::size_t m, double scale, double* u,
           double* v, std::size_t* row_of, std::size_t* way, double* min_v, char* used,
           std::span<int> column_of) {
  auto a = [&](std::size_t i, std::size_t j) { return cost[(i - 1) * m + (j - 1)] * scale; };

  // 1-based: column 0 is a virtual column holding the row being inserted.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::fill(u, u + n + 1, 0.0);
  std::fill(v, v + m + 1, 0.0);
  std::fill(row_of, row_of + m + 1, std::size_t{0});  // row matched to each column, 0 = free
  std::fill(way, way + m + 1, std::size_t{0});        // previous column on the shortest path

  for (std::size_t i = 1; i <= n; ++i) {
    row_of[0] = i;
    std::size_t j0 = 0;
    std::fill(min_v, min_v + m + 1, kInf);
    std::fill(used, used + m + 1, char{0});
    do {
      used[j0] = 1;
      const std::size_t i0 = row_of[j0];
      double delta = kInf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = a(i0, j) - u[i0] - v[j];
        if (reduced < min_v[j]) {
          min_v[j] = reduced;
          way[j] = j0;
        }
        // Strict '<': the lowest column index wins ties, so the result depends only on the costs.
        if (min_v[j] < delta) {
          delta = min_v[j];
          j1 = j;
        }
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (used[j]) {
          u[row_of[j]] += delta;
          v[j] -= delta;
        } else {
          min_v[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    // Flip the augmenting path back to the virtual column.
    do {
      const std::size_t j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }

  std::fill(column_of.begin(), column_of.begin() + static_cast<std::ptrdiff_t>(n), -1);
  for (std::size_t j = 1; j <= m; ++j) {
    if (row_of[j] != 0) column_of[row_of[j] - 1] = static_cast<int>(j - 1);
  }
}

}  // namespace

std::vector<int> min_cost_assignment(std::span<const double> cost, int rows, int cols) {
  const double scale = checked_scale(cost, rows, cols);
  const auto n = static_cast<std::size_t>(rows);
  const auto m = static_cast<std::size_t>(cols);
  if (n == 0) return {};
  std::vector<double> u(n + 1), v(m + 1), min_v(m + 1);
  std::vector<std::size_t> row_of(m + 1), way(m + 1);
  std::vector<char> used(m + 1);
  std::vector<int> column_of(n, -1);
  solve(cost, n, m, scale, u.data(), v.data(), row_of.data(), way.data(), min_v.data(), used.data(),
        column_of);
  return column_of;
}

void min_cost_assignment(std::span<const double> cost, int rows, int cols,
                         AssignmentScratch& scratch, std::span<int> column_of) {
  const double scale = checked_scale(cost, rows, cols);
  if (cols > kMaxFixedAssignment) {
    throw std::invalid_argument("min_cost_assignment: " + std::to_string(cols) +
                                " columns, the heap-free form takes at most " +
                                std::to_string(kMaxFixedAssignment));
  }
  const auto n = static_cast<std::size_t>(rows);
  if (column_of.size() < n) {
    throw std::invalid_argument("min_cost_assignment: column_of holds fewer than rows entries");
  }
  if (n == 0) return;
  solve(cost, n, static_cast<std::size_t>(cols), scale, scratch.u.data(), scratch.v.data(),
        scratch.row_of.data(), scratch.way.data(), scratch.min_v.data(), scratch.used.data(),
        column_of);
}

}  // namespace cohort
