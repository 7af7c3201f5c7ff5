#pragma once
// The leader's look-ahead sensor for formation scaling (report (10)-(11), Fig 18): how much free
// space lies to either side of the path ahead, measured from the obstacles the sensor sees.

#include <span>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/geometry/shapes.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// One obstacle as the corridor sensor sees it: its shape and where it is.
struct ObstacleView {
  const ObstacleGeometry* geometry = nullptr;
  Vec3 center;
};

// Its reading, CorridorReading, is part of the agent's vocabulary (agent/vocabulary.hpp).

// Casts rays sideways (in the x-y plane, perpendicular to `heading`, at the height of `from`) from
// `stations` points spaced evenly along the heading from `from` out to `ahead` metres, and returns
// the smallest free distance found on each side; a ray that meets nothing within `range` counts as
// `range`. Rays march by the obstacles' exact signed distances (sphere tracing), so walls, boxes
// and cylinders all work. `heading` need not be unit length but must not be zero in x-y.
COHORT_API CorridorReading measure_corridor(const Vec3& from, const Vec3& heading, double ahead,
                                            double range, int stations,
                                            std::span<const ObstacleView> obstacles);

}  // namespace cohort
