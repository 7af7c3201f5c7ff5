#include "cohort/avoidance/apf.hpp"

namespace cohort {

double apf_potential(double d, const ApfSpec& apf) {
  if (d > apf.d_max) return 0.0;
  if (d > apf.d_min) {
    const double bracket = 1.0 / d - 1.0 / apf.d_max;
    return 0.5 * apf.k_rep * bracket * bracket;
  }
  // Continued below d_min with constant slope, so -dU/dd stays at its value at d_min.
  const double bracket = 1.0 / apf.d_min - 1.0 / apf.d_max;
  return 0.5 * apf.k_rep * bracket * bracket +
         apf_force_magnitude(apf.d_min, apf) * (apf.d_min - d);
}

}  // namespace cohort
