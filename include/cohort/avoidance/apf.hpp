#pragma once
// Artificial potential field, report §3.4, (19)-(27). The force is the true negative gradient of
// the potential (20)/(24): k_rep (1/d - 1/d_max) (1/d^2) grad d. The report prints the bracket
// squared in (22)/(25), which is not the gradient of (20); see docs/equations.md.

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// (19): effective distance to an obstacle whose surface is `surface_distance` away from the
// agent's center (for a sphere, |p_i - p_o| - r_o).
inline double obstacle_effective_distance(double surface_distance, double r_i, double d_safe) {
  return surface_distance - (r_i + d_safe);
}

// (23): effective distance between two agents.
inline double agent_effective_distance(double center_distance, double r_i, double r_j,
                                       double d_safe) {
  return center_distance - (r_i + r_j + 2.0 * d_safe);
}

// (20)/(24): U = 1/2 k_rep (1/d - 1/d_max)^2 for 0 < d <= d_max, else 0. Below d_min the
// potential is continued with the force at d_min (linear in d), so it stays finite.
COHORT_API double apf_potential(double d, const ApfSpec& apf);

struct ApfForce {
  Vec3 force;            // -grad U, m/s (added to the velocity command (27))
  bool clamped = false;  // d <= d_min: the singular case, counted as a safety event
};

// Magnitude of -dU/dd for (20): k_rep (1/d - 1/d_max) / d^2, for d in (0, d_max].
inline double apf_force_magnitude(double d, const ApfSpec& apf) {
  return apf.k_rep * (1.0 / d - 1.0 / apf.d_max) / (d * d);
}

// (21)-(22) corrected: force for effective distance d with unit gradient grad_d (pointing from the
// obstacle or other agent towards agent i). Zero beyond d_max; for d <= d_min (including d <= 0,
// inside the buffer) the magnitude is capped at its value at d_min and the direction kept. Inline:
// the decision calls it for every body it senses, and as a call it returned its 32 bytes through
// memory.
inline ApfForce apf_force(double d, const Vec3& grad_d, const ApfSpec& apf) {
  if (d > apf.d_max) return {};
  // (22)/(25) with the gradient of (20): -grad U = k_rep (1/d - 1/d_max) (1/d^2) grad d.
  // At d <= d_min (and d <= 0, inside the buffer, where (20) is undefined) keep the direction and
  // cap the magnitude: never divide by a distance <= 0.
  const bool clamped = d <= apf.d_min;
  return {grad_d * apf_force_magnitude(clamped ? apf.d_min : d, apf), clamped};
}

}  // namespace cohort
