#pragma once
// Private: the rescue mission's set-up at t = 0 (compile).

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cohort/model.hpp"

namespace cohort {

// Allocates rescuers to explorers (auto: minimum total distance to the slots, Hungarian; fixed:
// list order), gives each rescuer its slot on a regular polygon around its explorer and the
// links of its swarm (it hears its explorer and its two neighbours on the polygon; the explorer
// hears its rescuers), assigns each explorer its strip of the search area and builds its lanes.
void plan_mission(Model& m, const std::map<std::string, int>& index,
                  std::vector<std::pair<int, int>>& edges);

}  // namespace cohort
