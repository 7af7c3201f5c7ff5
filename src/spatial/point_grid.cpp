#include "cohort/spatial/point_grid.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>

namespace cohort {
namespace {

constexpr std::size_t kParallelPoints = 65536;

void extend_bounds(const Vec3& p, double& x_min, double& x_max, double& y_min, double& y_max) {
  x_min = std::min(x_min, p.x);
  x_max = std::max(x_max, p.x);
  y_min = std::min(y_min, p.y);
  y_max = std::max(y_max, p.y);
}

// first() on thread 0 and second() on thread 1, at once; a team smaller than asked for
// (OMP_THREAD_LIMIT, nesting) leaves both to thread 0, first then second.
template <class First, class Second>
void on_two_threads(const First& first, const Second& second) {
#pragma omp parallel num_threads(2)
  {
    if (omp_get_thread_num() == 0) {
      first();
      if (omp_get_num_threads() < 2) second();
    } else if (omp_get_thread_num() == 1) {
      second();
    }
  }
}

}  // namespace

void PointGrid::build(std::span<const Vec3> points, double min_cell, int threads) {
  points_ = points;
  const std::size_t n = points.size();
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  // Large sets share the per-point passes among threads; minima, maxima and cells do not depend
  // on who computes them.
  const bool parallel = threads > 1 && n >= kParallelPoints;
  const auto count = static_cast<std::int64_t>(n);
  if (n > 0) {
    x_min = y_min = std::numeric_limits<double>::infinity();
    x_max = y_max = -std::numeric_limits<double>::infinity();
    // No parallel region at all for a small set: opening one costs more than the pass (libgomp
    // builds and allocates a team even under `if (false)`). The bounds are named in the loop
    // body itself: inside the region those names are each thread's reduction copies, whereas a
    // lambda made outside would write the shared originals from every thread at once.
    if (parallel) {
#pragma omp parallel for num_threads(threads) reduction(min                           \
                                                        : x_min, y_min) reduction(max \
                                                                                  : x_max, y_max)
      for (std::int64_t i = 0; i < count; ++i) {
        extend_bounds(points[static_cast<std::size_t>(i)], x_min, x_max, y_min, y_max);
      }
    } else {
      for (std::int64_t i = 0; i < count; ++i) {
        extend_bounds(points[static_cast<std::size_t>(i)], x_min, x_max, y_min, y_max);
      }
    }
  }
  // Cells at least min_cell wide; wider when the points are sparse, so memory stays O(n).
  const double width = x_max - x_min;
  const double height = y_max - y_min;
  const double max_cells = 2.0 * static_cast<double>(n) + 64.0;
  cell_ = std::max(min_cell, std::sqrt(width * height / max_cells));
  while ((std::floor(width / cell_) + 1.0) * (std::floor(height / cell_) + 1.0) > max_cells) {
    cell_ *= 1.25;
  }
  x0_ = x_min;
  y0_ = y_min;
  nx_ = static_cast<int>(std::floor(width / cell_)) + 1;
  ny_ = static_cast<int>(std::floor(height / cell_)) + 1;

  // Counting sort by cell; scattering in index order keeps each cell ascending.
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // The cell count is capped, so one reservation at the cap means rebuilding never allocates.
  start_.reserve(static_cast<std::size_t>(max_cells) + 1);
  start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  items_.resize(n);
  xs_.resize(n);
  ys_.resize(n);
  zs_.resize(n);
  const auto cell_of = [&](std::size_t i) {
    return static_cast<std::uint32_t>(row_of(points[i].y)) * static_cast<std::uint32_t>(nx_) +
           static_cast<std::uint32_t>(column_of(points[i].x));
  };
  const auto place = [&](std::size_t i, std::uint32_t slot) {
    items_[slot] = static_cast<std::uint32_t>(i);
    xs_[slot] = points[i].x;
    ys_[slot] = points[i].y;
    zs_[slot] = points[i].z;
  };
  if (!parallel) {
    for (std::size_t i = 0; i < n; ++i) {
      cell_of_[i] = cell_of(i);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    for (std::size_t i = 0; i < n; ++i) place(i, start_[cell_of_[i]]++);
  } else {
    // Two threads, each with one half of the points in index order: in every cell the first
    // half's points take the first places and the second half's follow them, which is the order
    // the one-thread sort gives. split_ counts the first half per cell and becomes its write
    // position; start_ counts the second half (shifted by one) and becomes its write position.
    split_.reserve(static_cast<std::size_t>(max_cells));
    split_.assign(cells, 0);
    const std::size_t half = n / 2;
    const auto count_first = [&] {
      for (std::size_t i = 0; i < half; ++i) {
        cell_of_[i] = cell_of(i);
        ++split_[cell_of_[i]];
      }
    };
    const auto count_second = [&] {
      for (std::size_t i = half; i < n; ++i) {
        cell_of_[i] = cell_of(i);
        ++start_[cell_of_[i] + 1];
      }
    };
    on_two_threads(count_first, count_second);
    std::uint32_t placed = 0;
    for (std::size_t c = 0; c < cells; ++c) {
      const std::uint32_t in_first = split_[c];
      const std::uint32_t in_second = start_[c + 1];
      split_[c] = placed;
      start_[c] = placed + in_first;
      placed += in_first + in_second;
    }
    const auto scatter_first = [&] {
      for (std::size_t i = 0; i < half; ++i) place(i, split_[cell_of_[i]]++);
    };
    const auto scatter_second = [&] {
      for (std::size_t i = half; i < n; ++i) place(i, start_[cell_of_[i]]++);
    };
    on_two_threads(scatter_first, scatter_second);
  }
  // start_[c] now holds the end of cell c; shift back to starts.
  for (std::size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace cohort
