#include "checks.hpp"

#include <cmath>
#include <initializer_list>

#include "transport.hpp"

namespace cohort::dds {
namespace {

bool finite(std::initializer_list<double> xs) {
  for (double x : xs) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

bool tally(Verdict v, Rejections& r) {
  switch (v) {
    case Verdict::kOk:
      return true;
    case Verdict::kWrongSender:
      ++r.wrong_sender;
      break;
    case Verdict::kNonFinite:
      ++r.non_finite;
      break;
    case Verdict::kFutureStep:
      ++r.future_step;
      break;
    case Verdict::kInconsistent:
      ++r.inconsistent;
      break;
  }
  return false;
}

Verdict check_state(const AgentStateMsg& m, int owner, std::int64_t view_step, std::int64_t margin,
                    double dt) {
  if (m.sender != owner) return Verdict::kWrongSender;
  bool ok = finite({m.stamp, m.scale, m.scale_heading, m.scale_stamp, m.position.x, m.position.y,
                    m.position.z, m.velocity.x, m.velocity.y, m.velocity.z, m.offset.x, m.offset.y,
                    m.offset.z});
  for (std::uint32_t k = 0; k < m.heartbeats._length; ++k) {
    ok = ok && std::isfinite(m.heartbeats._buffer[k]);
  }
  if (!ok) return Verdict::kNonFinite;
  if (m.step < 0 || m.step > view_step + margin) return Verdict::kFutureStep;
  if (m.stamp != static_cast<double>(m.step) * dt) return Verdict::kInconsistent;
  return Verdict::kOk;
}

Verdict check_view(const SensorViewMsg& m, int owner, double dt) {
  if (m.agent != owner) return Verdict::kWrongSender;
  if (!finite({m.t, m.position.x, m.position.y, m.position.z, m.velocity.x, m.velocity.y,
               m.velocity.z})) {
    return Verdict::kNonFinite;
  }
  if (m.step < 0 || m.t != static_cast<double>(m.step) * dt) return Verdict::kInconsistent;
  return Verdict::kOk;
}

Verdict check_command(const CommandMsg& m, int owner, std::int64_t world_step, double u_max,
                      const SentView& sent) {
  if (m.agent != owner) return Verdict::kWrongSender;
  if (!finite({m.u.x, m.u.y, m.u.z, m.xi_sq, m.zeta_sq, m.valid_for})) {
    return Verdict::kNonFinite;
  }
  // No one decides a step the world has not reached.
  if (m.step > world_step) return Verdict::kFutureStep;
  const double u2 = m.u.x * m.u.x + m.u.y * m.u.y + m.u.z * m.u.z;
  if (m.step < 0 || u2 > u_max * u_max * (1.0 + 1e-9) || sent.step != m.step ||
      m.view_sent_ns < sent.first_ns || m.view_sent_ns > sent.last_ns) {
    return Verdict::kInconsistent;
  }
  return Verdict::kOk;
}

}  // namespace cohort::dds
