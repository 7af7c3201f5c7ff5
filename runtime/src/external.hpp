#pragma once
// Agents driven from outside cohort (`external: true` in the scenario): no cohort agent process
// decides them; whoever writes rt/cohort/<id>/command does (a ROS 2 node, a Fast DDS program).
// The world reads their commands with ROS 2's default QoS and counts them alive while a writer
// of their command topic is matched (docs/distributed.md).

#include <cstdint>
#include <vector>

#include "cohort/model.hpp"
#include "transport.hpp"

namespace cohort::dds {

// [agents]: 1 where the scenario marks the agent `external`.
std::vector<std::uint8_t> external_agents(const Model& model);

// The profile the world reads agent i's commands with: ROS 2's default (reliable, volatile,
// keep last 10) for an external one, so a ROS 2 publisher with default QoS matches; `own`
// (cohort's agents: transient-local) otherwise.
Profile command_profile(bool external, Profile own);

// Writers matched now by `reader` (an external controller is there while this is > 0).
int matched_writers(dds_entity_t reader);

}  // namespace cohort::dds
