#pragma once
// Signed distance from a point to an obstacle's surface and its gradient. This is what an
// agent's obstacle sensor reports; the APF (19) uses d = distance - (r_i + d_safe), which for a
// sphere equals the report's |p_i - p_o| - (r_i + r_o + d_safe).

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// Shape and size of one obstacle; where it is (its center) lives in the simulation state because
// obstacles may move.
struct ObstacleGeometry {
  ObstacleShape shape = ObstacleShape::kSphere;
  double radius = 0.0;       // sphere, cylinder
  double half_height = 0.0;  // cylinder; <= 0 means unbounded in z
  Vec3 half_extents;         // box, in the box frame
  double cos_yaw = 1.0;      // box frame rotation about z
  double sin_yaw = 0.0;
};

COHORT_API ObstacleGeometry make_geometry(const ObstacleSpec& spec);

struct SurfacePoint {
  double distance = 0.0;  // signed: > 0 outside, < 0 inside the obstacle, m
  Vec3 normal;            // unit gradient of `distance` with respect to the point
};

// Exact signed distance from `point` to the surface of the obstacle centred at `center`, and its
// gradient. Where the gradient is not unique (the point on the axis of a cylinder, at the
// center of a sphere, on a box's medial surface) a deterministic unit vector is returned.
COHORT_API SurfacePoint surface_distance(const ObstacleGeometry& geometry, const Vec3& center,
                                         const Vec3& point);

}  // namespace cohort
