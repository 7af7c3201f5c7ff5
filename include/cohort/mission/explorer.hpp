#pragma once
// The rescue explorer's decision (report §4, SPEC "Scenarios" 5): where its ground projection
// heads next, from its own memory, its rescuers' messages and what its own sensor sees. The
// projection then moves there with the goal law and its own APF, and the rescuers follow it in
// formation (15)+(9).

#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/mission/mission_plan.hpp"

namespace cohort {

// Advances the explorer's phase in `next` and returns the point its projection heads for.
// Formation: hold still until the rescuers' mean slot error is below settle_error. Search: the
// next sweep waypoint; a lost robot its sensor sees (not yet brought in) starts a rescue.
// Rescue: the lost robot; once it has been inside the hull of the rescuers the sensor sees for
// rescued_hold, it is brought in and the sweep resumes (with search known: the nearest lost robot
// left). Return: the safe zone; within half its radius the mission is done.
// While it carries lost robots (takes one in, or brings them in), it goes for the next one so
// that it enters the hull on the side away from those it carries, `standoff` from its centre.
COHORT_API Vec3 explorer_goal(const AgentParams& self, const AgentMemory& memory,
                              const Observation& obs, AgentMemory& next);

// The lost robots an explorer carries have no obstacle sensor: the explorer keeps them clear
// for them. For each obstacle its own sensor reports (distance d, normal n at the explorer's
// position p) and each carried robot it sees at q, the signed distance of a convex obstacle is
// convex, so d(q) >= d + n . (q - p); the (19)-(22) repulsion of that bound, with the robot's
// radius and d_safe, pushes the explorer, and with it the hull the robot is contained in, away
// along n. Returns the sum (m/s), zero for anyone without a mission plan.
COHORT_API Vec3 carried_clearance(const AgentParams& self, const AgentMemory& memory,
                                  const Observation& obs);

}  // namespace cohort
