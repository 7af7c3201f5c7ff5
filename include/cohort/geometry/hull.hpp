#pragma once
// Euclidean distance from a point to the convex hull of a few points, exact up to rounding, for
// the containment metric (4)/(12). Degenerate hulls need no special case: one point, a segment,
// a planar polygon and a solid are all handled by the same minimum-norm-point iteration
// (Wolfe 1976) on the points shifted by the query point. Does not allocate.

#include <span>

#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Distance from `point` to conv(vertices); 0 when the point is inside or on the boundary (up to a
// relative tolerance of about 1e-12 of the hull's size). Precondition: !vertices.empty().
COHORT_API double distance_to_hull(const Vec3& point, std::span<const Vec3> vertices);

}  // namespace cohort
