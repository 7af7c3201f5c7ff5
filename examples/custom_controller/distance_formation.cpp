#include "distance_formation.hpp"

#include <cmath>

namespace custom_controller {
namespace {

// Parameters, in the order of the law's table.
enum Param : std::size_t { kGain, kDeadband };

cohort::LawOutput decide(const cohort::LawInput& in, cohort::AgentMemory& /*next*/) {
  const double k = in.params[kGain];
  const double deadband = in.params[kDeadband];
  const cohort::Vec3& p = in.obs.position;
  // sum_j e_ij (p_i - p_j), e_ij = |p_i - p_j|^2 - d_ij^2: the gradient of the potential
  // 1/4 sum_j e_ij^2, which the law descends.
  cohort::Vec3 grad;
  for (const cohort::Message& m : in.obs.inbox) {
    const cohort::Vec3 diff = p - m.position;
    const double desired = norm_squared(in.offset - m.offset);
    const double e = norm_squared(diff) - desired;
    if (std::abs(e) <= deadband) continue;
    grad += diff * e;
  }
  cohort::LawOutput out;
  out.u = grad * -k;
  out.xi = grad;  // the metrics' xi_norm: zero exactly when every agent is at rest
  return out;
}

}  // namespace

cohort::Law distance_formation_law() {
  cohort::Law law;
  law.name = "distance_formation";
  law.doc = "gradient control on inter-agent distances, u = -k sum_j (|p_ij|^2 - d_ij^2) p_ij";
  law.parameters = {
      {"k", 0.5, 0.0, 100.0, "1/(m^2 s)", "gain on the distance errors"},
      {"deadband", 0.0, 0.0, 1.0, "m^2", "squared-distance errors below this are ignored"},
  };
  law.decide = decide;
  return law;
}

}  // namespace custom_controller
