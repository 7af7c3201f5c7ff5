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
  // `threads` threads for the bounds and two for the counting sort; the result is the same for
  // any count.
  void build(std::span<const Vec3> points, double min_cell, int threads = 1);

  double cell_size() const { return cell_; }
  int columns() const { return nx_; }
  int rows() const { return ny_; }

  // Calls run(begin, end) for each row of cells that the x-y box [p - r, p + r] overlaps: the
  // slots [begin, end) of that row's cells in the box, which lie next to each other in slot order
  // (cells are numbered row by row). Every point within r of p (3D) lies in one of the runs. The
  // box is padded by far more than rounding can move a point, so no cell holding such a point is
  // missed; extra cells only cost time.
  template <class Run>
  void for_each_run(const Vec3& p, double r, Run&& run) const {
    const double pad_x = 1e-9 * (r + std::abs(p.x) + std::abs(x0_));
    const double pad_y = 1e-9 * (r + std::abs(p.y) + std::abs(y0_));
    const auto x_lo = static_cast<std::size_t>(column_of(p.x - r - pad_x));
    const auto x_hi = static_cast<std::size_t>(column_of(p.x + r + pad_x));
    const int y_lo = row_of(p.y - r - pad_y);
    const int y_hi = row_of(p.y + r + pad_y);
    const auto columns = static_cast<std::size_t>(nx_);
    for (int y = y_lo; y <= y_hi; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * columns;
      run(start_[row + x_lo], start_[row + x_hi + 1]);
    }
  }

  // The indexed points in slot order (cell by cell, ascending index within a cell), as separate
  // coordinate arrays so a run's distance tests read three streams; item(s) is the point's index.
  const double* xs() const { return xs_.data(); }
  const double* ys() const { return ys_.data(); }
  const double* zs() const { return zs_.data(); }
  const std::uint32_t* items() const { return items_.data(); }

  // Calls visit(j) — or visit(j, points[j]) when the visitor takes the point too — for every
  // indexed point j with |points[j] - p| <= r (3D), row of cells by row, each row's cells left
  // to right. Within a cell, points come in ascending index. The test reads the grid's own copy
  // of the points, stored in cell order, so a query streams through contiguous memory.
  template <class Visit>
  void for_each_within(const Vec3& p, double r, Visit&& visit) const {
    const double r2 = r * r;
    for_each_run(p, r, [&](std::uint32_t begin, std::uint32_t end) {
      for (std::uint32_t s = begin; s < end; ++s) {
        const Vec3 q{xs_[s], ys_[s], zs_[s]};
        if (norm_squared(q - p) <= r2) {
          if constexpr (std::is_invocable_v<Visit, int, const Vec3&>) {
            visit(static_cast<int>(items_[s]), q);
          } else {
            visit(static_cast<int>(items_[s]));
          }
        }
      }
    });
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
  // floor((v - origin) / cell_) clamped to [0, count - 1], the clamp done in floating point
  // before the cast so far-away points cannot overflow an int. Within the range floor is the
  // truncation of a non-negative number (the cast), which needs no call to floor (without
  // SSE4.1 that is a software routine, most of a query's set-up).
  static int cell_index(double v, int count) {
    if (!(v > 0.0)) return 0;
    return v >= count - 1.0 ? count - 1 : static_cast<int>(v);
  }
  int column_of(double x) const { return cell_index((x - x0_) / cell_, nx_); }
  int row_of(double y) const { return cell_index((y - y0_) / cell_, ny_); }

  std::span<const Vec3> points_;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<std::uint32_t> start_;    // [cells + 1] first item of each cell
  std::vector<std::uint32_t> items_;    // [points] point indices, grouped by cell, ascending within
  std::vector<double> xs_, ys_, zs_;    // [points] the points' coordinates in the order of items_
  std::vector<std::uint32_t> cell_of_;  // [points] scratch of the counting sort
  // [cells] the second thread's write positions in the two-thread scatter (empty otherwise).
  std::vector<std::uint32_t> split_;
};

}  // namespace cohort
