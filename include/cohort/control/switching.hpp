#pragma once
// The discontinuous term of (9) and (14), and its boundary-layer replacements. The report's sgn
// chatters in discrete time with amplitude about gamma*dt; sat/tanh trade that for a residual error
// of order boundary_layer (docs/equations.md).

#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// sgn(x) element-wise with sgn(0) = 0 (report Table 2).
COHORT_API Vec3 sign(const Vec3& x);

// The switching function chosen by `kind`: sgn(x), sat(x/eps) or tanh(x/eps), element-wise.
// Precondition: eps > 0 unless kind == kSign.
COHORT_API Vec3 switching_term(const Vec3& x, Switching kind, double eps);

}  // namespace cohort
