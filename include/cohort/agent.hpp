#pragma once
// The per-agent decision and everything it speaks of, in one include. The layers, bottom up:
//   agent/params.hpp       AgentParams, ControlProfile: what agent i knows about itself
//   agent/vocabulary.hpp   Message, SensedObstacle, SensedAgent, CorridorReading, Observation,
//                          AgentMemory, Command, make_message
//   resilience/formation_group.hpp   FormationGroup (heartbeats, election, slots, scaling)
//   mission/mission_plan.hpp         MissionPlan (the rescue explorer's plan)
//   agent/decision.hpp     Decision, initial_memory, decide, decide_into (on top)
// A lower layer includes only what it needs from the bottom two, never this header.

#include "cohort/agent/decision.hpp"
#include "cohort/agent/params.hpp"
#include "cohort/agent/vocabulary.hpp"
#include "cohort/mission/mission_plan.hpp"
#include "cohort/resilience/formation_group.hpp"
