#pragma once
// Obstacles binned on a uniform x-y grid for "which obstacles may be within r of p" with r up to a
// reach fixed at build time. Each cell lists, once and in ascending index, every obstacle whose
// x-y bounding box comes within `reach` of the cell, so a query reads one list: no duplicates to
// remove and no cell loop. An obstacle that would be listed in more than kMaxCellsPerObstacle
// cells (long walls, unbounded shapes) is kept in a list every query sees instead.

#include <cstdint>
#include <span>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

class COHORT_API ObstacleGrid {
 public:
  static constexpr int kMaxCellsPerObstacle = 256;

  // Bins the obstacles (geometry[q] centred at centers[q]) with cells `cell` wide (> 0) for
  // queries of radius up to `reach` (>= 0).
  void build(std::span<const ObstacleGeometry> geometry, std::span<const Vec3> centers, double cell,
             double reach);

  // Calls visit(q) for a superset of the obstacles within r <= reach of p (3D distance to the
  // surface): first the always-listed ones, then those of p's cell; each part ascending, no
  // obstacle twice. `sorted()` says whether the whole sequence is ascending.
  template <class Visit>
  void for_each_candidate(const Vec3& p, Visit&& visit) const {
    for (std::uint32_t q : global_) visit(static_cast<int>(q));
    if (nx_ == 0 || p.x < x0_ || p.y < y0_) return;
    const double fx = (p.x - x0_) / cell_;
    const double fy = (p.y - y0_) / cell_;
    if (fx >= nx_ || fy >= ny_) return;  // beyond the grid nothing is within reach
    const auto cell =
        static_cast<std::size_t>(fy) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(fx);
    for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s)
      visit(static_cast<int>(items_[s]));
  }

  bool sorted() const { return global_.empty(); }
  double reach() const { return reach_; }
  std::size_t size() const { return count_; }

 private:
  std::size_t count_ = 0;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0, reach_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;   // [cells + 1]
  std::vector<std::uint32_t> items_;   // obstacle indices, grouped by cell
  std::vector<std::uint32_t> global_;  // obstacles every query sees
  std::vector<double> boxes_;          // [4 * obstacles] x_lo, x_hi, y_lo, y_hi, grown by reach
};

// The x-y bounding box of an obstacle: {x_lo, x_hi, y_lo, y_hi}.
COHORT_API void obstacle_xy_bounds(const ObstacleGeometry& g, const Vec3& center, double out[4]);

}  // namespace cohort
