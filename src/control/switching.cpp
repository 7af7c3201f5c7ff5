#include "cohort/control/switching.hpp"

#include <algorithm>
#include <cmath>

namespace cohort {
namespace {

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

}  // namespace

Vec3 sign(const Vec3& x) { return {sgn(x.x), sgn(x.y), sgn(x.z)}; }

Vec3 switching_term(const Vec3& x, Switching kind, double eps) {
  switch (kind) {
    case Switching::kSign:
      return sign(x);
    case Switching::kSaturation: {
      const double inv = 1.0 / eps;
      const auto sat = [inv](double v) { return std::clamp(v * inv, -1.0, 1.0); };
      return {sat(x.x), sat(x.y), sat(x.z)};
    }
    case Switching::kTanh:
      return {std::tanh(x.x / eps), std::tanh(x.y / eps), std::tanh(x.z / eps)};
  }
  return sign(x);
}

}  // namespace cohort
