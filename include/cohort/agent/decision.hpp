#pragma once
// The per-agent decision (SPEC "Distributed means distributed"), the top of the agent's layers.
// `decide` computes agent i's command from agent i's inputs alone: its own parameters, its own
// memory, what it received from its in-neighbours this step and what its own sensor sees. It
// never reads global arrays, so the simulator's batch loop, a DDS node and the Python binding all
// run this same function. It joins the layers below it: the laws of control/, the field of
// avoidance/, the filter of safety/, the formation group of resilience/, the explorer of
// mission/; none of them includes this header (tests/cli/layers_test.sh).

#include <cstdint>
#include <span>

#include "cohort/agent/params.hpp"
#include "cohort/agent/vocabulary.hpp"
#include "cohort/export.hpp"
#include "cohort/vec3.hpp"

namespace cohort {

struct Decision {
  Vec3 u;                        // saturated velocity command (28), m/s
  AgentMemory memory;            // memory for the next step
  Vec3 xi;                       // (7)/(15) formation error (0 unless control formation)
  Vec3 zeta;                     // (13)/(16) containment error (0 unless control containment)
  Vec3 avoidance;                // (26)-(27) total repulsive term before saturation
  std::int32_t apf_clamped = 0;  // APF terms that hit d <= d_min this step
  FilterOutcome filter = FilterOutcome::kUnchanged;
};

// The initial memory of an agent (gains from the scenario; with a formation group, everyone
// alive and the reference leading).
COHORT_API AgentMemory initial_memory(const AgentParams& self);

// (28): nominal law by the law in use, plus the APF forces of what it senses, saturated to u_max.
// With a formation group it also merges the heartbeat tables it heard into `heartbeats_out` (its
// table for the next step, [group size]), and from them reconfigures, elects and scales.
// Pure: the same inputs give the same bits.
COHORT_API Decision decide(const AgentParams& self, const AgentMemory& memory,
                           const Observation& obs, std::span<double> heartbeats_out = {});

// The same decision with the next memory written into `next` (the step's own buffer; must not
// alias `memory`).
COHORT_API Command decide_into(const AgentParams& self, const AgentMemory& memory,
                               const Observation& obs, AgentMemory& next,
                               std::span<double> heartbeats_out = {});

// decide_into for a `next` that already holds a copy of `memory` (the step copies the memory
// out and decides over the original: one copy instead of two).
COHORT_API Command decide_onto(const AgentParams& self, const AgentMemory& memory,
                               const Observation& obs, AgentMemory& next,
                               std::span<double> heartbeats_out = {});

}  // namespace cohort
