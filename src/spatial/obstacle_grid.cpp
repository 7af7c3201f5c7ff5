#include "cohort/spatial/obstacle_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cohort {

void obstacle_xy_bounds(const ObstacleGeometry& g, const Vec3& center, double out[4]) {
  double hx = g.radius;
  double hy = g.radius;
  if (g.shape == ObstacleShape::kBox) {
    const double c = std::abs(g.cos_yaw);
    const double s = std::abs(g.sin_yaw);
    hx = c * g.half_extents.x + s * g.half_extents.y;
    hy = s * g.half_extents.x + c * g.half_extents.y;
  }
  out[0] = center.x - hx;
  out[1] = center.x + hx;
  out[2] = center.y - hy;
  out[3] = center.y + hy;
}

void ObstacleGrid::build(std::span<const ObstacleGeometry> geometry, std::span<const Vec3> centers,
                         double cell, double reach) {
  count_ = geometry.size();
  global_.clear();
  boxes_.resize(4 * count_);
  cell_ = cell;
  reach_ = reach;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (std::size_t q = 0; q < count_; ++q) {
    double* b = &boxes_[4 * q];
    obstacle_xy_bounds(geometry[q], centers[q], b);
    b[0] -= reach;
    b[1] += reach;
    b[2] -= reach;
    b[3] += reach;
    x_min = std::min(x_min, b[0]);
    x_max = std::max(x_max, b[1]);
    y_min = std::min(y_min, b[2]);
    y_max = std::max(y_max, b[3]);
  }
  if (count_ == 0) {
    nx_ = ny_ = 0;
    start_.assign(1, 0);
    items_.clear();
    return;
  }
  // Enough cells for the small obstacles; a bounded count keeps memory O(obstacles).
  const double max_cells = 4.0 * static_cast<double>(count_) + 64.0;
  while ((std::floor((x_max - x_min) / cell_) + 1.0) * (std::floor((y_max - y_min) / cell_) + 1.0) >
         max_cells) {
    cell_ *= 1.25;
  }
  x0_ = x_min;
  y0_ = y_min;
  nx_ = static_cast<int>(std::floor((x_max - x_min) / cell_)) + 1;
  ny_ = static_cast<int>(std::floor((y_max - y_min) / cell_)) + 1;
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);

  // Two passes: count the cells each obstacle covers, then fill.
  // Capped cell and listing counts: reserve the caps (small obstacle sets) so that moving
  // obstacles rebuild without allocating.
  start_.reserve(static_cast<std::size_t>(max_cells) + 1);
  if (count_ <= 1024) items_.reserve(count_ * kMaxCellsPerObstacle);
  start_.assign(cells + 1, 0);
  const auto column_of = [&](double x) {
    return static_cast<int>(std::clamp(std::floor((x - x0_) / cell_), 0.0, nx_ - 1.0));
  };
  const auto row_of = [&](double y) {
    return static_cast<int>(std::clamp(std::floor((y - y0_) / cell_), 0.0, ny_ - 1.0));
  };
  const auto span_of = [&](std::size_t q, int& xl, int& xh, int& yl, int& yh) {
    const double* b = &boxes_[4 * q];
    xl = column_of(b[0]);
    xh = column_of(b[1]);
    yl = row_of(b[2]);
    yh = row_of(b[3]);
    return (xh - xl + 1) * (yh - yl + 1) <= kMaxCellsPerObstacle;
  };
  int xl = 0, xh = 0, yl = 0, yh = 0;
  for (std::size_t q = 0; q < count_; ++q) {
    if (!span_of(q, xl, xh, yl, yh)) {
      global_.push_back(static_cast<std::uint32_t>(q));
      continue;
    }
    for (int y = yl; y <= yh; ++y) {
      for (int x = xl; x <= xh; ++x) ++start_[static_cast<std::size_t>(y) * nx_ + x + 1];
    }
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  items_.resize(start_[cells]);
  for (std::size_t q = 0; q < count_; ++q) {
    if (!span_of(q, xl, xh, yl, yh)) continue;
    for (int y = yl; y <= yh; ++y) {
      for (int x = xl; x <= xh; ++x) {
        items_[start_[static_cast<std::size_t>(y) * nx_ + x]++] = static_cast<std::uint32_t>(q);
      }
    }
  }
  for (std::size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

}  // namespace cohort
