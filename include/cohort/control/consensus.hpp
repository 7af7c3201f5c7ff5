#pragma once
// The report's two distributed errors and the control law built on them. Each takes only what
// agent i holds: its own position and offset, and the messages of its in-neighbours.

#include <span>

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// (7) for followers and (15) for leaders: sum over the neighbours that hold a formation slot of
// (p_i - h_i) - (p_j - h_j), plus over reference neighbours (target, path-driven leader) of
// (p_i - h_i) - p_k. Messages from containment agents are ignored: (15) sums over leaders and the
// target only. The message's `offset` is h_j (0 for a reference).
COHORT_API Vec3 formation_error(const Vec3& p_i, const Vec3& h_i, std::span<const Message> inbox);

// (13)/(16): sum over neighbours j of (p_i - p_j). Messages from virtual targets are ignored:
// (16) sums over leaders and followers only.
COHORT_API Vec3 containment_error(const Vec3& p_i, std::span<const Message> inbox);

// (9)/(14): u = -k e - c * switching(e).
COHORT_API Vec3 consensus_control(const Vec3& error, double k, double c, Switching kind,
                                  double eps);

// True when a message from `sender` enters agent i's (7)/(15) sum.
COHORT_API bool counts_for_formation(const Message& message);

}  // namespace cohort
