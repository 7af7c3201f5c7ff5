#pragma once
// Agent dynamics behind the controller's output. Every controller produces a velocity command u;
// the dynamics turn it into motion over one step:
// - single integrator (1): p' = u with |u| <= u_max;
// - double integrator: v' = a, a = k_v (u - v) with |a| <= accel_max and |v| <= u_max;
// - unicycle: a differential-drive robot whose point `lookahead` ahead of the axle follows u by
//   input-output feedback linearisation: [v; w] = [cos t, sin t; -sin t / l, cos t / l] u.
// The agent's position is the controlled point (for the unicycle, the point ahead of the axle).

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

struct BodyState {
  Vec3 position;       // m
  Vec3 velocity;       // m/s
  double heading = 0;  // rad (unicycle yaw; others keep it)
};

// One explicit-Euler step of length dt under command u. Planar bodies keep their z.
COHORT_API BodyState integrate(const DynamicsSpec& dynamics, double u_max, bool planar,
                               const BodyState& body, const Vec3& u, double dt);

}  // namespace cohort
