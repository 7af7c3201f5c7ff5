#pragma once
// Prescribed motions (18): the virtual target's f(t), a path-driven leader, a moving obstacle.

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Position at time t of something that started at `origin` and moves as `path` says.
// sinusoid: origin + [v t, A sin(2 pi f t + phase), 0]; waypoints: along the polyline
// origin -> w_1 -> ... at `speed`, stopping at the last (or looping back to w_1); velocity:
// origin + v t; static: origin.
COHORT_API Vec3 path_position(const PathSpec& path, const Vec3& origin, double t);

// The largest speed the path asks for, m/s (for the check against u_max).
COHORT_API double path_max_speed(const PathSpec& path);

}  // namespace cohort
