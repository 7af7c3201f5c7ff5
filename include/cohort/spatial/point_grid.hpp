#pragma once
// A uniform grid over the x-y plane (a cell list), rebuilt every step by a counting sort, for the
// neighbour queries of the step: bodies inside a sensor range, range-based links, safety pairs.
// z is not indexed (UAVs above ground agents share a column) but every query compares full 3D
// distances. Building and querying do not allocate once the buffers have reached their size.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

class COHORT_API PointGrid {
 public:
  // Indexes `points` with cells at least `min_cell` wide (> 0). Cells grow when the points are
  // so spread out that there would be more than 2 * points + 64 of them. Large sets use up to
  // `threads` threads for the per-point passes; the result is the same for any count.
  void build(std::span<const Vec3> points, double min_cell, int threads = 1);

  double cell_size() const { return cell_; }
  int columns() const { return nx_; }
  int rows() const { return ny_; }

  // Calls visit(j) — or visit(j, points[j]) when the visitor takes the point too — for every
  // indexed point j with |points[j] - p| <= r (3D), cell by cell. Within a cell, points come in
  // ascending index. The test reads the grid's own copy of the points, stored in cell order, so a
  // query streams through contiguous memory.
  template <class Visit>
  void for_each_within(const Vec3& p, double r, Visit&& visit) const {
    const int k = static_cast<int>(std::ceil(r / cell_));
    const int cx = column_of(p.x);
    const int cy = row_of(p.y);
    const double r2 = r * r;
    for (int y = std::max(0, cy - k); y <= std::min(ny_ - 1, cy + k); ++y) {
      for (int x = std::max(0, cx - k); x <= std::min(nx_ - 1, cx + k); ++x) {
        const auto cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(x);
        for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) {
          const Vec3& q = sorted_[s];
          if (norm_squared(q - p) <= r2) {
            if constexpr (std::is_invocable_v<Visit, int, const Vec3&>) {
              visit(static_cast<int>(items_[s]), q);
            } else {
              visit(static_cast<int>(items_[s]));
            }
          }
        }
      }
    }
  }

  // Calls visit(j) for the points of the cells at Chebyshev ring distance exactly `ring` from
  // p's cell (ring 0 is p's own cell); returns false when the ring lies wholly outside the grid.
  template <class Visit>
  bool for_each_in_ring(const Vec3& p, int ring, Visit&& visit) const {
    const int cx = column_of(p.x);
    const int cy = row_of(p.y);
    if (cx - ring < 0 && cy - ring < 0 && cx + ring >= nx_ && cy + ring >= ny_) return false;
    for (int y = cy - ring; y <= cy + ring; ++y) {
      if (y < 0 || y >= ny_) continue;
      const bool edge_row = y == cy - ring || y == cy + ring;
      for (int x = cx - ring; x <= cx + ring; x += (edge_row || ring == 0) ? 1 : 2 * ring) {
        if (x < 0 || x >= nx_) continue;
        const auto cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) +
                          static_cast<std::size_t>(x);
        for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) {
          visit(static_cast<int>(items_[s]));
        }
      }
    }
    return true;
  }

 private:
  // Clamped in floating point before the cast, so far-away points cannot overflow an int.
  int column_of(double x) const {
    return static_cast<int>(std::clamp(std::floor((x - x0_) / cell_), 0.0, nx_ - 1.0));
  }
  int row_of(double y) const {
    return static_cast<int>(std::clamp(std::floor((y - y0_) / cell_), 0.0, ny_ - 1.0));
  }

  std::span<const Vec3> points_;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_;    // [cells + 1] first item of each cell
  std::vector<std::uint32_t> items_;    // [points] point indices, grouped by cell, ascending within
  std::vector<Vec3> sorted_;            // [points] the points in the order of items_
  std::vector<std::uint32_t> cell_of_;  // [points] scratch of the counting sort
};

}  // namespace cohort
