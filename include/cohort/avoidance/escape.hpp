#pragma once
// Escaping a local minimum of the potential field (SPEC "Beyond the report"; option apf.escape).
// The report's field has equilibria besides the goal: in front of a concave obstacle the
// attraction and the repulsion (26)-(27) cancel and the agent stands still short of its goal.
// Detection: for stall_time the field has acted, the controller has asked for more than
// stall_pull, and the midpoint of its last step has moved less than stall_speed * stall_time: it
// may stand still or chatter in place, as a stiff field does at a coarse dt.
// Escape, a boundary walk in the manner of the Bug algorithms: the controller's pull is turned
// towards the nearest obstacle (so the repulsion holds the agent at a distance) plus a tangent
// counter-clockwise about z (escape_gain times as fast), until the pull has shrunk by 5% from
// where the stall began (closer to its goal) and no longer points into that obstacle. "Obstacle"
// here is whatever repels it most: an obstacle or another agent's body (a lost robot sitting on
// the line to a rescuer's slot makes the same trap).

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/spec.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

// What to add to the command this step (after the pull and the repulsion); reads the stall
// fields of `memory`, writes those of `next`.
COHORT_API Vec3 escape_term(const AgentParams& self, const Observation& obs, const Vec3& pull,
                            const Vec3& repulsion, const AgentMemory& memory, AgentMemory& next);

}  // namespace cohort
