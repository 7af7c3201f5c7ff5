#include "cohort/spatial/point_grid.hpp"

#include <algorithm>
#include <limits>

namespace cohort {

void PointGrid::build(std::span<const Vec3> points, double min_cell) {
  points_ = points;
  const std::size_t n = points.size();
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  if (n > 0) {
    x_min = y_min = std::numeric_limits<double>::infinity();
    x_max = y_max = -std::numeric_limits<double>::infinity();
    for (const Vec3& p : points) {
      x_min = std::min(x_min, p.x);
      x_max = std::max(x_max, p.x);
      y_min = std::min(y_min, p.y);
      y_max = std::max(y_max, p.y);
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
  start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  items_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c =
        static_cast<std::uint32_t>(row_of(points[i].y)) * static_cast<std::uint32_t>(nx_) +
        static_cast<std::uint32_t>(column_of(points[i].x));
    cell_of_[i] = c;
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  for (std::size_t i = 0; i < n; ++i) items_[start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  // start_[c] now holds the end of cell c; shift back to starts.
  for (std::size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace cohort
