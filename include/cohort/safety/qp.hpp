#pragma once
// The safety filter's quadratic program (SPEC "Beyond the report"): the command closest to the
// controller's that satisfies linear constraints and the speed bound (1),
//     min |u - u_nom|^2  subject to  a_k . u >= b_k (all k),  |u| <= u_max.
// Three variables and tens of constraints: solved exactly by its Karush-Kuhn-Tucker conditions.
// The optimum has at most three active constraints whose normals are independent (the ball
// counting as one), so the solver tries active sets of growing size and returns the first
// candidate that is feasible with non-negative multipliers: by convexity that candidate is the
// unique optimum. No candidate passes only when the feasible set is empty (or has no interior).

#include <cstdint>
#include <span>

#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// a . u >= b.
struct HalfSpace {
  Vec3 a;
  double b = 0.0;
};

struct Projection {
  Vec3 u;                // the filtered command (u_nom when feasible already; else the optimum)
  bool feasible = true;  // false: no command satisfies every constraint and the bound
  bool changed = false;  // u differs from u_nom
  // relax_command only: by how much the command falls short of its tightest condition, m/s.
  double shortfall = 0.0;
};

// The exact solution. No allocation; `constraints` at most kMaxHalfSpaces.
COHORT_API Projection project_command(const Vec3& u_nom, std::span<const HalfSpace> constraints,
                                      double u_max);

// A second, independent reading of the same problem for tests: every candidate of every active
// set, the closest feasible one wins (no multipliers consulted). Exponential; small inputs only.
COHORT_API Projection project_command_exhaustive(const Vec3& u_nom,
                                                 std::span<const HalfSpace> constraints,
                                                 double u_max);

// When project_command finds no command: the smallest t >= 0 for which some |u| <= u_max meets
// every a_k . u >= b_k - t (the command that falls short of its conditions by the least; for
// unit normals, a speed), and the command closest to u_nom that meets them at that t. Found by
// bisection on project_command, which decides exactly whether a relaxed set is empty: t to about
// 1e-12 of its bracket. No allocation; returns feasible = false, changed = true, shortfall = t.
COHORT_API Projection relax_command(const Vec3& u_nom, std::span<const HalfSpace> constraints,
                                    double u_max);

inline constexpr std::size_t kMaxHalfSpaces = 96;

}  // namespace cohort
