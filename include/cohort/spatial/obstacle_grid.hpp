#pragma once
// Obstacles binned by their x-y bounding boxes on a uniform grid, for "which obstacles may be
// within r of p". An obstacle is listed in every cell its box overlaps; one that would cover more
// than kMaxCellsPerObstacle cells (long walls, unbounded shapes) is kept in a list checked by
// every query. Candidates may repeat across cells: callers deduplicate.

#include <cstdint>
#include <span>
#include <vector>

#include "cohort/geometry/shapes.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

class ObstacleGrid {
 public:
  static constexpr int kMaxCellsPerObstacle = 64;

  // Bins the obstacles (geometry[q] centred at centers[q]) with cells `cell` wide (> 0).
  void build(std::span<const ObstacleGeometry> geometry, std::span<const Vec3> centers,
             double cell);

  // Calls visit(q) for every obstacle whose bounding box comes within r of p in x-y.
  template <class Visit>
  void for_each_candidate(const Vec3& p, double r, Visit&& visit) const {
    for (std::uint32_t q : global_) visit(static_cast<int>(q));
    if (nx_ == 0) return;
    const int x_lo = column_of(p.x - r), x_hi = column_of(p.x + r);
    const int y_lo = row_of(p.y - r), y_hi = row_of(p.y + r);
    for (int y = y_lo; y <= y_hi; ++y) {
      for (int x = x_lo; x <= x_hi; ++x) {
        const auto cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(x);
        for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) {
          visit(static_cast<int>(items_[s]));
        }
      }
    }
  }

  std::size_t size() const { return count_; }

 private:
  int column_of(double x) const;
  int row_of(double y) const;

  std::size_t count_ = 0;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> start_;   // [cells + 1]
  std::vector<std::uint32_t> items_;   // obstacle indices, grouped by cell
  std::vector<std::uint32_t> global_;  // obstacles every query sees
  std::vector<double> boxes_;          // [4 * obstacles] x_lo, x_hi, y_lo, y_hi (scratch)
};

// The x-y bounding box of an obstacle: {x_lo, x_hi, y_lo, y_hi}.
void obstacle_xy_bounds(const ObstacleGeometry& g, const Vec3& center, double out[4]);

}  // namespace cohort
