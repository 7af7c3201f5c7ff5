#pragma once
// Discrete-time barrier conditions for the report's safety objectives (5) and (6), from what
// agent i senses (SPEC "Beyond the report"; decentralised as in Wang, Ames and Egerstedt's
// barrier certificates). With the margin h of (5) or (6) and the next step's displacement u dt,
//     h(t + dt) >= (1 - gamma) h(t)
// keeps h >= 0 for ever once it holds at t. The margins are convex in the positions (the signed
// distance to a convex obstacle, the distance between two points), so the first-order bound
// h(p + u dt) >= h(p) + grad h . u dt is exact, and the condition becomes linear in u:
//   obstacle o (static or moving at most s_o):   n . u >= -gamma h / dt + s_o
//   agent j that runs the same filter:           n . u >= -gamma h / (2 dt)   (each takes half)
//   agent j that does not (at most s_j):         n . u >= -gamma h / dt + s_j
// where n is the unit gradient of h. Each h is taken kBarrierMargin short, so rounding cannot
// carry a margin that converges to the boundary below zero.
//
// Delay (tau = max(profile.delay, obs.delay) > 0: the scenario's asynchrony.max_delay, or the age
// a stamped view reaches over DDS, whichever is longer): the command acts up to tau
// after the view it was decided from, and meanwhile agent i may have moved up to u_max_i tau and
// the other body up to s tau (s_o, s_j; 0 for a static obstacle). The margins are 1-Lipschitz in
// each position, so every condition is written for the worst-case margin when the command acts,
//     h_tau = h - (u_max_i + s) tau      (delay_margin() below),
// and with h_tau < 0 (possibly, not surely, short) for  n . u >= s  only: do not close in.
// Then h_tau >= 0 gives h(step after) >= (1 - gamma) h_tau >= 0 whatever acted in between, and a
// command from h_tau < 0 never closes in, so a margin falls only under commands that keep it
// >= 0 (docs/safety.md, "Delay"). The idea of Singletary, Chen and Ames's barrier functions for
// sampled-data systems with input delay (CDC 2020), the displacement bounded by the speeds (1).

#include <limits>
#include <span>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/safety/qp.hpp"

namespace cohort {

inline constexpr double kBarrierMargin = 1e-6;  // m

// How far two bodies can close in `tau` seconds at speeds at most v_i and v_other: what every
// margin is taken short by under a declared delay, m.
constexpr double delay_margin(double v_i, double v_other, double tau) {
  return (v_i + v_other) * tau;
}

// The longest delay tau for which agent i's sensor (range R) still sees every body whose condition
// can bind, a body of radius at most r_max moving at most v_other: a condition binds while its
// margin h_tau is below (u_max_i + max(u_max_i, v_other)) dt / gamma (the half of a shared one
// binds at 2 u_max_i dt / gamma), and h_tau = h - (u_max_i + v_other) tau, so the sensor must
// reach r_i + r_max + 2 d_safe + (v_i + max(v_i, v_other)) (dt / gamma + tau) (the load check's
// bound, model.cpp, for one agent). A view older than this may miss a body that matters: the
// runtime does not act on it (docs/safety.md, "Delay"). Negative: no delay is safe.
constexpr double sensed_delay_limit(double range, double r_i, double r_max, double d_safe,
                                    double v_i, double v_other, double dt, double gamma) {
  const double closing = v_i + (v_i > v_other ? v_i : v_other);
  if (closing <= 0.0) return std::numeric_limits<double>::infinity();  // nothing moves
  return (range - r_i - r_max - 2.0 * d_safe - 2.0 * kBarrierMargin) / closing - dt / gamma;
}

struct BarrierConditions {
  std::size_t count = 0;  // conditions written to the output
  bool overflow = false;  // more binding conditions than the buffer holds
};

// The conditions agent `self` owes at obs.t, into `out` (only those that can bind within the
// speed bound: the rest hold for every admissible command).
COHORT_API BarrierConditions barrier_conditions(const AgentParams& self, const Observation& obs,
                                                std::span<HalfSpace> out);

}  // namespace cohort
