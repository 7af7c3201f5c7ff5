#include "cohort/control/consensus.hpp"

#include "cohort/control/switching.hpp"

namespace cohort {

bool counts_for_formation(const Message& message) {
  return message.control != ControlLaw::kContainment;
}

Vec3 formation_error(const Vec3& p_i, const Vec3& h_i, std::span<const Message> inbox) {
  // (7)/(15): references send h = 0, so one expression covers both sums.
  const Vec3 own = p_i - h_i;
  Vec3 xi;
  for (const Message& m : inbox) {
    if (counts_for_formation(m)) xi += own - (m.position - m.offset);
  }
  return xi;
}

Vec3 containment_error(const Vec3& p_i, std::span<const Message> inbox) {
  // (13)/(16): leaders and followers only; the virtual target guides leaders, not followers.
  Vec3 zeta;
  for (const Message& m : inbox) {
    if (m.role != Role::kTarget) zeta += p_i - m.position;
  }
  return zeta;
}

Vec3 consensus_control(const Vec3& error, double k, double c, Switching kind, double eps) {
  // (9)/(14)
  return -k * error - c * switching_term(error, kind, eps);
}

}  // namespace cohort
