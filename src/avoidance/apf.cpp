#include "cohort/avoidance/apf.hpp"

namespace cohort {
namespace {

// Magnitude of -dU/dd for (20): k_rep (1/d - 1/d_max) / d^2, for d in (0, d_max].
double force_magnitude(double d, const ApfSpec& apf) {
  return apf.k_rep * (1.0 / d - 1.0 / apf.d_max) / (d * d);
}

}  // namespace

double apf_potential(double d, const ApfSpec& apf) {
  if (d > apf.d_max) return 0.0;
  if (d > apf.d_min) {
    const double bracket = 1.0 / d - 1.0 / apf.d_max;
    return 0.5 * apf.k_rep * bracket * bracket;
  }
  // Continued below d_min with constant slope, so -dU/dd stays at its value at d_min.
  const double bracket = 1.0 / apf.d_min - 1.0 / apf.d_max;
  return 0.5 * apf.k_rep * bracket * bracket + force_magnitude(apf.d_min, apf) * (apf.d_min - d);
}

ApfForce apf_force(double d, const Vec3& grad_d, const ApfSpec& apf) {
  if (d > apf.d_max) return {};
  // (22)/(25) with the gradient of (20): -grad U = k_rep (1/d - 1/d_max) (1/d^2) grad d.
  // At d <= d_min (and d <= 0, inside the buffer, where (20) is undefined) keep the direction and
  // cap the magnitude: never divide by a distance <= 0.
  const bool clamped = d <= apf.d_min;
  return {grad_d * force_magnitude(clamped ? apf.d_min : d, apf), clamped};
}

}  // namespace cohort
