#pragma once
// One explorer's part of the rescue mission (report §4), fixed at t = 0 by the allocation
// (compile, src/mission/plan.cpp); an explorer's AgentParams points at its plan.

#include <cstdint>
#include <vector>

#include "cohort/vec3.hpp"

namespace cohort {

// Its rescuers, the lanes it sweeps, the lost robots it may meet, where to bring them.
struct MissionPlan {
  std::vector<int> rescuers;     // agent indices allocated to this explorer
  std::vector<Vec3> lanes;       // sweep waypoints in order (empty with search known)
  std::vector<int> lost;         // every lost robot's agent index (what its sensor looks for)
  std::vector<Vec3> lost_known;  // [lost] their positions, with search known
  std::uint64_t assigned = 0;    // with search known: the lost robots this explorer goes for
  bool sweep = true;
  Vec3 safe_zone;
  double safe_radius = 4.0;
  double settle_error = 0.5;  // m
  double rescued_hold = 2.0;  // s
  // How far from its centre the swarm takes in a lost robot while it carries others: the robot
  // it goes for enters on the side away from them (half the formation radius, m).
  double standoff = 1.25;
};

}  // namespace cohort
